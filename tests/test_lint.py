"""ruff passes with the settings in pyproject.toml."""

import shutil
import subprocess
import sys
from pathlib import Path

from tests import import_graph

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


# What each room may import, besides itself and the standard library: imports point only down,
# from the command line through the report, the study and its runs to the measures, the
# renderers and the scene. Siblings (the two renderers; the report and the viewer) never import
# each other.
_BELOW_MEASURE = {"scene", "realtime", "reference"}
MAY_IMPORT = {
    "scene": set(),
    "realtime": {"scene"},
    "reference": {"scene"},
    "experiments": set(),
    "experiments.measure": _BELOW_MEASURE,
    "experiments.runs": _BELOW_MEASURE | {"experiments.measure"},
    "experiments.study": _BELOW_MEASURE | {"experiments.measure", "experiments.runs"},
    "experiments.report": _BELOW_MEASURE | {"experiments.measure", "experiments.runs",
                                            "experiments.study"},
    "viewer": _BELOW_MEASURE | {"experiments.measure", "experiments.runs"},
}
MAY_IMPORT["waterbench"] = set(MAY_IMPORT)
ROOMS = tuple(MAY_IMPORT)
# Third-party packages a room must not load: the scene is renderer-free, and each renderer
# leaves the other's library alone.
NEVER_LOADS = {"scene": {"moderngl", "mitsuba", "drjit"}, "realtime": {"mitsuba", "drjit"},
               "reference": {"moderngl"}}


def test_every_first_party_module_lives_in_a_room():
    homeless = [m for m in import_graph.modules(ROOT) if import_graph.room(m, ROOMS) is None]
    assert not homeless


def test_no_import_circles():
    assert import_graph.cycles(import_graph.imports(ROOT)) == []


def test_imports_point_only_down():
    wrong = []
    for edge in import_graph.imports(ROOT):
        home = import_graph.room(edge.importer, ROOMS)
        if edge.first_party:
            there = import_graph.room(edge.imported, ROOMS)
            allowed = MAY_IMPORT[home] | {home}
            if there not in allowed:
                wrong.append(f"{edge.importer}:{edge.line} imports {edge.imported}")
        elif edge.imported.split(".")[0] in NEVER_LOADS.get(home.split(".")[0], ()):
            wrong.append(f"{edge.importer}:{edge.line} imports {edge.imported}")
    assert not wrong, "\n".join(wrong)


def test_first_party_imports_inside_functions_say_why():
    """A first-party import belongs at the top of its module; one that stays inside a function
    (to keep a heavy library such as Mitsuba out of a light command) carries a comment."""
    files = import_graph.modules(ROOT)
    unexplained = set()
    for edge in import_graph.imports(ROOT):
        if edge.first_party and edge.in_function:
            path = files[edge.importer]
            line = path.read_text().splitlines()[edge.line - 1]
            if "#" not in line:
                unexplained.add(f"{path.relative_to(ROOT)}:{edge.line}: {line.strip()}")
    assert not unexplained, "\n".join(sorted(unexplained))


def test_the_test_helpers_catch_an_import_circle(tmp_path):
    for name, body in (("scene/__init__.py", ""), ("scene/a.py", "from scene import b\n"),
                       ("scene/b.py", "def f():\n    from scene.a import f  # lazy\n")):
        (tmp_path / name).parent.mkdir(exist_ok=True)
        (tmp_path / name).write_text(body)
    edges = import_graph.imports(tmp_path)
    assert import_graph.cycles(edges) == [["scene.a", "scene.b"]]
    assert [e.in_function for e in edges if e.importer == "scene.b"] == [True]
