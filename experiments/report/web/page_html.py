"""The report's HTML pages from the templates beside this module (``templates/*.html``).

``comparison_html`` fills ``comparison.html`` with a page's manifest (JSON inside a
``<script type="application/json">``, which ``static/page.js`` reads) and one ``<script src>``
per data file it needs; ``document_html`` fills ``base.html`` (the index, the sweep and
population pages) with a body of HTML. Every text that comes from a study is escaped.

Example::

    >>> html = document_html("smoke", "Index", "<p>hello</p>", root=".")
"""

from __future__ import annotations

import json
from html import escape
from pathlib import Path
from string import Template

from experiments.report.web.data_folder import DataFolder

TEMPLATES = Path(__file__).resolve().parent / "templates"
TONE_NOTE = ("Images: linear radiance x 2^EV x {exposure:g}, tone-mapped by 1 - exp(-x) and "
             "encoded to sRGB (the study's tone map, scene.images.tonemap); scalar maps: "
             "value x 2^EV / its range, clipped to [0, 1]; geometry: the normals, "
             "0.5 (n + 1) as RGB. Error maps: magma, from 0 to the top of each colour bar; "
             "grey: outside the pixels where both renderers see the effect.")


def _template(name: str) -> Template:
    return Template((TEMPLATES / name).read_text())


def json_in_html(value) -> str:
    """JSON that is safe inside a ``<script>`` element."""
    return json.dumps(value, separators=(",", ":")).replace("</", "<\\/")


def data_keys(manifest: dict) -> list[str]:
    """Every data key a comparison page loads, in a stable order."""
    keys = []
    for image in manifest["images"]:
        keys += [image["data"], image["settings"]]
        keys += list(image.get("maps", {}).values())
        keys += [image[k] for k in ("mask", "sigma") if image.get(k)]
    return list(dict.fromkeys(keys))


def comparison_html(study: str, manifest: dict, nav_html: str = "") -> str:
    scripts = "\n".join(f'<script src="../{DataFolder.script(key)}"></script>'
                        for key in data_keys(manifest))
    quantities = manifest["quantities"]
    about = (f"Real-time: {escape(quantities['realtime'])}. Reference: "
             f"{escape(quantities['reference'])}.") if quantities["realtime"] else ""
    if manifest["missing"]:
        about += (" Not shown (their render failed): "
                  + escape(", ".join(manifest["missing"])) + ".")
    if manifest.get("unreadable"):
        about += (" Not shown (their render cannot be read): "
                  + escape("; ".join(manifest["unreadable"])) + ".")
    return _template("comparison.html").substitute(
        title=escape(manifest["title"]), study=escape(study), nav=nav_html, about=about,
        count=len(manifest["images"]), manifest=json_in_html(manifest), scripts=scripts,
        tone=escape(TONE_NOTE.format(exposure=manifest["exposure"])))


def document_html(study: str, title: str, body: str, root: str = ".") -> str:
    return _template("base.html").substitute(title=escape(title), study=escape(study),
                                             body=body, root=root)
