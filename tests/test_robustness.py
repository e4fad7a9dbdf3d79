"""Every bad input answered: exit 2 with FILE:LINE:COL (never a traceback), a bug is
exit 3 with a report file, and ``ddp check`` says what ``ddp run`` would say.

A catalogue of hostile inputs, each with the message and the line it must be reported
at; each is tried on ``ddp check`` and ``ddp run`` alike."""

from __future__ import annotations

import errno
import io
import json
import shutil
import sys
import tempfile
from pathlib import Path

import pytest

from ddp.cli import BUG_EXIT, main

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "examples" / "example1"
INROOM = ROOT / "chronicles" / "inroom.chr"
RULES = ROOT / "domains" / "pddl" / "office" / "beliefs.lp"


@pytest.fixture
def folder(tmp_path: Path) -> Path:
    dst = tmp_path / "ex"
    shutil.copytree(EXAMPLE, dst)
    return dst


def edit(path: Path, old: str, new: str) -> int:
    """Replace ``old`` by ``new`` in ``path``; the 1-based line of the first line of ``new``."""
    text = path.read_text()
    assert old in text, old
    path.write_text(text.replace(old, new, 1))
    return text[: text.index(old)].count("\n") + 1


def fails(args: list[str], capsys) -> str:
    rc = main(args)
    err = capsys.readouterr().err
    assert rc == 2, err
    assert "Traceback" not in err and "internal error" not in err
    return err


# (file, old, new, line offset from the edit, message)
BAD_SCENARIOS = {
    "param-nan": (
        "scenario.toml",
        "[recognition]",
        "[behaviors.params.Wander]\nk1 = nan\n[recognition]",
        1,
        "parameter 'k1' of Wander must be a finite number",
    ),
    "param-unknown": (
        "scenario.toml",
        "[recognition]",
        "[behaviors.params.Wander]\nkk = 1.0\n[recognition]",
        1,
        "Wander: unknown parameter 'kk'",
    ),
    "start-nan": ("arena.toml", "at = [0.75, 0.5]", "at = [nan, 0.5]", 0, "'at' must be finite"),
    "start-inf": ("arena.toml", "at = [0.75, 0.5]", "at = [inf, -inf]", 0, "'at' must be finite"),
    "start-outside": (
        "arena.toml",
        "at = [0.75, 0.5]",
        "at = [50.0, 50.0]",
        0,
        "start 'default' at [50, 50] is outside the arena",
    ),
    "heading-inf": (
        "arena.toml",
        "heading_deg = 90",
        "heading_deg = inf",
        0,
        "'heading_deg' must be a finite number",
    ),
    "wall-at-infinity": (
        "arena.toml",
        "from = [0.0, 0.0]",
        "from = [0.0, -inf]",
        0,
        "'from' must be finite",
    ),
    "wall-far-away": (
        "arena.toml",
        "from = [0.0, 0.0]",
        "from = [0.0, 1e300]",
        0,
        "'from' must be finite, within",
    ),
    "noise-text": ("scenario.toml", "laser_m = 0.01", 'laser_m = "a"', 0, "must be a number"),
    "noise-negative": (
        "scenario.toml",
        "laser_m = 0.01",
        "laser_m = -1.0",
        0,
        "noise 'laser_m' must not be negative",
    ),
    "seconds-huge": ("scenario.toml", "seconds = 40", "seconds = 1e308", 0, "at most 1e+06"),
    "seed-negative": ("scenario.toml", "seed = 0", "seed = -1", 0, "'seed' must be an integer"),
    "start-unknown": (
        "scenario.toml",
        'start = "default"',
        'start = "nosuch"',
        0,
        "no start pose named 'nosuch'",
    ),
    "factory-missing": (
        "scenario.toml",
        'factory = "office_behaviors"',
        'factory = "nosuch"',
        0,
        "has no 'nosuch'",
    ),
    "module-missing": (
        "scenario.toml",
        'module = "ddp.domains.office.behaviors"',
        'module = "nosuch.mod"',
        0,
        "cannot import 'nosuch.mod'",
    ),
    "perception-missing": (
        "scenario.toml",
        'perception = "ddp.domains.office.percepts:OfficePerception"',
        'perception = "ddp.domains.office.percepts:Nope"',
        0,
        "has no 'Nope'",
    ),
    "fault-unknown": (
        "scenario.toml",
        "[recognition]",
        "[faults]\nmeteor = true\n[recognition]",
        1,
        "unknown key 'meteor' in [faults]",
    ),
    "duration-overflow": (
        "inroom.chr",
        "within t - t0 <= 60s",
        "within t - t0 <= 1e308s",
        0,
        "duration '1e308s' too long",
    ),
    "duration-past-2^31-ticks": (
        "inroom.chr",
        "within t - t0 <= 60s",
        "within t - t0 <= 3e9s",
        0,
        "too long: at most 1e+06 s",
    ),
    "min-infinite": ("inroom.chr", "min=0.2s", "min=1e400s", 0, "duration '1e400s' too long"),
}


