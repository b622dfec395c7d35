"""The comparison pages of the web report in headless Chromium, built from a small synthetic
study (``tests/experiments/study_fixtures.py``: fresnel with three variants, one caustic-map
sweep point) whose composite reference is given a known noise map: no page problem, every
reference of a page resolves to a file, keys flip the main view and bring each image back
exactly, the exposure control changes the displayed pixels and back, one zoom and pan in any
view moves every view alike, every error map is the magma of its map (decoded from the page's
own data files, as numpy reads them), and the settings dialog shows the render's meta.json."""

from __future__ import annotations

import json
import re
from pathlib import Path
from urllib.parse import unquote, urlsplit

import numpy as np
import pytest

from tests.browser.page_tools import canvas_rgba, drag, press_keys, scroll_wheel

pytestmark = pytest.mark.browser
COMPOSITE = "pool--composite.html"  # seed and reference, with the reference's noise map
FRESNEL = "pool--fresnel.html"  # three entries and a mask (the water only)
SWEEP_POINT = "pool--caustics--realtime.caustic_map_size=64.html"
GEOMETRY = "pool--geometry.html"  # abs and rel only, no FLIP map, no noise
OUTSIDE_MASK = 96  # the grey of pixels outside a pair's mask (pixels.js)
ALL_EQUAL_JS = """() => {
    const t = report.transforms();
    const shown = [...document.querySelectorAll("canvas[data-view], canvas[data-map]")]
        .map((c) => c.style.transform);
    return t.every((v) => v.scale === t[0].scale && v.x === t[0].x && v.y === t[0].y)
        && shown.every((s) => s === shown[0]);
}"""


@pytest.fixture(scope="module")
def study(tmp_path_factory) -> Path:
    """A finished synthetic study with its report built; the reference of the composite has a
    noise map that grows across the image, so the sigma view has something to show."""
    from experiments.report.figures import study_cache_dir
    from experiments.report.web.build import build_report
    from experiments.report.web.vendor import MissingComponentsError, vendor_sources
    from experiments.study import runner
    from experiments.study.plan import make_plan
    from experiments.study.study_file import study_from_dict
    from scene.images import write_exr
    from tests.experiments.study_fixtures import STUDY, VARIANTS, fill_cache

    try:
        vendor_sources()
    except MissingComponentsError as error:
        pytest.skip(str(error))
    out = tmp_path_factory.mktemp("report") / "out"
    study = study_from_dict({**STUDY, "variants": {"fresnel": ["seed", "exact", "schlick"]}},
                            "synthetic.toml", known_variants=VARIANTS)
    fill_cache(make_plan(study, VARIANTS), out / "renders")
    runner.run_study(study, out, show_progress=False, variants=VARIANTS)
    y, x = np.mgrid[0:40, 0:48]
    sigma = np.repeat((0.001 * (1 + x + y))[..., None], 3, -1).astype(np.float32)
    for reference in study_cache_dir(out).glob("reference-*"):
        write_exr(reference / "final_sigma.exr", sigma)
    build_report(out)
    return out


def open_comparison(open_page, study: Path, name: str = COMPOSITE):
    page = open_page(study / "report" / "pages" / name)
    page.wait_for_function("() => document.body.dataset.ready === 'true'")
    page.evaluate("() => report.ready")
    return page


def manifest_of(page) -> dict:
    return json.loads(page.locator("#manifest").text_content())


def data_array(study: Path, key: str) -> np.ndarray:
    """The (h, w, c) array of a page's data file, decoded as the page decodes it."""
    from experiments.report.web.image_data import decode_record

    text = (study / "report" / "data" / f"{key}.js").read_text()
    found = re.fullmatch(r'reportData\.add\((".*?"), (\{.*\})\);\s*', text, re.S)
    assert found and json.loads(found[1]) == key, text[:80]
    return decode_record(json.loads(found[2])).astype(np.float64)


