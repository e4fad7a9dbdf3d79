"""The contract under fuzzing: whatever the input, ``ddp`` answers with exit 0, 1 or 2,
never 3 (a bug), never a traceback on stderr, and an exit 2 says ``FILE:LINE:COL: ...``.

Hypothesis strategies for activation logs (CSV text, Parquet tables), shell lines,
arenas (TOML text) and chronicles (text), each run in-process through
``ddp.cli.main``. Examples are bounded and derandomized (the same examples every run,
no example database written), so that the file runs in CI in well under a minute.
``ddp plan`` is not fuzzed here.
"""

from __future__ import annotations

import io
import itertools
import re
import sys
from pathlib import Path

import numpy as np
import polars as pl
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from ddp.cli import BUG_EXIT, main

ROOT = Path(__file__).resolve().parents[1]
RUN_DIR = ROOT / "tests" / "beliefbase" / "data" / "run"
ARENA = (ROOT / "examples" / "example1" / "arena.toml").read_text()
CHRONICLE = (ROOT / "chronicles" / "inroom.chr").read_text()
LOCATED = re.compile(r"^.+:\d+:\d+: \S.*$")

FUZZ = settings(
    max_examples=60,
    deadline=None,
    derandomize=True,
    database=None,
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
)
_counter = itertools.count()


def scratch(tmp_path: Path) -> Path:
    """A fresh folder per example (tmp_path is shared by a test's examples)."""
    folder = tmp_path / f"ex{next(_counter)}"
    folder.mkdir()
    return folder


def holds_contract(args: list[str], capsys, stdin: str | None = None) -> tuple[int, str]:
    """Run ``ddp ARGS``; assert the contract; the exit code and stderr."""
    old = sys.stdin
    if stdin is not None:
        sys.stdin = io.StringIO(stdin)
    try:
        rc = main(args)
    finally:
        sys.stdin = old
    err = capsys.readouterr().err
    assert rc != BUG_EXIT, err
    assert rc in (0, 1, 2), (rc, err)
    assert "Traceback" not in err and "internal error" not in err, err
    if rc == 2:
        lines = [line for line in err.splitlines() if not line.startswith("warning: ")]
        assert lines and all(LOCATED.match(line) for line in lines), err
    return rc, err


# -- activation logs ----------------------------------------------------------------------

CELLS = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True).map(repr),
    st.integers(-(10**30), 10**30).map(str),
    st.sampled_from(["", "nan", "inf", "-inf", "NaN", "1e400", "0x1p3", '"1"', "1,5", " 2"]),
    st.text(st.characters(codec="utf-8", exclude_categories=["Cs"]), max_size=6),
)
NAMES = st.one_of(
    st.sampled_from(["time", "a", "b", "$\\frac$", "Ti\u00e4me", "", "a b", '"q"']),
    st.text(st.characters(codec="utf-8", exclude_categories=["Cs"]), min_size=1, max_size=5),
)


@st.composite
def csv_logs(draw) -> str:
    names = draw(st.lists(NAMES, min_size=1, max_size=5))
    if draw(st.booleans()):
        names = ["time", *names]
    rows = draw(st.integers(0, 6))
    uniform = draw(st.booleans())
    lines = [",".join(names)]
    for r in range(rows):
        cells = [draw(CELLS) for _ in names]
        if uniform and names[0] == "time":
            cells[0] = repr(r * 0.025)
        lines.append(",".join(cells))
    end = draw(st.sampled_from(["\n", "", "\r\n", "\n\n"]))
    return "\n".join(lines) + end


@given(text=csv_logs())
@FUZZ
def test_fuzz_csv_logs_qa(tmp_path, capsys, text):
    path = scratch(tmp_path) / "log.csv"
    path.write_text(text, encoding="utf-8")
    holds_contract(["qa", "--json", str(path)], capsys)


COLUMNS = st.sampled_from(["float", "int", "text", "bool", "categorical", "list", "null"])


@st.composite
def parquet_frames(draw) -> pl.DataFrame:
    n = draw(st.integers(0, 8))
    times = draw(
        st.one_of(
            st.just(list(np.arange(n) * 0.025)),
            st.lists(st.floats(allow_nan=True, allow_infinity=True), min_size=n, max_size=n),
        )
    )
    data: dict[str, pl.Series] = {}
    if draw(st.booleans()) or n == 0:
        data["time"] = pl.Series("time", times, dtype=pl.Float64)
    for i, kind in enumerate(draw(st.lists(COLUMNS, max_size=3))):
        name = f"s{i}"
        values = draw(st.lists(st.floats(allow_nan=True), min_size=n, max_size=n))
        series = pl.Series(name, values, dtype=pl.Float64)
        if kind == "int":
            series = pl.Series(name, list(range(n)), dtype=pl.Int64)
        elif kind == "text":
            series = series.cast(pl.String)
        elif kind == "bool":
            series = pl.Series(name, [v > 0 for v in np.nan_to_num(values)], dtype=pl.Boolean)
        elif kind == "categorical":
            series = series.cast(pl.String).cast(pl.Categorical)
        elif kind == "list":
            series = pl.Series(name, [[v] for v in values], dtype=pl.List(pl.Float64))
        elif kind == "null":
            series = pl.Series(name, [None] * n, dtype=pl.Float64)
        data[name] = series
    return pl.DataFrame(list(data.values())) if data else pl.DataFrame({"x": []})


