"""ruff passes with the settings in pyproject.toml."""

import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def test_ruff_passes():
    ruff = shutil.which("ruff") or str(Path(sys.executable).parent / "ruff")
    result = subprocess.run([ruff, "check", str(ROOT)], capture_output=True, text=True,
                            cwd=ROOT, timeout=120)
    assert result.returncode == 0, result.stdout + result.stderr


def test_scene_package_imports_no_renderer():
    code = ("import sys, scene, scene.geometry, scene.images, scene.optics, scene.patterns;"
            "bad = [m for m in ('moderngl', 'mitsuba', 'drjit', 'realtime', 'reference')"
            " if m in sys.modules]; print(bad); sys.exit(1 if bad else 0)")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                            cwd=ROOT, timeout=60)
    assert result.returncode == 0, result.stdout + result.stderr


def _imported_packages(package: str) -> set[str]:
    import ast

    found = set()
    for path in (ROOT / package).rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Import):
                found |= {alias.name.split(".")[0] for alias in node.names}
            elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
                found.add(node.module.split(".")[0])
    return found


def test_dependency_rule():
    forbidden = {"scene": {"realtime", "reference", "experiments", "moderngl", "mitsuba",
                           "drjit"},
                 "realtime": {"reference", "experiments", "mitsuba", "drjit"},
                 "reference": {"realtime", "experiments", "moderngl"}}
    for package, bad in forbidden.items():
        assert not (_imported_packages(package) & bad), package