def magma_bytes() -> np.ndarray:
    from matplotlib import colormaps

    return np.round(255 * colormaps["magma"](np.arange(256))[:, :3]).astype(np.uint8)


def expected_map(study: Path, key: str, mask_key: str | None, top: float) -> np.ndarray:
    """An error map through magma from 0 to ``top``, grey outside the mask: (h, w, 3)."""
    values = data_array(study, key)[..., 0]
    index = np.floor(np.clip(values / top, 0, 1) * 255 + 0.5).astype(int)
    rgb = magma_bytes()[index]
    if mask_key:
        rgb[data_array(study, mask_key)[..., 0] <= 0] = OUTSIDE_MASK
    return rgb


def wait_drawn(page, before: int, image: int) -> None:
    page.wait_for_function(
        "([before, image]) => Number(document.body.dataset.drawn) > before"
        " && document.body.dataset.image === String(image)", arg=[before, image])


def drawn(page) -> int:
    return int(page.evaluate("() => document.body.dataset.drawn"))


@pytest.mark.parametrize("name", [COMPOSITE, FRESNEL, GEOMETRY, SWEEP_POINT])
def test_every_reference_of_a_page_resolves_to_a_file(open_page, study, name):
    page = open_comparison(open_page, study, name)
    references = page.evaluate("""() => [...document.querySelectorAll(
        "script[src], img[src], link[href], a[href]")].map((e) => e.src || e.href)""")
    assert len(references) > 10, references
    for reference in references:
        parts = urlsplit(reference)
        assert parts.scheme == "file", reference
        assert Path(unquote(parts.path)).is_file(), reference
    manifest = manifest_of(page)
    labels = page.locator("#toolbar button.image").all_text_contents()
    assert labels == [f"{i + 1} {image['label']}" for i, image in enumerate(manifest["images"])]
    assert labels[-1].endswith("reference")
    rows = page.locator("#metric-table tbody tr")
    assert rows.count() == len(manifest["images"])  # every entry, then the noise floor
    assert rows.last.locator("th").text_content() == "noise floor"
    first = manifest["images"][0]["scores"]
    assert rows.first.locator("td").all_text_contents() == [cell["text"] for cell in first]


def test_keys_flip_the_main_view_and_bring_each_image_back(open_page, study):
    from scene.images import tonemap

    page = open_comparison(open_page, study, FRESNEL)
    manifest = manifest_of(page)
    canvas = page.locator('canvas[data-view="main"]')
    first = canvas_rgba(canvas)
    shown = np.clip(data_array(study, manifest["images"][0]["data"]) / manifest["value_range"],
                    0, 1)
    np.testing.assert_array_equal(first[..., 0], np.floor(255 * shown[..., 0] + 0.5))
    count = drawn(page)
    press_keys(page, "2")
    wait_drawn(page, count, 1)
    assert (canvas_rgba(canvas) != first).any()
    assert page.locator("#toolbar button.image").nth(1).get_attribute("aria-pressed") == "true"
    assert page.evaluate("() => [report.current, report.pair]") == [1, 1]
    count = drawn(page)
    press_keys(page, "1")
    wait_drawn(page, count, 0)
    np.testing.assert_array_equal(canvas_rgba(canvas), first)
    assert page.locator("#toolbar button.image").nth(1).get_attribute("aria-pressed") == "false"
    # the composite shows radiance through the study's tone map
    page = open_comparison(open_page, study, COMPOSITE)
    manifest = manifest_of(page)
    radiance = data_array(study, manifest["images"][0]["data"])
    expected = np.floor(255 * tonemap(radiance, manifest["exposure"]) + 0.5)
    got = canvas_rgba(page.locator('canvas[data-view="main"]'))[..., :3].astype(int)
    assert np.abs(got - expected).max() <= 1


