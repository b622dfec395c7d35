"""Kernels that are compiled once: the same code in every process (Dr.Jit's on-disk cache then
serves it), and one kernel for every half, seed and lane count of a render, so that nothing a
render varies is compiled into its kernels as a constant."""

from __future__ import annotations

import numpy as np
import pytest

from tests.reference.reference_scenes import small_pool

pytestmark = pytest.mark.mitsuba


def jit_hashes(dr) -> list[str]:
    return [entry["hash"] for entry in dr.kernel_history([dr.KernelType.JIT])]


def test_a_gather_is_the_same_kernel_whatever_the_alignment_of_its_array():
    # arrays made from numpy keep numpy's memory, whose alignment changes from run to run;
    # a packet gather (chosen only for 64-byte aligned arrays) made the code depend on it
    from reference.backend import activate

    mi = activate()
    import drjit as dr

    buffer = np.zeros(4096 + 32, np.float32)
    aligned = (-(buffer.ctypes.data // 4)) % 16  # the first float on a 64-byte boundary
    runs = []
    for shift in (0, 1):  # 64-byte aligned, then 4 bytes off
        data = buffer[aligned + shift:aligned + shift + 4096]
        data[:] = np.arange(4096)
        with dr.scoped_set_flag(dr.JitFlag.KernelHistory):
            value = dr.gather(mi.Vector4f, mi.Float(data), dr.arange(mi.UInt32, 1024))
            dr.eval(value)
            runs.append(jit_hashes(dr))
        np.testing.assert_array_equal(np.asarray(value.y), 4 * np.arange(1024) + 1)
    assert len(runs[0]) == 1 and runs[0] == runs[1]


def test_every_half_and_every_seed_of_the_view_runs_the_same_kernels(wavy_hybrid):
    from reference.backend import activate

    mi = activate()
    import drjit as dr

    from reference.render import view_halves
    from reference.water_path import WaterPathIntegrator

    scene, hybrid, _ = wavy_hybrid
    view = WaterPathIntegrator(hybrid.water, scene.water, max_depth=4, sun=scene.sun)
    # the first render of a scene also builds what Mitsuba makes on first use (its emitters'
    # sampling tables), which orders that kernel's inputs differently: compiled once more
    view_halves(mi, hybrid, view, lambda k: None, spp=8, seed=5)
    runs = []
    for seed in (0, 1):
        with dr.scoped_set_flag(dr.JitFlag.KernelHistory):
            halves = view_halves(mi, hybrid, view, lambda k: None, spp=8, seed=seed)
            runs.append(jit_hashes(dr))
        assert not np.array_equal(halves[0], halves[1])  # different samples, same code
    per_half = len(runs[0]) // 2
    assert per_half >= 1 and runs[0][:per_half] == runs[0][per_half:]
    assert runs[0] == runs[1]


def test_the_terms_run_one_kernel_for_any_number_of_lanes(wavy_hybrid):
    from reference.backend import activate

    activate()
    import drjit as dr

    from reference.terms import estimate_radiance, pixel_rays
    from reference.water_path import WaterPathIntegrator

    scene, hybrid, _ = wavy_hybrid
    rays = pixel_rays(hybrid.scene.sensors()[0], (16, 16))
    paths = WaterPathIntegrator(hybrid.water, scene.water, max_depth=4, split_first=False)
    estimate_radiance(hybrid, paths, rays, False, np.ones(256, bool), 2, seed=1)  # first use
    runs = []
    for lanes in (256, 100):
        active = np.arange(256) < lanes
        with dr.scoped_set_flag(dr.JitFlag.KernelHistory):
            mean = estimate_radiance(hybrid, paths, rays, False, active, 2, seed=0)[0]
            runs.append(jit_hashes(dr))
        assert np.all(mean[lanes:] == 0.0) and np.any(mean[:lanes] > 0.0)
    assert runs[0] == runs[1]


def test_every_kernel_of_a_render_reads_its_arrays_as_aligned(tmp_path, preview_quality):
    # a load compiled as unaligned ("align 1") reads an array whose start numpy chose, and
    # would be compiled the other way in a run where that memory started on 64 bytes
    import dataclasses

    from reference.backend import activate

    activate()
    import drjit as dr

    from reference import render_reference

    quality = dataclasses.replace(preview_quality, photons=1 << 20, water_resolution=64)
    scene = small_pool(waves=True, absorption=(0.3, 0.15, 0.1))
    with dr.scoped_set_flag(dr.JitFlag.KernelHistory):
        render_reference(scene, tmp_path, size=(24, 16), quality=quality, seed=3)
        code = [entry["ir"].getvalue() for entry in dr.kernel_history([dr.KernelType.JIT])]
    assert len(code) > 50  # the light tracer, direct light, view and terms all ran
    unaligned = [ir for ir in code if " align 1," in ir]
    assert not unaligned, f"{len(unaligned)} of {len(code)} kernels read unaligned arrays"


def test_an_aligned_copy_starts_on_64_bytes_and_holds_the_values():
    from reference.arrays import aligned

    values = np.arange(37, dtype=np.float64).reshape(37, 1)[1:]  # a view, offset by 8 bytes
    for dtype in (np.float32, np.uint32, np.bool_):
        copy = aligned(values, dtype)
        assert copy.ctypes.data % 64 == 0 and copy.flags.c_contiguous
        assert copy.dtype == dtype and copy.shape == values.shape
        np.testing.assert_array_equal(copy, values.astype(dtype))
