"""Hypothesis strategies for damaged text files, and the check every fuzzed run must pass."""

from __future__ import annotations

import contextlib
import io
import re

from hypothesis import strategies as st

NUMBER = re.compile(rb"(?<![\w.])-?\d+(\.\d+)?([eE][-+]?\d+)?(?![\w.])")
VALUE = re.compile(rb"=\s*([^\n#]+)")
ODD_NUMBERS = [b"1e308", b"-1e308", b"1e-320", b"nan", b"inf", b"-inf", b"+nan",
               b"99999999999999999999999", b"0", b"-0.0", b"1e400", b"-9223372036854775809"]
WRONG_TYPES = [b'"text"', b"true", b"[]", b"[1, 2]", b"{}", b'{ a = 1 }', b"1979-05-27",
               b'[[1]]', b"0x1F", b"'x'", b"[1.0, \"a\", 3.0]"]


def _replace_nth(pattern, data: bytes, n: int, new: bytes, group: int = 0) -> bytes:
    matches = list(pattern.finditer(data))
    if not matches:
        return data + b"\n" + new
    m = matches[n % len(matches)]
    return data[:m.start(group)] + new + data[m.end(group):]


def mutated(text: bytes):
    """Strategy: one or two damages of a valid file's bytes."""
    n = st.integers(0, 10_000)
    damage = st.one_of(
        st.binary(min_size=0, max_size=400),  # anything at all
        st.tuples(n).map(lambda t: text[:t[0] % (len(text) + 1)]),  # truncated
        st.just(b"\xef\xbb\xbf" + text),  # a byte-order mark
        st.tuples(n, st.binary(min_size=1, max_size=4)).map(  # bytes that are not UTF-8
            lambda t: text[:t[0] % len(text)] + b"\xff" + t[1] + text[t[0] % len(text):]),
        st.tuples(n, st.sampled_from(ODD_NUMBERS)).map(
            lambda t: _replace_nth(NUMBER, text, t[0], t[1])),
        st.tuples(n, st.sampled_from(WRONG_TYPES + ODD_NUMBERS)).map(
            lambda t: _replace_nth(VALUE, text, t[0], t[1], 1)),
        st.tuples(st.integers(1, 5000), st.sampled_from([b"[", b"{a="])).map(  # deep nesting
            lambda t: text + b"\ndeep = " + t[1] * t[0] + b"1" + (
                b"]" if t[1] == b"[" else b"}") * t[0] + b"\n"),
        st.tuples(n).map(lambda t: _duplicate_line(text, t[0])),
        st.tuples(n, st.sampled_from([b"bogus = 1", b"[bogus]", b"[[bogus]]"])).map(
            lambda t: _insert_line(text, t[0], t[1])),
    )
    return st.one_of(damage, st.tuples(damage, n, n).map(
        lambda t: t[0][:t[1] % (len(t[0]) + 1)] + t[0][t[2] % (len(t[0]) + 1):]))


def _lines(text: bytes) -> list[bytes]:
    return text.split(b"\n")


def _duplicate_line(text: bytes, n: int) -> bytes:
    lines = _lines(text)
    keyed = [i for i, line in enumerate(lines) if b"=" in line] or [0]
    i = keyed[n % len(keyed)]
    return b"\n".join(lines[:i + 1] + [lines[i]] + lines[i + 1:])


def _insert_line(text: bytes, n: int, line: bytes) -> bytes:
    lines = _lines(text)
    i = n % (len(lines) + 1)
    return b"\n".join(lines[:i] + [line] + lines[i:])


def run_cli(argv) -> tuple[int, str, str]:
    """``waterbench.cli.main(argv)`` with stdout and stderr captured."""
    from waterbench.cli import main

    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main(list(argv))
    return code, out.getvalue(), err.getvalue()


def assert_clean_failure(code: int, err: str, names) -> None:
    """Exit 2 with exactly one line on stderr, naming the file (one of ``names``)."""
    assert code == 2, (code, err)
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("waterbench: error: "), err
    assert "Traceback" not in err
    assert any(str(name) in lines[0] for name in names), (names, err)
