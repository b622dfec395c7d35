"""Golden images: 128^2 renders of every shipped scene against stored float16 EXRs of the
final image in tests/golden/realtime/. Rewrite them (after a deliberate change) with

    WATERBENCH_UPDATE_GOLDEN=1 .venv/bin/pytest tests/realtime/test_realtime_golden.py
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest

from scene.loading import shipped_scenes

pytestmark = pytest.mark.gl

GOLDEN_DIR = Path(__file__).resolve().parent.parent / "golden" / "realtime"
SIZE = 128
UPDATE = os.environ.get("WATERBENCH_UPDATE_GOLDEN") == "1"


def write_half_exr(path: Path, image: np.ndarray) -> None:
    import OpenEXR

    header = {"compression": OpenEXR.ZIP_COMPRESSION, "type": OpenEXR.scanlineimage}
    channels = {"RGB": np.ascontiguousarray(image.astype(np.float16))}
    with OpenEXR.File(header, channels) as exr:
        exr.write(str(path))


def read_half_exr(path: Path) -> np.ndarray:
    import OpenEXR

    with OpenEXR.File(str(path)) as exr:
        return np.array(exr.channels()["RGB"].pixels, np.float32)


@pytest.mark.parametrize("name", sorted(shipped_scenes()))
def test_final_image_matches_golden(rendered, name):
    buffers, _ = rendered(name, SIZE)
    final = buffers["final"]
    path = GOLDEN_DIR / f"{name}.exr"
    if UPDATE:
        GOLDEN_DIR.mkdir(parents=True, exist_ok=True)
        write_half_exr(path, final)
    assert path.exists(), f"no golden image {path}; set WATERBENCH_UPDATE_GOLDEN=1 to write it"
    golden = read_half_exr(path)
    assert golden.shape == final.shape
    error = np.abs(final - golden) / (np.abs(golden) + 0.05)
    assert error.mean() < 1e-3, error.mean()
    assert np.percentile(error, 99.5) < 0.02, np.percentile(error, 99.5)
