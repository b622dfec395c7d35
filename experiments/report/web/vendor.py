"""The browser components a report uses, copied from ``node_modules`` into ``OUT/report/vendor``.

``make setup`` installs them with ``npm ci`` from the repository's ``package.json`` and
``package-lock.json`` (exact versions): ``img-comparison-slider`` draws the wipe between two
images, ``@panzoom/panzoom`` zooms and pans each view (the report keeps every view's transform
equal). ``vendor/VERSIONS.txt`` names each package and its version. Both ship a classic
script (no ES module), which a page opened from ``file://`` can load.
``copy_vendor`` raises ``MissingComponentsError`` (one line naming ``make setup``) where they are
not installed.

Example::

    >>> copy_vendor(Path("results/smoke/report"))
    [PosixPath('results/smoke/report/vendor/img-comparison-slider.js'), ...]
"""

from __future__ import annotations

import json
import shutil
from pathlib import Path

from scene.errors import UserError

NODE_MODULES = Path(__file__).resolve().parents[3] / "node_modules"
# file name in OUT/report/vendor -> (package, file inside the package)
VENDOR_FILES = {
    "img-comparison-slider.js": ("img-comparison-slider", "dist/index.js"),
    "img-comparison-slider.css": ("img-comparison-slider", "dist/styles.css"),
    "panzoom.min.js": ("@panzoom/panzoom", "dist/panzoom.min.js"),
    "panzoom.LICENSE.txt": ("@panzoom/panzoom", "MIT-License.txt"),
}


class MissingComponentsError(UserError):
    """The report's browser components are not installed."""


def vendor_sources(node_modules: Path | None = None) -> dict[str, Path]:
    """Each vendored file's source (in ``node_modules``, by default the repository's);
    ``MissingComponentsError`` where one is missing."""
    node_modules = Path(node_modules) if node_modules is not None else NODE_MODULES
    sources = {name: node_modules / package / inner
               for name, (package, inner) in VENDOR_FILES.items()}
    missing = [str(path) for path in sources.values() if not path.is_file()]
    if missing:
        raise MissingComponentsError(f"the report's browser components are not installed "
                                     f"({missing[0]} is missing): run `make setup`")
    return sources


def copy_vendor(report_dir: Path, node_modules: Path | None = None) -> list[Path]:
    """Copy every vendored file into ``report_dir/vendor``; the written paths."""
    node_modules = Path(node_modules) if node_modules is not None else NODE_MODULES
    target = Path(report_dir) / "vendor"
    target.mkdir(parents=True, exist_ok=True)
    written = []
    for name, source in vendor_sources(node_modules).items():
        shutil.copyfile(source, target / name)
        written.append(target / name)
    versions = []
    for package in dict.fromkeys(package for package, _ in VENDOR_FILES.values()):
        info = json.loads((node_modules / package / "package.json").read_text())
        versions.append(f"{package} {info.get('version')} ({info.get('license')})")
    (target / "VERSIONS.txt").write_text("\n".join(versions) + "\n")
    return written + [target / "VERSIONS.txt"]
