"""``waterbench.cli.main``: a usage error (unknown command or option, a missing argument) is
the usage line and one ``Error:`` line with exit status 2, never a traceback; a group called
without a command shows its help."""

import pytest

from waterbench.cli import main


@pytest.mark.parametrize(("argv", "error"), [
    (["nosuch"], "No such command 'nosuch'"),
    (["render", "realtime", "--bogus"], "No such option: --bogus"),
    (["scene", "check"], "Missing argument"),
])
def test_a_usage_error_is_one_error_line_and_exit_2(argv, error, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err
    assert [line for line in err.splitlines() if line.startswith("Error:")] == [
        next(line for line in err.splitlines() if error in line)]


@pytest.mark.parametrize("argv", [[], ["render"], ["study"]])
def test_a_group_without_a_command_shows_its_help(argv, capsys):
    assert main(argv) == 2
    out = capsys.readouterr()
    assert "Usage: waterbench" in out.out + out.err
    assert "Traceback" not in out.err