def test_the_exposure_control_changes_the_displayed_pixels_and_back(open_page, study):
    page = open_comparison(open_page, study)
    views = [page.locator(f'canvas[data-view="{v}"]') for v in ("main", "wipe-first",
                                                                 "wipe-second")]
    before = [canvas_rgba(v) for v in views]
    count = drawn(page)
    page.locator("#exposure").fill("2")
    wait_drawn(page, count, 0)
    assert page.evaluate("() => report.exposure") == 2
    assert page.locator("#exposure-value").text_content() == "+2.0 EV"
    for view, old in zip(views, before):
        assert canvas_rgba(view)[..., :3].mean() > old[..., :3].mean() + 10  # brighter
    count = drawn(page)
    page.locator("#exposure").fill("0")
    wait_drawn(page, count, 0)
    for view, old in zip(views, before):
        np.testing.assert_array_equal(canvas_rgba(view), old)
    press_keys(page, "Shift+E")
    page.wait_for_function("() => report.exposure === -0.5")
    press_keys(page, "e")
    page.wait_for_function("() => report.exposure === 0")
    page.evaluate("() => report.setExposure(0)")
    np.testing.assert_array_equal(canvas_rgba(views[0]), before[0])


def test_a_zoom_and_a_drag_in_one_view_move_every_view_alike(open_page, study):
    page = open_comparison(open_page, study)
    names = [t["view"] for t in page.evaluate("() => report.transforms()")]
    assert names == ["main", "wipe-first", "wipe-second", "abs", "rel", "flip", "sigma"]
    main = page.locator('canvas[data-view="main"]')
    scroll_wheel(main, -300)
    page.wait_for_function(f"() => ({ALL_EQUAL_JS})() && report.transforms()[0].scale > 1")
    zoomed = page.evaluate("() => report.transforms()[0]")
    drag(main, 60, 40)
    page.wait_for_function(f"""(start) => ({ALL_EQUAL_JS})()
        && report.transforms()[0].x !== start.x && report.transforms()[0].y !== start.y""",
                           arg=zoomed)
    moved = page.evaluate("() => report.transforms()[0]")
    assert moved["scale"] == zoomed["scale"] and moved["x"] > zoomed["x"]
    scroll_wheel(page.locator('canvas[data-map="rel"]'), -300)  # any view leads
    page.wait_for_function(f"(s) => ({ALL_EQUAL_JS})() && report.transforms()[0].scale > s",
                           arg=moved["scale"])
    press_keys(page, "f")
    page.wait_for_function(f"""() => ({ALL_EQUAL_JS})() && report.transforms().every(
        (t) => t.scale === 1 && t.x === 0 && t.y === 0)""")


@pytest.mark.parametrize("name", [COMPOSITE, FRESNEL, GEOMETRY])
def test_every_error_map_is_the_magma_of_its_map(open_page, study, name):
    page = open_comparison(open_page, study, name)
    manifest = manifest_of(page)
    images, ranges = manifest["images"], manifest["ranges"]
    reference = images[-1]
    expected_names = list(images[0]["maps"]) + (["sigma"] if reference["sigma"] else [])
    shown = page.evaluate("""() => [...document.querySelectorAll("canvas[data-map]")]
        .map((c) => c.dataset.map)""")
    assert shown == expected_names
    assert ("sigma" in shown) == (name == COMPOSITE) and ("flip" in shown) == (name != GEOMETRY)

    def check(pair: int) -> None:
        entry = images[pair]
        for map_name in shown:
            key = reference["sigma"] if map_name == "sigma" else entry["maps"][map_name]
            top = ranges["abs" if map_name == "sigma" else map_name]
            got = canvas_rgba(page.locator(f'canvas[data-map="{map_name}"]'))
            np.testing.assert_array_equal(got[..., :3], expected_map(study, key, entry["mask"],
                                                                     top), err_msg=map_name)
            figure = page.locator(f'figure[data-figure="{map_name}"]')
            assert figure.locator(".map-label").text_content() == manifest["map_labels"][map_name]
            assert figure.locator(".bar-low").text_content() == "0"
            assert float(figure.locator(".bar-high").text_content()) == pytest.approx(top, 5e-3)
            if map_name != "sigma":
                statistic = entry["statistics"][map_name]
                text = figure.locator(".statistic").text_content()
                assert text.startswith(statistic["name"] + ": ")
                assert float(text.rsplit(" ", 1)[1]) == pytest.approx(statistic["value"], 5e-3)
        cells = page.locator("#pair-scores tr[data-metric] td").all_text_contents()
        assert cells == [text for cell in entry["scores"] for text in (cell["text"],
                                                                       cell["floor"])]

    check(0)
    if len(images) > 3:  # a third entry to flip to
        count = drawn(page)
        press_keys(page, "3")
        wait_drawn(page, count, 2)
        page.wait_for_function("() => report.pair === 2")
        check(2)
        count = drawn(page)
        press_keys(page, str(len(images)))  # the reference keeps the last entry's pair
        wait_drawn(page, count, len(images) - 1)
        assert page.evaluate("() => report.pair") == 2
        check(2)
    if name == FRESNEL:
        assert images[0]["mask"]  # the grey outside the water was checked above


