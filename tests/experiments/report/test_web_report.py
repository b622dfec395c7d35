"""The web report's folder (``experiments.report.web``), built from a synthetic study: every
reference resolves offline, the index's numbers are the results', the data the pages decode
are the renders', the page's tone map is the study's, and bad inputs fail on one line."""

import json
import re
import shutil
import subprocess
from html.parser import HTMLParser
from pathlib import Path
from urllib.parse import unquote

import numpy as np
import pandas as pd
import pytest

from experiments.measure.render_dirs import read_buffer
from experiments.report.paper_table import paper_cells
from experiments.report.tables import format_score, interval_columns
from experiments.report.web import build as build_module
from experiments.report.web.build import build_report
from experiments.report.web.image_data import decode_record, encode_array
from experiments.report.web.linked_figures import population_svgs
from experiments.report.web.vendor import MissingComponentsError, vendor_sources
from experiments.study.results import read_results
from scene.images import tonemap
from tests.experiments.report.test_population_report import tables as population_tables
from waterbench.cli import main

STATIC = Path(build_module.__file__).parent / "static"
REFERENCE_ATTRIBUTES = ("src", "href", "xlink:href")


class References(HTMLParser):
    """Every ``src`` and ``href`` of a page, and the attributes of its paper-table cells."""

    def __init__(self):
        super().__init__()
        self.targets, self.cells = [], []

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        self.targets += [attrs[a] for a in REFERENCE_ATTRIBUTES if attrs.get(a)]
        if tag == "td" and "data-score" in attrs:
            self.cells.append(attrs)


def parsed(path: Path) -> References:
    parser = References()
    parser.feed(path.read_text())
    return parser


@pytest.fixture
def study(report_study):
    return report_study[0]


@pytest.fixture
def report(report_study):
    return report_study[1]


def test_every_reference_of_every_page_is_a_file_of_the_report(report):
    pages = sorted(report.path.rglob("*.html"))
    assert len(list((report.path / "pages").glob("*.html"))) == report.pages == 11
    assert (report.path / "index.html") in pages and report.skipped == []
    for page in pages:
        for target in parsed(page).targets:
            assert not re.match(r"[a-z]+:", target), f"{page.name}: {target} leaves the folder"
            file = unquote(target.split("#")[0])
            if file:
                assert (page.parent / file).resolve().is_file(), f"{page.name}: {target}"
    assert not (report.path.parent / "report.part").exists()


def test_the_paper_table_cells_are_the_results(report, study):
    results = interval_columns(read_results(study))
    cells = parsed(report.path / "index.html").cells
    assert len(cells) == len(paper_cells(results)) == 9 + 2 + 9  # seed, fresnel's, the preset
    baseline = results[results.parameter == ""].set_index(
        ["scene", "effect", "variant", "metric"])
    for cell in cells:
        row = baseline.loc[(cell["data-scene"], cell["data-effect"], cell["data-variant"],
                            cell["data-metric"])]
        assert float(cell["data-score"]) == row.score
        assert float(cell["data-floor"]) == row.noise_floor
    index = (report.path / "index.html").read_text()
    composite = baseline.loc[("pool", "composite", "seed", "ssim")]
    text = format_score(composite.score, bool(composite.resolved), False, False,
                        composite.ci_low, composite.ci_high)
    assert f">{text}</a>" in index


def test_the_data_a_page_decodes_are_the_renders(report, study):
    page = (report.path / "pages" / "pool--composite.html").read_text()
    manifest = json.loads(re.search(r'id="manifest" type="application/json">(.*?)</script>',
                                    page, re.DOTALL).group(1))
    labels = [image["label"] for image in manifest["images"]]
    assert labels[0] == "seed" and labels[-1] == "reference" and "preset:best" in labels
    first = manifest["images"][0]
    script = (report.path / "data" / f"{first['data']}.js").read_text()
    record = json.loads(script[script.index(",") + 1: script.rindex(")")])
    cache = Path(json.loads((study / "study.json").read_text())["cache_dir"])
    expected = read_buffer(cache / f"{first['data']}.exr")
    decoded = decode_record(record).astype(np.float64)
    np.testing.assert_allclose(decoded, expected, rtol=1e-3, atol=1e-4)  # half floats
    settings = (report.path / "data" / f"{first['settings']}.js").read_text()
    assert '"renderer": "realtime"' in settings
    assert set(first["maps"]) == {"abs", "rel", "flip"}


def test_half_float_records_round_trip_and_clip():
    values = np.array([[0.0, 1e-3, 0.5], [1.0, 123.4, 1e6]])
    decoded = decode_record(encode_array(values)).astype(np.float64)[..., 0]
    np.testing.assert_allclose(decoded[0], values[0], rtol=1e-3)
    assert decoded[1, 2] == 65504.0  # the largest half float
    mask = decode_record(encode_array(np.array([[0, 1], [1, 0]]), "u8"))
    assert mask.dtype == np.uint8 and mask[..., 0].tolist() == [[0, 1], [1, 0]]


