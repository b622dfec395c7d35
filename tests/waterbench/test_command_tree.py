"""The command tree of ``waterbench``: every command module imports, every group and command is
listed, ``python -m waterbench`` runs, and a command module that fails to import fails loudly."""

import importlib
import pkgutil
import subprocess
import sys

import pytest
import typer

import waterbench
from waterbench import cli

TOP_LEVEL = ["scenes", "compare", "video", "tune", "view"]
GROUPS = {"scene": ["check", "show"], "render": ["realtime", "reference"],
          "bench": ["realtime", "reference", "study"], "validate": ["reference", "footprint"],
          "study": ["run", "figures", "report", "check", "bless"], "reference": ["bless", "check"]}
MODULES = sorted(m.name for m in pkgutil.iter_modules(waterbench.__path__)
                 if m.name != "__main__")  # __main__ runs the command line when imported


@pytest.mark.parametrize("name", MODULES)
def test_every_module_of_the_command_line_imports(name):
    importlib.import_module(f"waterbench.{name}")


def test_the_command_tree_holds_every_group_and_command_in_order():
    root = typer.main.get_command(cli.app)
    assert list(root.commands) == TOP_LEVEL + list(GROUPS)
    for group, commands in GROUPS.items():
        assert list(root.commands[group].commands) == commands, group


def test_python_m_waterbench_lists_every_group_and_command():
    result = subprocess.run([sys.executable, "-m", "waterbench", "--help"],
                            capture_output=True, text=True, timeout=60)
    assert result.returncode == 0, result.stderr
    rows = [line[2:] for line in result.stdout.splitlines() if line.startswith("│ ")]
    listed = [row.split()[0] for row in rows if row[0] not in " -"]  # not a wrapped line
    assert listed == TOP_LEVEL + list(GROUPS)


def test_a_command_module_that_fails_to_import_fails_the_command_line():
    code = ("import sys; sys.modules['waterbench.study'] = None\n"  # its import now fails
            "import waterbench.cli")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                            timeout=60)
    assert result.returncode != 0
    assert "ModuleNotFoundError" in result.stderr and "waterbench.study" in result.stderr