@pytest.mark.parametrize("case", BAD_SCENARIOS, ids=str)
def test_check_and_run_reject_alike_at_the_line(folder, capsys, case):
    file, old, new, offset, message = BAD_SCENARIOS[case]
    line = edit(folder / file, old, new) + offset
    located = f"{folder / file}:{line}:"
    check_err = fails(["check", str(folder / "scenario.toml")], capsys)
    assert check_err.startswith(located) and message in check_err, check_err
    out = folder / "run"
    run_err = fails(["run", str(folder), "--seconds", "1", "--no-plots", "--out", str(out)], capsys)
    assert run_err == check_err
    assert not out.exists()  # nothing written


@pytest.mark.parametrize(
    "args",
    [
        ["run", "--seconds", "nan"],
        ["run", "--seconds", "inf"],
        ["run", "--seconds", "1e308"],
        ["run", "--seconds", "-1"],
        ["run", "--seconds", "0"],
        ["run", "--seed", "-1"],
        ["run", "--shell-at", "nan"],
        ["compile", str(INROOM), "--dt", "nan"],
        ["compile", str(INROOM), "--dt", "0"],
        ["compile", str(INROOM), "--dt", "1e-9"],
    ],
    ids=" ".join,
)
def test_bad_numbers_on_the_command_line(tmp_path, monkeypatch, capsys, args):
    monkeypatch.chdir(tmp_path)
    option = next(a for a in args if a.startswith("--"))
    err = fails(args[:1] + ([str(EXAMPLE)] if args[0] == "run" else []) + args[1:], capsys)
    assert f"Invalid value for '{option}'" in err
    assert list(tmp_path.iterdir()) == []


def test_a_bug_is_exit_3_with_a_report(tmp_path, monkeypatch, capsys):
    import ddp.recognizer.language as language

    def broken(paths):
        raise ZeroDivisionError("the bug")

    monkeypatch.setattr(language, "load_chronicles", broken)
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))
    assert main(["check", str(INROOM)]) == BUG_EXIT
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert err.startswith("ddp: internal error (a bug in ddp, please report it): ")
    assert "ZeroDivisionError: the bug" in err
    (report,) = tmp_path.glob("ddp-bug-*.txt")
    assert str(report) in err
    text = report.read_text()
    assert f"command: ddp check {INROOM}" in text and "Traceback" in text
    assert 'raise ZeroDivisionError("the bug")' in text


def test_a_panic_is_a_bug_too(tmp_path, monkeypatch, capsys):
    """pyo3's PanicException (polars, on a corrupt file) is no Exception."""
    from polars.exceptions import PanicException

    import ddp.logio as logio

    def panic(path):
        raise PanicException("index out of bounds")

    monkeypatch.setattr(logio, "read_log", panic)
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))
    log = tmp_path / "log.parquet"
    log.write_bytes(b"PAR1")
    assert main(["qa", str(log)]) == BUG_EXIT
    err = capsys.readouterr().err
    assert "PanicException: index out of bounds" in err and "Traceback" not in err