def test_the_settings_dialog_shows_the_render_settings(open_page, study):
    from experiments.report.figures import study_cache_dir

    page = open_comparison(open_page, study, FRESNEL)
    images = manifest_of(page)["images"]
    dialog = page.locator("#settings")
    for i in (0, len(images) - 1):
        page.locator("#toolbar button.settings").nth(i).click()
        page.wait_for_function("() => document.getElementById('settings').open")
        render = images[i]["settings"].removesuffix("/meta")
        meta = json.loads((study_cache_dir(study) / render / "meta.json").read_text())
        meta.pop("files", None)
        assert json.loads(page.locator("#settings-text").text_content()) == meta
        assert images[i]["label"] in page.locator("#settings-title").text_content()
        dialog.locator("button").click()
        page.wait_for_function("() => !document.getElementById('settings').open")


def test_a_link_to_an_image_opens_the_page_at_that_image(open_page, study):
    page = open_page(study / "report" / "index.html")
    target = (study / "report" / "pages" / FRESNEL).as_uri()
    page.goto(f"{target}#image=schlick")
    page.wait_for_function("() => document.body.dataset.ready === 'true'")
    assert page.evaluate("() => [report.current, report.pair]") == [2, 2]
    page.goto(f"{target}#image=reference")  # the same document: a hash change
    page.wait_for_function("() => document.body.dataset.image === '3'")
    assert page.evaluate("() => report.pair") == 2


def test_the_wipe_handle_moves_the_divider_not_the_views(open_page, study):
    page = open_comparison(open_page, study)
    slider = page.locator("img-comparison-slider")
    assert slider.evaluate("(s) => s.value") == 50
    drag(slider, -120, 0)  # from the centre, where the handle is
    page.wait_for_function("() => document.querySelector('img-comparison-slider').value < 40")
    assert all(t["scale"] == 1 and t["x"] == 0 and t["y"] == 0
               for t in page.evaluate("() => report.transforms()"))
    first, second = (page.locator(f"#wipe-{side}") for side in ("first", "second"))
    assert (first.input_value(), second.input_value()) == ("0", "1")  # seed | reference
    wipe = [page.locator(f'canvas[data-view="wipe-{side}"]') for side in ("first", "second")]
    assert (canvas_rgba(wipe[0]) != canvas_rgba(wipe[1])).any()
    second.select_option("0")  # seed on both sides: the two canvases become the same
    page.wait_for_function("""() => {
        const bytes = (view) => {
            const canvas = document.querySelector(`canvas[data-view="${view}"]`);
            return canvas.getContext("2d").getImageData(0, 0, canvas.width, canvas.height).data;
        };
        const [a, b] = [bytes("wipe-first"), bytes("wipe-second")];
        return a.length === b.length && a.every((value, i) => value === b[i]);
    }""")
    np.testing.assert_array_equal(canvas_rgba(wipe[0]), canvas_rgba(wipe[1]))