@given(frame=parquet_frames(), flip=st.one_of(st.none(), st.integers(0, 10**6)))
@FUZZ
def test_fuzz_parquet_logs_qa(tmp_path, capsys, frame, flip):
    path = scratch(tmp_path) / "log.parquet"
    frame.write_parquet(path)
    if flip is not None:  # a byte flipped somewhere
        data = bytearray(path.read_bytes())
        data[flip % len(data)] ^= 0xFF
        path.write_bytes(bytes(data))
    holds_contract(["qa", "--json", str(path)], capsys)


@given(frame=parquet_frames())
@settings(FUZZ, max_examples=8)
def test_fuzz_parquet_logs_plot(tmp_path, capsys, frame):
    folder = scratch(tmp_path)
    frame.write_parquet(folder / "log.parquet")
    holds_contract(["plot", str(folder / "log.parquet"), "--out", str(folder / "p.svg")], capsys)


# -- shell lines --------------------------------------------------------------------------

TOKENS = st.sampled_from(
    [
        "?-", "at", "why", "assert", "retract", "facts", "events", "goals", "plan", "now",
        "help", "InRoom", "Inroom", "DoorOf", "CloseTo", "At", "InCorridor", "NoSuch", "X",
        "_", "_A", "rooma", "doora", "letter1", "(", ")", ",", ".", "%", "1000", "-1",
        "1e999", "24.0", "nan", " ", "\t", "$", "\\", "\u00e9", "quit",
    ]
)  # fmt: skip
SHELL_LINES = st.lists(
    st.one_of(
        st.lists(TOKENS, max_size=12).map("".join),
        st.lists(TOKENS, max_size=12).map(" ".join),
        st.text(st.characters(codec="utf-8", exclude_categories=["Cs"]), max_size=20),
    ),
    min_size=1,
    max_size=6,
)


@given(lines=SHELL_LINES)
@FUZZ
def test_fuzz_shell_lines(capsys, lines):
    script = "\n".join(line.replace("\n", " ").replace("\r", " ") for line in lines) + "\n"
    rc, err = holds_contract(["shell", str(RUN_DIR)], capsys, stdin=script)
    assert rc in (0, 2)
    assert all(line.startswith("<stdin>:") for line in err.splitlines()), err


# -- arenas and chronicles: the real files, mutated ---------------------------------------

VALUES = st.sampled_from(
    [
        "nan", "inf", "-inf", "1e308", "1e400", "-1", "0", '"a"', "[]", "[nan, 0]", "[1]",
        "[0.0, 0.0, 0.0]", "{}", "true", "\"\"", "=", "[[walls]]", "[arena]", "\u00e9",
        "#", "\"\\u0000\"", "99999999999999999999",
    ]
)  # fmt: skip


@st.composite
def mutated(draw, text: str) -> str:
    """The text with a few of its words replaced, deleted or duplicated, or lines cut."""
    words = re.split(r"(\s+)", text)
    for _ in range(draw(st.integers(1, 4))):
        i = draw(st.integers(0, len(words) - 1))
        action = draw(st.sampled_from(["replace", "delete", "duplicate", "cut"]))
        if action == "replace":
            words[i] = draw(st.one_of(VALUES, st.sampled_from(words)))
        elif action == "delete":
            words[i] = ""
        elif action == "duplicate":
            words[i] = words[i] + " " + words[i]
        else:
            words = words[: i + 1]
            break
    return "".join(words)


@given(text=mutated(ARENA))
@FUZZ
def test_fuzz_arena_files_check(tmp_path, capsys, text):
    path = scratch(tmp_path) / "arena.toml"
    path.write_text(text, encoding="utf-8")
    holds_contract(["check", str(path)], capsys)


CHRONICLE_VALUES = st.sampled_from(
    [
        "1e400s", "1e308s", "3e9s", "nan", "-1s", "0s", "5 s", "t", "t0", "<", "[t0,", "t]",
        "hi(X)", "rise()", "within", "end", "chronicle", "signal", "min=1e400s", "hi=nan",
        "tol=-1", "fact", "at", "trigger", "\u00e9", "InRoom(R)",
    ]
)  # fmt: skip


@st.composite
def mutated_chronicle(draw) -> str:
    words = re.split(r"(\s+)", CHRONICLE)
    for _ in range(draw(st.integers(1, 4))):
        i = draw(st.integers(0, len(words) - 1))
        words[i] = draw(st.one_of(CHRONICLE_VALUES, st.just(""), st.sampled_from(words)))
    return "".join(words)


@given(text=mutated_chronicle(), dt=st.sampled_from(["0.025", "0.1"]))
@FUZZ
def test_fuzz_chronicles_check_and_compile(tmp_path, capsys, text, dt):
    path = scratch(tmp_path) / "c.chr"
    path.write_text(text, encoding="utf-8")
    rc, _ = holds_contract(["check", str(path)], capsys)
    holds_contract(["compile", str(path), "--dt", dt], capsys)
    capsys.readouterr()
    assert rc in (0, 2)
