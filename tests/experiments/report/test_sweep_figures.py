"""Sweep figures from a results table built in memory: every metric, acne against
peter-panning on one panel, log axes where the values span decades, and the files written."""

import numpy as np
import pytest

from experiments.report.figures import make_figures
from experiments.report.sweep_figures import axis_scale, error_scale, panels, sweep_figure
from experiments.study import results
from scene.files import write_json
from tests.experiments.results_fixtures import result_row, results_table

BIASES = ["0", "0.002", "0.02"]
MAP_SIZES = ["32", "128", "512"]
SHADOW_METRICS = ("mae", "rmse", "ssim", "false_shadow", "false_light")


def sweep_rows() -> list[dict]:
    rows = []
    for variant, scale in (("seed", 1.0), ("pcf", 0.5)):
        for i, value in enumerate(BIASES):  # acne falls with the bias, peter-panning grows
            scores = {"mae": 0.05 * scale, "rmse": 0.1 * scale, "ssim": 0.9,
                      "false_shadow": [0.3, 0.1, 0.0][i] * scale,
                      "false_light": [0.0, 0.05, 0.4][i] * scale}
            floors = {"ssim": 0.99}
            rows += [result_row(effect="shadows", variant=variant, metric=m, score=scores[m],
                                noise_floor=floors.get(m, 0.001),
                                parameter="realtime.shadow_bias", value=value)
                     for m in SHADOW_METRICS]
    for value in MAP_SIZES:
        rows += [result_row(effect="caustics", metric=m, score=0.1, noise_floor=0.01,
                            parameter="realtime.caustic_map_size", value=value)
                 for m in ("mae", "rmse", "ssim")]
        rows.append(result_row(effect="shadows", metric="false_light", score=0.1,
                               parameter="realtime.caustic_map_size", value=value))
    rows += [result_row(effect=e, metric="mae", score=0.1) for e in ("shadows", "caustics")]
    return rows


def test_panels_put_acne_and_peter_panning_together():
    assert panels("shadows", SHADOW_METRICS) == [("mae",), ("rmse",), ("ssim",),
                                                 ("false_shadow", "false_light")]
    assert panels("shadows", ("false_light", "mae")) == [("mae",), ("false_light",)]
    assert panels("composite", ("flip", "ssim")) == [("ssim",), ("flip",)]


@pytest.mark.parametrize("values, scale", [
    ([0, 0.002, 0.02], "symlog"), ([32, 128, 512], "log"), ([0.0, 0.02, 0.05], "linear"),
    ([3, 6, 9, 15], "linear"), ([0, 0.5], "linear"), ([-0.01, 0.001, 0.1], "symlog"),
])
def test_axis_scale(values, scale):
    assert axis_scale(values)[0] == scale


def test_axis_scale_options():
    assert axis_scale([32, 128, 512]) == ("log", {"base": 2})
    assert axis_scale([0.001, 0.01, 0.1]) == ("log", {"base": 10})
    assert axis_scale([0, 0.002, 0.02]) == ("symlog", {"linthresh": 0.002, "linscale": 0.5})


def test_error_scale_is_logarithmic_only_over_two_decades():
    assert error_scale([0.5, 0.004, 0.0003]) == ("log", {})
    assert error_scale([0.5, 0.0, 0.0003]) == ("symlog", {"linthresh": 0.0003, "linscale": 0.3})
    assert error_scale([0.5, 0.1, 0.02])[0] == "linear"
    assert error_scale([0.5, -0.1, 0.0003])[0] == "linear"
    assert error_scale([0.0, 0.0])[0] == "linear"


