"""Figures, tables and regression thresholds, from a study run on known render directories."""

import math

import numpy as np
import pandas as pd
import pytest

from experiments.measure import thresholds as th
from experiments.report.figures import crop_box
from experiments.report.sweep_figures import sweep_values
from experiments.report.tables import format_score, summary_table, to_latex, to_markdown
from experiments.study import runner
from experiments.study.plan import make_plan
from experiments.study.results import read_results
from experiments.study.study_file import study_from_dict
from tests.experiments.study_fixtures import STUDY, VARIANTS, fill_cache
from waterbench.cli import main


@pytest.fixture(scope="module")
def finished(tmp_path_factory):
    out = tmp_path_factory.mktemp("study") / "out"
    study = study_from_dict(dict(STUDY), "synthetic.toml", known_variants=VARIANTS)
    fill_cache(make_plan(study, VARIANTS), out / "renders")
    runner.run_study(study, out, show_progress=False, variants=VARIANTS)
    return out


def test_figures_from_results_and_cached_renders_only(finished, capsys):
    assert main(["study", "figures", str(finished)]) == 0
    assert str(finished / "figures") in capsys.readouterr().out
    names = {p.name for p in (finished / "figures").iterdir()}
    for effect in ("geometry", "caustics", "composite", "shadows"):
        assert {f"crops_{effect}.pdf", f"crops_{effect}.png"} <= names
    assert {"sweep_realtime_caustic_map_size.pdf", "summary.md", "summary.tex", "paper.md",
            "paper.tex"} <= names
    pdf = (finished / "figures" / "crops_composite.pdf").read_bytes()
    assert b"/FontFile2" in pdf and b"/Type3" not in pdf  # TrueType (fonttype 42) embedded
    assert (finished / "figures" / "crops_composite.png").read_bytes()[:4] == b"\x89PNG"
    assert not list(finished.rglob("*.part"))


def test_summary_table_marks_unresolved_scores(finished):
    table = summary_table(read_results(finished))
    assert len(table) == 9 + 1  # nine effects at seed, plus geometry normal_map
    row = table[(table.effect == "composite")].iloc[0]
    assert row["ssim"] and not row["ssim"].endswith("*")
    markdown = to_markdown(table)
    assert markdown.splitlines()[0].startswith("| scene | effect | variant |")
    latex = to_latex(table)
    assert "\\toprule" in latex and "position\\_error" in latex
    assert format_score(0.5, False) == "0.5000*" and format_score(math.inf, True) == "inf"


def test_crop_box_and_sweep_positions():
    mask = np.zeros((20, 30), bool)
    mask[5:8, 10:12] = True
    rows, cols = crop_box(mask, mask.shape, margin=2)
    assert (rows.start, rows.stop, cols.start, cols.stop) == (3, 10, 8, 14)
    x, labels = sweep_values(pd.Series(["0.5", "2", "1"]))
    assert labels is None and list(x) == [0.5, 2.0, 1.0]
    x, labels = sweep_values(pd.Series(["front", "back", "front"]))
    assert labels == ["front", "back"] and list(x) == [0, 1, 0]


def test_bless_then_check_holds_and_a_degraded_score_fails(finished, tmp_path):
    table = read_results(finished)
    path = tmp_path / "thresholds.toml"
    assert th.bless(table, "synthetic", path, margin=0.1) == 1
    bounds = th.load_thresholds(path)
    assert bounds.study == "synthetic" and bounds.version == 1
    assert th.check(table, bounds) == []
    assert th.checked_count(table, bounds) == len(th.baseline(table))
    kind, bound = bounds.bounds[("pool", "composite", "ssim")]
    assert kind == "min"
    worse = table.copy()
    pick = (worse.effect == "composite") & (worse.metric == "ssim") & (worse.parameter == "")
    worse.loc[pick, "score"] = bound - 0.01
    failures = th.check(worse, bounds)
    assert [(f.effect, f.metric) for f in failures] == [("composite", "ssim")]
    assert "composite ssim" in str(failures[0])
    assert "blessed" in str(failures[0])  # both intervals are named
    before = path.read_text()
    th.check(worse, bounds)
    assert path.read_text() == before  # checking never rewrites the file
    assert th.bless(table, "synthetic", path) == 2


def test_bound_directions_without_an_interval_use_the_relative_margin():
    slack = th.ABSOLUTE_SLACK
    assert th.bound_for("ssim", 0.9, 0.1) == ("min", pytest.approx(0.9 - 0.09 - slack))
    assert th.bound_for("mae", 0.2, 0.1) == ("max", pytest.approx(0.2 + 0.02 + slack))


def test_a_bound_lies_sqrt2_half_widths_of_the_blessed_interval_beyond_the_score():
    slack = th.ABSOLUTE_SLACK
    kind, bound = th.bound_for("ssim", 0.9, 0.5, 0.88, 0.92)  # the margin is not used
    assert kind == "min" and bound == pytest.approx(0.9 - 2**0.5 * 0.02 - slack)
    kind, bound = th.bound_for("flip", 0.1, 0.5, 0.09, 0.11)
    assert kind == "max" and bound == pytest.approx(0.1 + 2**0.5 * 0.01 + slack)
    # an exact score (every seed alike) keeps only the slack for the last digits
    assert th.bound_for("mae", 0.2, 0.5, 0.2, 0.2)[1] == pytest.approx(0.2 + slack)


def test_a_new_run_of_the_same_code_rarely_crosses_a_bound_and_a_shift_does():
    """The size and power of the bound, on simulated studies: per-seed scores of K = 4 seeds
    around one true value; blessing one run and checking a second, independent run."""
    rng = np.random.default_rng(7)
    from experiments.measure.seed_statistics import mean_interval

    crossed, shifted_crossed, trials = 0, 0, 2000
    for _ in range(trials):
        blessed = mean_interval(0.8 + 0.01 * rng.standard_normal(4))
        _, bound = th.bound_for("ssim", *blessed[:1], 0.0, *blessed[1:])
        crossed += mean_interval(0.8 + 0.01 * rng.standard_normal(4))[0] < bound
        shifted_crossed += mean_interval(0.76 + 0.01 * rng.standard_normal(4))[0] < bound
    assert crossed / trials < 0.03  # one-sided: about 2.5 %, less with the t quantile
    assert shifted_crossed / trials > 0.9  # four per-seed standard deviations worse


def test_bad_thresholds_file_is_a_user_error(tmp_path):
    path = tmp_path / "t.toml"
    path.write_text('version = 1\n[pool.caustics]\nssim = { max = 0.5 }\n')
    with pytest.raises(th.ThresholdError, match="pool.caustics.ssim"):
        th.load_thresholds(path)


def test_cli_check_and_bless(finished, tmp_path, capsys):
    path = tmp_path / "thresholds.toml"
    assert main(["study", "bless", str(finished), "--thresholds", str(path)]) == 0
    assert main(["study", "check", str(finished), "--thresholds", str(path)]) == 0
    out = capsys.readouterr().out
    assert "bounds hold" in out and "version 1" in out
    text = path.read_text().replace("[pool.composite]\nciede2000 = { max = ",
                                    "[pool.composite]\nciede2000 = { max = -")
    path.write_text(text)
    assert main(["study", "check", str(finished), "--thresholds", str(path)]) == 1
    assert "FAIL pool composite ciede2000" in capsys.readouterr().out


def test_shipped_thresholds_file_is_valid():
    bounds = th.load_thresholds()
    assert bounds.study == "smoke" and bounds.version >= 1
    assert {effect for _, effect, _ in bounds.bounds} >= {"caustics", "composite", "shadows"}