@pytest.mark.parametrize(
    ("err", "shown"),
    [(errno.ENOSPC, "ENOSPC"), (errno.EFBIG, "EFBIG"), (errno.EACCES, "EACCES")],
    ids=["disk-full", "file-too-large", "no-permission"],
)
def test_an_output_error_anywhere_is_exit_2(monkeypatch, capsys, err, shown):
    import os

    import ddp.cli.check as check_cli

    def write_fails(path):
        raise OSError(err, os.strerror(err), "/out/report.json")

    monkeypatch.setitem(check_cli.CHECKERS, ".chr", write_fails)
    assert main(["check", str(INROOM)]) == 2
    message = capsys.readouterr().err
    assert message.startswith(f"ddp: cannot write /out/report.json: {os.strerror(err)}")
    assert f"(errno {err}, {shown})" in message and "Traceback" not in message


def test_ctrl_c_outside_a_run_is_130(monkeypatch, capsys):
    import ddp.recognizer.language as language

    def interrupted(paths):
        raise KeyboardInterrupt

    monkeypatch.setattr(language, "load_chronicles", interrupted)
    assert main(["check", str(INROOM)]) == 130
    err = capsys.readouterr().err
    assert err.strip() in ("aborted", "interrupted")  # click's word for it, or ours


# -- text files: a byte-order mark is fine, bytes that are not UTF-8 are located --------


def test_a_byte_order_mark_is_accepted(folder, tmp_path, capsys):
    for name in ("scenario.toml", "arena.toml", "inroom.chr"):
        path = folder / name
        path.write_bytes(b"\xef\xbb\xbf" + path.read_bytes())
    assert main(["check", str(folder / "scenario.toml"), str(folder / "inroom.chr")]) == 0
    capsys.readouterr()
    out = tmp_path / "run"
    assert main(["run", str(folder), "--seconds", "1", "--no-plots", "--out", str(out)]) == 0
    facts = out / "facts.jsonl"
    facts.write_bytes(b'\xef\xbb\xbf{"time": 1.0, "event": "asserted", "fact": "InRoom(rooma)"}\n')
    from ddp.beliefbase.runlog import fact_events

    (event,) = fact_events(facts)
    assert event.fact == "InRoom(rooma)"


@pytest.mark.parametrize("name", ["scenario.toml", "arena.toml", "inroom.chr"])
def test_bytes_that_are_not_utf8_are_located(folder, capsys, name):
    path = folder / name
    lines = path.read_bytes().split(b"\n")
    lines[2] = b"# caf\xe9" + lines[2]
    path.write_bytes(b"\n".join(lines))
    err = fails(["check", str(folder / "scenario.toml")], capsys)
    assert err.startswith(f"{path}:3:6: not UTF-8 text: byte 0xe9")


# -- facts.jsonl -------------------------------------------------------------------------

FACTS = [
    {"time": 1.0, "event": "asserted", "fact": "InCorridor", "source": {"kind": "external"}},
    {"time": 2.0, "event": "asserted", "fact": "InRoom(rooma)", "source": {"kind": "external"}},
    {"time": 3.0, "event": "retracted", "fact": "InRoom(rooma)", "reason": "left"},
]


def write_facts(run_dir: Path, lines: list[str], end: str = "\n") -> Path:
    run_dir.mkdir(exist_ok=True)
    (run_dir / "facts.jsonl").write_text("\n".join(lines) + end)
    return run_dir / "facts.jsonl"


def test_a_crash_cut_last_line_keeps_every_complete_line(tmp_path, monkeypatch, capsys):
    lines = [json.dumps(e) for e in FACTS]
    path = write_facts(tmp_path / "run", [*lines[:2], lines[2][:25]], end="")
    from ddp.beliefbase.runlog import load_run

    run = load_run(tmp_path / "run")
    assert run.belief_base.holds("InRoom(rooma)")  # the cut retraction is not applied
    (warning,) = run.warnings
    assert warning.startswith(f"{path}:3:1: the last line is cut short")
    assert "the 2 complete lines before it are kept" in warning
    monkeypatch.setattr(sys, "stdin", io.StringIO("?- InRoom(X).\n"))
    assert main(["shell", str(tmp_path / "run")]) == 0
    out, err = capsys.readouterr()
    assert out.splitlines() == ["X = rooma"]
    assert err.startswith(f"warning: {path}:3:1: the last line is cut short")