def test_bias_sweep_has_every_metric_and_the_crossing():
    import matplotlib.pyplot as plt

    figure = sweep_figure(results_table(sweep_rows()), "realtime.shadow_bias")
    try:
        assert len(figure.axes) == 4  # shadows: mae, rmse, ssim, acne vs peter-panning
        titles = [ax.get_title() for ax in figure.axes]
        assert titles[:3] == ["shadows: MAE", "shadows: RMSE", "shadows: SSIM"]
        trade_off = figure.axes[3]
        assert trade_off.get_title() == "shadows: acne vs peter-panning"
        lines = {line.get_label(): line for line in trade_off.get_lines()}
        assert set(lines) == {f"pool {v}: {m}" for v in ("seed", "pcf") for m in (
            "false shadow (acne)", "false light (peter-panning)")}
        acne = np.asarray(lines["pool seed: false shadow (acne)"].get_ydata(), float)
        light = np.asarray(lines["pool seed: false light (peter-panning)"].get_ydata(), float)
        assert np.sign(acne - light)[0] > 0 > np.sign(acne - light)[-1]  # they cross
        assert all(ax.get_xscale() == "symlog" for ax in figure.axes)
        assert list(lines["pool seed: false shadow (acne)"].get_xdata()) == [0, 0.002, 0.02]
    finally:
        plt.close(figure)


def test_map_size_sweep_has_one_axes_per_effect_and_metric():
    import matplotlib.pyplot as plt

    figure = sweep_figure(results_table(sweep_rows()), "realtime.caustic_map_size")
    try:
        assert [ax.get_title() for ax in figure.axes] == [
            "caustics: MAE", "caustics: RMSE", "caustics: SSIM", "shadows: false light"]
        assert all(ax.get_xscale() == "log" for ax in figure.axes)
        assert all(len(ax.collections) == 1 for ax in figure.axes)  # one noise band per line
    finally:
        plt.close(figure)


def test_make_figures_writes_the_sweeps_and_the_tables(tmp_path):
    results.write_results(tmp_path, sweep_rows())
    (tmp_path / "renders").mkdir()
    write_json(tmp_path / "study.json", {"name": "synthetic", "source": "synthetic.toml",
                                         "cache_dir": str(tmp_path / "renders")})
    written = {p.name for p in make_figures(tmp_path)}
    assert {"sweep_realtime_shadow_bias.pdf", "sweep_realtime_shadow_bias.png",
            "sweep_realtime_caustic_map_size.pdf", "paper.md", "paper.tex",
            "summary.md"} <= written
    for name in written:
        assert (tmp_path / "figures" / name).stat().st_size > 0


def test_points_whose_render_failed_are_left_out_and_named():
    import matplotlib.pyplot as plt
    import pandas as pd

    rows = [r for r in sweep_rows() if not (r["effect"] == "caustics" and r["value"] == "128")]
    missing = pd.DataFrame([{"scene": "pool", "effect": "caustics", "variant": "seed",
                             "parameter": "realtime.caustic_map_size", "value": "128",
                             "metric": m} for m in ("mae", "rmse", "ssim")])
    figure = sweep_figure(results_table(rows), "realtime.caustic_map_size", missing)
    try:
        caustics = figure.axes[0]
        assert list(caustics.get_lines()[0].get_xdata()) == [32, 512]
        assert [t.get_text() for t in caustics.texts] == [
            "not shown, a render failed: pool seed at 128"]
        assert not figure.axes[3].texts  # shadows lost nothing
        assert "a render failed" in figure._suptitle.get_text()
    finally:
        plt.close(figure)


def test_a_category_whose_render_failed_keeps_the_others_in_place():
    import matplotlib.pyplot as plt
    import pandas as pd

    rows = [result_row(effect="shadows", metric="mae", score=s, parameter="realtime.culling",
                       value=v) for v, s in (("back", 0.1), ("none", 0.3))]
    missing = pd.DataFrame([{"scene": "pool", "effect": "shadows", "variant": "seed",
                             "parameter": "realtime.culling", "value": "front",
                             "metric": "mae"}])
    table = results_table(rows)
    figure = sweep_figure(table, "realtime.culling", missing)
    try:
        ax = figure.axes[0]
        labels = [t.get_text() for t in ax.get_xticklabels()]
        x = list(ax.get_lines()[0].get_xdata())
        assert [labels[int(i)] for i in x] == ["back", "none"] and "front" in labels
    finally:
        plt.close(figure)