@pytest.mark.skipif(shutil.which("node") is None, reason="Node.js is not installed")
def test_the_page_tone_map_is_the_study_tone_map():
    linear = np.array([0.0, 0.002, 0.05, 0.3, 1.0, 4.0, 40.0])
    script = (f"{(STATIC / 'pixels.js').read_text()}\n"
              f"console.log(JSON.stringify([1.0, 0.5, 2.0].map(e => "
              f"{json.dumps(linear.tolist())}.map(x => reportPixels.tonemap(x, e)))));")
    shown = json.loads(subprocess.run(["node", "-e", script], capture_output=True, text=True,
                                      check=True).stdout)
    for exposure, row in zip([1.0, 0.5, 2.0], shown):
        np.testing.assert_allclose(row, tonemap(linear, exposure=exposure), atol=1e-6)


def test_a_damaged_render_is_left_out_and_named(study, tmp_path, capsys):
    copy = tmp_path / "out"
    shutil.copytree(study, copy, ignore=shutil.ignore_patterns("report*"))
    info = json.loads((copy / "study.json").read_text())
    info["cache_dir"] = str(copy / "renders")
    (copy / "study.json").write_text(json.dumps(info))
    results = read_results(copy)
    schlick = results[(results.variant == "schlick")].realtime_hash.iloc[0]
    (copy / "renders" / f"realtime-{schlick}" / "fresnel.exr").write_bytes(b"not an EXR")
    assert main(["study", "report", str(copy)]) == 0
    captured = capsys.readouterr()
    assert "report: 11 comparison pages" in captured.out  # the fresnel page, less schlick
    assert "left out: pool: fresnel: schlick: " in captured.err
    assert "fresnel.exr" in (copy / "report" / "index.html").read_text()
    fresnel = (copy / "report" / "pages" / "pool--fresnel.html").read_text()
    assert "cannot be read): schlick" in fresnel and '"label":"exact"' in fresnel


def test_an_interrupted_build_keeps_the_previous_report(study, report, monkeypatch):
    before = (report.path / "index.html").read_bytes()
    calls = []

    def interrupted(*args, **kwargs):
        calls.append(1)
        if len(calls) == 3:
            raise KeyboardInterrupt
        return original(*args, **kwargs)

    original = build_module.comparison_manifest
    monkeypatch.setattr(build_module, "comparison_manifest", interrupted)
    with pytest.raises(KeyboardInterrupt):
        build_report(study)
    assert (report.path / "index.html").read_bytes() == before
    assert len(list((report.path / "pages").glob("*.html"))) == report.pages


def test_missing_components_and_a_missing_study_fail_on_one_line(tmp_path, capsys):
    with pytest.raises(MissingComponentsError, match="run `make setup`"):
        vendor_sources(tmp_path)
    assert main(["study", "report", str(tmp_path / "nothing")]) == 2
    error = capsys.readouterr().err.strip()
    assert error.startswith("waterbench: error:") and "\n" not in error


def test_population_points_link_to_their_scenes():
    chosen = population_tables()
    drawn = population_svgs(chosen, lambda scene, effect, variant:
                            f"pages/{scene}--{effect}.html#image={variant}")
    assert [effect for effect, _ in drawn][0] == "composite"
    for effect, svg in drawn:
        assert svg.startswith('<svg class="figure"'), svg[:80]
        links = set(re.findall(r'xlink:href="([^"]+)"', svg))
        scenes = set(pd.unique(chosen.population.scene))
        assert {f"pages/{s}--{effect}.html#image=seed" for s in scenes} <= links


def test_an_animation_gets_a_page_per_frame_and_its_sweep_a_flicker_point(tmp_path):
    from experiments.study import runner
    from experiments.study.plan import make_plan
    from experiments.study.study_file import study_from_dict
    from tests.experiments.animation_fixtures import ANIMATED, BASE_MAP, fill_animated_cache
    from tests.experiments.study_fixtures import VARIANTS

    data = {**ANIMATED, "sweeps": [{"parameter": "realtime.caustic_map_size",
                                    "values": [BASE_MAP // 4], "effects": ["fresnel"],
                                    "animate": True}]}
    study = study_from_dict(data, "animated.toml", known_variants=VARIANTS)
    out = tmp_path / "out"
    fill_animated_cache(make_plan(study, VARIANTS), out / "renders")
    runner.run_study(study, out, show_progress=False, variants=VARIANTS)
    summary = build_report(out)
    assert summary.skipped == []
    frames = sorted((summary.path / "pages").glob("pool--fresnel--water.time=*.html"))
    assert len(frames) == 4
    for page in frames:
        assert '"missing":[]' in page.read_text()  # both variants shown on every frame
    sweep = (summary.path / "sweeps" / "realtime.caustic_map_size.html").read_text()
    assert "flicker" in sweep
