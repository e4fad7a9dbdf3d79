"""The shell: the Shell class and ``ddp shell`` driven through stdin."""

from __future__ import annotations

import subprocess
import sys

from support import RUN_DIR, chronicle

from ddp.beliefbase import Shell
from ddp.beliefbase.query import QueryError, parse_line


def ddp_shell(script: str, *args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "ddp.cli", "shell", str(RUN_DIR), *args],
        input=script,
        capture_output=True,
        text=True,
        timeout=60,
    )


def test_scripted_session_through_stdin():
    script = "\n".join(
        [
            "?- InRoom(X).",
            "at 20 ?- InRoom(X).",
            "at 20 ?- InCorridor.",
            "at 13 ?- CloseTo(R), DoorOf(D, R).",
            "why InRoom(rooma)",
            "assert At(doorb).",
            "?- CloseTo(X).",
            "plan",
            "goals",
            "quit",
            "?- InRoom(X).",  # after quit: not run
        ]
    )
    proc = ddp_shell(script + "\n")
    assert proc.returncode == 0, proc.stderr
    out = proc.stdout
    blocks = out.splitlines()
    assert blocks[0] == "X = rooma"
    assert blocks[1] == "false."
    assert blocks[2] == "true."
    assert blocks[3] == "R = rooma, D = doora"
    assert "InRoom(rooma): believed since 28 s" in out
    assert "chronicle inroom with witness points t0=3 s, t1=12 s, t2=16 s, t3=20 s, t4=24 s" in out
    assert "Hi(CloseToDoor)" in out  # the gestalts
    assert "asserted   At(doorb)" in out and "accepted   CloseTo(roomb)" in out
    assert "X = roomb" in out
    assert "(go-in-rm rooma doora)" in out and "(in-room rooma)" in out
    assert out.count("X = rooma") == 1


def test_malformed_lines_are_reported_and_the_rest_runs():
    proc = ddp_shell("?- InRoom(X\nwhy\n?- InRoom(X).\n")
    assert proc.returncode == 2
    assert proc.stdout.strip() == "X = rooma"
    errors = proc.stderr.splitlines()
    assert errors[0].startswith("<stdin>:1:12: ")
    assert errors[1].startswith("<stdin>:2:")
    assert "Traceback" not in proc.stderr


def test_not_a_run_directory(tmp_path):
    proc = subprocess.run(
        [sys.executable, "-m", "ddp.cli", "shell", str(tmp_path)],
        input="",
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert proc.returncode == 2 and "facts.jsonl" in proc.stderr


def test_shell_class_live(office):
    shell = Shell(office)
    office.add_hypothesis("InRoom(rooma)", 4.0, chronicle())
    assert shell.execute("?- InRoom(X).") == "X = rooma"
    assert shell.execute("at 1 ?- InCorridor.") == "true."
    assert "superseded by InRoom(roomb)" in shell.execute("assert InRoom(roomb).")
    assert office.why("InRoom(roomb)").source.detail == {"by": "shell"}
    assert shell.execute("retract InRoom(roomb)").endswith(
        "InRoom(roomb)  (retracted in the shell)"
    )
    assert shell.execute("retract InRoom(roomb)") == "no: InRoom(roomb) is not believed"
    assert shell.execute("goals") == "no goals (no plan in this run)"
    assert shell.errors == 0
    assert shell.execute("?- inroom(X)").startswith("error: col 4")
    assert shell.execute("assert InRoom(X).").startswith("error:")
    assert shell.errors == 2
    shell.execute("quit")
    assert shell.done


def test_derived_facts_cannot_be_retracted(office):
    shell = Shell(office)
    shell.execute("assert At(doora).")
    answer = shell.execute("retract CloseTo(rooma).")
    assert answer.startswith("no: CloseTo(rooma) is derived from At(doora)")
    assert office.holds("CloseTo(rooma)")


def test_completion_words_know_predicates_and_objects(office):
    words = Shell(office).words()
    assert {"DoorOf", "InCorridor", "rooma", "doorb", "why", "assert"} <= set(words)


def test_line_grammar():
    command = parse_line("at 24.0 ?- InRoom(X), DoorOf(D, X).")
    assert command.kind == "query" and command.at == 24.0
    assert [str(lit) for lit in command.literals] == ["InRoom(X)", "DoorOf(D, X)"]
    for bad in ("?- InRoom(X", "why", "at x ?- A.", "frobnicate"):
        try:
            parse_line(bad)
        except QueryError as exc:
            assert exc.col >= 1
        else:
            raise AssertionError(bad)