@pytest.mark.parametrize(
    ("bad", "message"),
    [
        ('{"time": 0.5, "event": "asserted", "fact": "InRoom(roomb)"}', "time 0.5 goes back"),
        ('{"time": NaN, "event": "asserted", "fact": "InRoom(roomb)"}', "NaN is not a number"),
        ('{"time": Infinity, "event": "x"}', "Infinity is not a number"),
        ('{"time": 1e400, "event": "x"}', "'time' must be finite"),
        ('{"time": "soon", "event": "x"}', "'time' must be a number"),
    ],
    ids=["back-in-time", "nan", "infinity", "overflow", "text"],
)
def test_bad_times_in_facts_are_rejected_at_their_line(tmp_path, capsys, bad, message):
    lines = [json.dumps(e) for e in FACTS[:2]]
    path = write_facts(tmp_path / "run", [lines[0], "", lines[1], bad])
    err = fails(["shell", str(tmp_path / "run")], capsys)
    assert err.startswith(f"{path}:4:") and message in err


def test_rules_in_run_json_must_be_file_names(tmp_path, capsys):
    write_facts(tmp_path / "run", [json.dumps(FACTS[0])])
    (tmp_path / "run" / "run.json").write_text('{"status": "completed", "rules": [5]}')
    err = fails(["shell", str(tmp_path / "run")], capsys)
    assert "'rules' must be a list of file names" in err


# -- ddp check: what ddp run checks, for any file a run reads ----------------------------


def test_check_takes_a_scenario_file_of_any_name_and_rule_files(capsys):
    mailroom = ROOT / "examples" / "mail_delivery" / "mailroom.toml"
    assert main(["check", str(mailroom), str(RULES)]) == 0
    out = capsys.readouterr().out
    assert f"{mailroom}: ok (scenario 'mail_delivery_mailroom'" in out
    assert f"{RULES}: ok (belief rules" in out


def test_check_finds_a_broken_rules_file(tmp_path, capsys):
    bad = tmp_path / "rules.lp"
    bad.write_text("% rules\nbelieved(X) :- atom(X\n")
    err = fails(["check", str(bad)], capsys)
    assert err.startswith(f"{bad}:3:1: ") or err.startswith(f"{bad}:2:")


def test_check_finds_a_chronicle_defined_in_two_files(tmp_path, capsys):
    copy = tmp_path / "copy.chr"
    shutil.copy(INROOM, copy)
    err = fails(["check", str(INROOM), str(copy)], capsys)
    assert err.startswith(f"{copy}:6:1: chronicle 'InRoom' already defined at {INROOM}:6")


def test_check_json_reports_a_bad_file_too(tmp_path, capsys):
    bad = tmp_path / "bad.chr"
    bad.write_text("chronicle X\n  points a < b\n  [a, b] hi(S)\n  within b - a <= 1e9s\nend\n")
    assert main(["check", "--json", str(bad), str(INROOM)]) == 2
    first, second = (json.loads(line) for line in capsys.readouterr().out.splitlines())
    assert first == {
        "file": str(bad),
        "ok": False,
        "error": "duration '1e9s' too long: at most 1e+06 s (clingo counts ticks in 32-bit integers)",
        "at": str(bad),
        "line": 4,
        "col": 19,
    }
    assert second["ok"] is True and second["file"] == str(INROOM)


def test_a_reader_that_goes_away_is_not_a_failure(tmp_path):
    # `ddp qa LOG --asp | head -1`: the pipe closes while ddp still writes (far more than
    # a pipe's buffer); that is exit 0, not 1 ("no result") and not a traceback
    import subprocess

    import numpy as np

    t = np.arange(40_000) * 0.025
    signals = [(np.sin(t * (1 + k / 7)) > 0).astype(float) for k in range(12)]  # many edges
    rows = zip(t, *signals, strict=True)
    header = "time," + ",".join(f"S{k}" for k in range(12))
    log = tmp_path / "long.csv"
    log.write_text(header + "\n" + "\n".join(",".join(f"{v:g}" for v in r) for r in rows))
    proc = subprocess.Popen(
        [sys.executable, "-m", "ddp", "qa", str(log), "--asp"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        cwd=tmp_path,
    )
    assert proc.stdout.readline()  # the first line, then the reader is gone
    proc.stdout.close()
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 0, err.decode()
    assert b"Traceback" not in err
