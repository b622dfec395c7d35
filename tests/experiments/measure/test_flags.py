"""Worse-than-seed flags: the rule, the results column, the tables' mark and `study run`."""

import math

import numpy as np
import pytest

from experiments.measure.flags import WORSE_MARK, error_scale, flag_lines, is_worse, worse_than_seed
from tests.experiments.results_fixtures import result_row, results_table


@pytest.mark.parametrize("metric, score, seed, floor, worse", [
    ("mae", 0.045, 0.0043, 0.001, True),     # the PCF finding: 10x the seed's MAE
    ("mae", 0.0050, 0.0043, 0.001, False),   # worse, but within the noise floor
    ("mae", 0.0020, 0.0043, 0.001, False),   # better
    ("ssim", 0.80, 0.90, 0.95, True),        # 1 - ssim: 0.20 - 0.10 > 0.05
    ("ssim", 0.88, 0.90, 0.95, False),       # 0.12 - 0.10 < 0.05
    ("psnr", 20.0, 30.0, 25.0, True),        # mse 0.01 - 0.001 > 0.00316
    ("psnr", 29.0, 30.0, 25.0, False),
    ("psnr", 30.0, math.inf, 40.0, True),    # the seed matched exactly
    ("mae", math.nan, 0.1, 0.01, False),
    ("mae", 0.5, 0.1, math.nan, False),
])
def test_rule(metric, score, seed, floor, worse):
    assert bool(is_worse(metric, score, seed, floor)) is worse


def test_error_scale_and_the_larger_floor():
    assert error_scale("ssim", [1.0, 0.25]).tolist() == [0.0, 0.75]
    assert error_scale("psnr", [20.0, math.inf]).tolist() == pytest.approx([0.01, 0.0])
    assert error_scale("false_light", [0.3]).tolist() == [0.3]
    assert not is_worse("mae", 0.2, 0.1, 0.05, seed_noise_floor=0.15)
    assert is_worse("mae", 0.2, 0.1, 0.05, seed_noise_floor=0.02)


def test_column_compares_with_the_seed_at_the_same_point():
    table = results_table([
        result_row(variant="seed", score=0.0043, noise_floor=0.001),
        result_row(variant="pcf", score=0.045, noise_floor=0.001),
        result_row(variant="pcf", metric="ssim", score=0.97, noise_floor=0.99),
        result_row(variant="seed", metric="ssim", score=0.98, noise_floor=0.99),
        # a sweep point: seed worse there, so pcf is not flagged
        result_row(variant="seed", score=0.2, parameter="realtime.shadow_bias", value="0.02"),
        result_row(variant="pcf", score=0.1, parameter="realtime.shadow_bias", value="0.02"),
        # no seed row in scene pond
        result_row(scene="pond", variant="pcf", score=9.0),
    ])
    assert table.worse_than_seed.tolist() == [False, True, False, False, False, False, False]
    assert worse_than_seed(table.iloc[[1, 0]]).tolist() == [True, False]  # order kept
    assert worse_than_seed(table.iloc[:0]).empty


def test_flag_lines_name_each_flagged_variant_once():
    table = results_table([
        result_row(effect="shadows", variant="seed", score=0.0043, noise_floor=0.001),
        result_row(effect="shadows", variant="pcf", score=0.045, noise_floor=0.001),
        result_row(effect="shadows", variant="seed", score=0.01, parameter="p", value="1"),
        result_row(effect="shadows", variant="pcf", score=0.05, parameter="p", value="1"),
        result_row(effect="shadows", variant="pcf", metric="rmse", score=0.0),
        result_row(effect="shadows", variant="seed", metric="rmse", score=0.5),
    ])
    lines = flag_lines(table)
    assert len(lines) == 1
    assert lines[0].startswith("worse than seed: pool shadows pcf mae: baseline: 0.045 vs seed")
    assert "p=1: 0.05 vs seed 0.01" in lines[0]
    assert flag_lines(table[table.variant == "seed"]) == []
    assert WORSE_MARK == "\u2020" and np.dtype(table.worse_than_seed.dtype) == bool


def test_study_run_prints_the_flagged_variants_and_results_carry_the_column(tmp_path, capsys):
    from experiments.runs.cache import render_dir
    from experiments.study.plan import make_plan
    from experiments.study.results import read_results
    from experiments.study.runner import known_variants
    from experiments.study.study_file import load_study
    from tests.experiments.study_fixtures import synthetic_buffers, write_render_dir
    from waterbench.cli import main

    path = tmp_path / "flags.toml"
    path.write_text('name = "flags"\nscenes = ["pool"]\neffects = ["fresnel"]\n'
                    'size = [48, 40]\nquality = "preview"\nmetrics = ["mae"]\n'
                    '[variants]\nfresnel = ["seed", "schlick"]\n')
    plan = make_plan(load_study(path, known_variants()), known_variants())
    out = tmp_path / "out"
    for spec in plan.renders.values():
        if spec["renderer"] == "reference":
            seed = spec["options"]["seed"]
            buffers = synthetic_buffers(noise=0.002 * seed, seed=seed)
        else:  # schlick made far worse than seed
            worse = spec["options"]["variants"]["fresnel"] == "schlick"
            buffers = synthetic_buffers(offset=0.3 if worse else 0.05)
        write_render_dir(render_dir(out / "renders", spec), buffers, spec["renderer"])
    assert main(["study", "run", str(path), "--out", str(out), "--no-progress"]) == 0
    printed = capsys.readouterr().out.strip().splitlines()
    assert printed[-1].startswith("worse than seed: pool fresnel schlick mae: baseline: ")
    assert not any(line.startswith("worse than seed") for line in printed[:-1])
    table = read_results(out).set_index("variant")
    assert table.loc["schlick", "worse_than_seed"] and not table.loc["seed", "worse_than_seed"]
