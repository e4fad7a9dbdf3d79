"""Belief-base integrity on every path in (assertions, hypotheses, seeds, a replayed
facts.jsonl), the shell's refusals, and bounded work (queries, grounding, solving).

The expectations are read off the office rules file (``domains/pddl/office/beliefs.lp``):
a letter is carried or delivered, never both (``exclusive(delivered(L), carrying(L))``);
the robot is in one place (``group(in_room(R), place)``); ``InRoom`` takes no argument
(the Fig. 3 chronicle) or one.
"""

from __future__ import annotations

import io
import json
import sys
from pathlib import Path

import pytest
from prompt_toolkit import PromptSession
from prompt_toolkit.input import create_pipe_input
from prompt_toolkit.output import DummyOutput
from support import OFFICE_RULES, RUN_DIR

from ddp.beliefbase import BeliefBase, Shell, Source
from ddp.beliefbase.atoms import AtomError
from ddp.beliefbase.base import BeliefConflict
from ddp.beliefbase.query import QueryError, match_query, parse_query
from ddp.beliefbase.records import Event
from ddp.beliefbase.runlog import load_run
from ddp.beliefbase.solver import Limits
from ddp.cli import main
from ddp.cli._live_shell import ShellSession
from ddp.errors import InputError

# -- exclusive facts never hold together -------------------------------------------------


@pytest.mark.parametrize(
    ("first", "second"),
    [("Delivered(letter1)", "Carrying(letter1)"), ("Carrying(letter1)", "Delivered(letter1)")],
    ids=["carry-after-delivered", "deliver-while-carried"],
)
def test_exclusive_facts_never_hold_together_either_way(office, first, second):
    office.assert_external(first, 1.0)
    events = office.assert_external(second, 2.0)
    assert [(e.event, e.fact, e.reason) for e in events] == [
        ("retracted", first, f"superseded by {second}"),
        ("asserted", second, None),
    ]
    assert office.holds(second) and not office.holds(first)


def test_shell_assert_keeps_carrying_and_delivered_apart(office):
    shell = Shell(office)
    shell.execute("assert Delivered(letter1).")
    shell.execute("assert Carrying(letter1).")
    assert shell.execute("?- Carrying(X).") == "X = letter1"
    assert shell.execute("?- Delivered(X).") == "false."
    assert shell.errors == 0


def test_a_wrong_arity_is_rejected_with_a_message(office):
    office.assert_external("InRoom(roomb)", 1.0)
    (event,) = office.assert_external("InRoom(rooma, roomb)", 2.0)
    assert event.event == "rejected"
    assert event.reason == "InRoom(rooma, roomb): InRoom takes 0 or 1 arguments, not 2"
    (event,) = office.add_hypothesis("DoorOf(doora)", 3.0, Source.chronicle("x"))[1:]
    assert event.event == "rejected" and "DoorOf takes 2 arguments, not 1" in event.reason
    assert [str(a) for a in office.atoms() if a.predicate == "InRoom"] == ["InRoom(roomb)"]


def test_a_predicate_the_rules_do_not_know_keeps_its_first_arity():
    base = BeliefBase([OFFICE_RULES], ["Blocked(doorc)"])
    assert base.assert_external("Blocked(doora)", 1.0)[0].event == "asserted"
    (event,) = base.assert_external("Blocked(doora, doorb)", 2.0)
    assert event.event == "rejected" and "Blocked takes 1 argument, not 2" in event.reason
    with pytest.raises(AtomError, match="Blocked takes 1 argument, not 0"):
        base.declare(["Blocked"])


def test_seeding_facts_that_cannot_hold_together_changes_nothing():
    base = BeliefBase([OFFICE_RULES])
    with pytest.raises(BeliefConflict) as caught:
        base.seed(["InRoom(rooma)", "InRoom(roomb)", "DoorOf(doora, rooma)"], 0.0, Source("domain"))
    assert "InRoom(rooma) and InRoom(roomb) cannot hold together (group place)" in str(caught.value)
    assert base.atoms() == [] and base.events == []
    base.seed(["InRoom(rooma)"], 0.0, Source("domain"))  # still usable, consistent
    assert base.query("InRoom(X)") == [{"X": "rooma"}]


# -- a replayed facts.jsonl goes through the same checks, located at its line ------------


def write_run(directory: Path, rows: list[dict]) -> Path:
    directory.mkdir()
    rules = json.dumps({"rules": [str(OFFICE_RULES)], "seconds": 10.0})
    (directory / "run.json").write_text(rules)
    facts = directory / "facts.jsonl"
    facts.write_text("".join(json.dumps(r) + "\n" for r in rows))
    return facts


def asserted(time_s: float, fact: str) -> dict:
    return {"time": time_s, "event": "asserted", "fact": fact, "source": {"kind": "external"}}


@pytest.mark.parametrize(
    ("rows", "line", "message"),
    [
        (
            [asserted(1, "InRoom(rooma)"), asserted(2, "InRoom(roomb)")],
            2,
            "asserted InRoom(roomb) breaks the rules: InRoom(rooma) and InRoom(roomb) "
            "cannot hold together (group place)",
        ),
        (
            [asserted(1, "Delivered(letter1)"), asserted(1, "Carrying(letter1)")],
            2,
            "Carrying(letter1) and Delivered(letter1) cannot hold together (exclusive)",
        ),
        (
            [asserted(1, "InRoom(roomb)"), asserted(2, "InRoom(rooma, roomb)")],
            2,
            "InRoom(rooma, roomb): InRoom takes 0 or 1 arguments, not 2",
        ),
        (
            [asserted(1, "Blocked(doora)"), {"time": 2, "event": "retracted", "fact": "Blocked"}],
            2,
            "Blocked: Blocked takes 1 argument, not 0",
        ),
    ],
    ids=["two-rooms", "carried-and-delivered", "wrong-arity", "wrong-arity-new-predicate"],
)
def test_a_log_that_breaks_the_rules_is_located(tmp_path, monkeypatch, capsys, rows, line, message):
    facts = write_run(tmp_path / "run", [{"time": 0.0, "event": "note"}, *rows])
    monkeypatch.setattr(sys, "stdin", io.StringIO("?- InRoom(X).\n"))
    assert main(["shell", str(tmp_path / "run")]) == 2
    out, err = capsys.readouterr()
    assert out == ""
    assert err.startswith(f"{facts}:{line + 1}:1: ") and message in err, err


def test_a_consistent_log_with_retractions_loads(tmp_path):
    rows = [
        asserted(1, "InRoom(rooma)"),
        {"time": 2, "event": "retracted", "fact": "InRoom(rooma)", "reason": "left"},
        asserted(2, "InRoom(roomb)"),
    ]
    write_run(tmp_path / "run", rows)
    run = load_run(tmp_path / "run")
    assert run.belief_base.query("InRoom(X)") == [{"X": "roomb"}]
    assert run.belief_base.query("InRoom(X)", at=1.5) == [{"X": "rooma"}]


# -- the shell refuses instead of answering a silent false. -----------------------------


@pytest.fixture
def shell() -> Shell:
    run = load_run(RUN_DIR)
    return Shell(run.belief_base, run.plans, end_s=30.0)


@pytest.mark.parametrize(
    ("line", "col", "message"),
    [
        ("?- Inroom(X).", 4, "unknown predicate 'Inroom' (did you mean 'InRoom'?)"),
        ("?- InRoom(X), Doorof(D, X).", 15, "unknown predicate 'Doorof' (did you mean 'DoorOf'?)"),
        ("?- NoSuch(X).", 4, "unknown predicate 'NoSuch' (known: At, Carrying, CloseTo,"),
        ("?- X.", 4, "'X' is a variable, not a fact: ask about facts such as InRoom(X)"),
        ("?- InRoom(X, Y).", 4, "InRoom(X, Y): InRoom takes 0 or 1 arguments, not 2"),
        ("?- DoorOf(D).", 4, "DoorOf(D): DoorOf takes 2 arguments, not 1"),
        ("why Inroom(rooma)", 5, "unknown predicate 'Inroom' (did you mean 'InRoom'?)"),
        ("assert InRoom(rooma, roomb).", 8, "InRoom(rooma, roomb): InRoom takes 0 or 1 arguments"),
        ("at 1000 ?- InRoom(X).", 4, "'at 1000' is after now (30 s)"),
        ("at 1e999 ?- InRoom(X).", 4, "'at inf' is no time"),
    ],
)
def test_shell_errors_with_a_suggestion(shell, line, col, message):
    answer = shell.execute(line)
    assert shell.last_error is not None and shell.last_error.col == col, answer
    assert answer.startswith(f"error: col {col}: {message}"), answer
    assert shell.errors == 1


def test_at_now_and_at_the_end_of_the_run_are_fine(shell):
    assert shell.execute("at 29 ?- InRoom(X).") == "X = rooma"
    assert shell.execute("at 30 ?- InRoom(X).") == "X = rooma"
    assert shell.errors == 0


def test_shell_errors_are_located_on_stdin(monkeypatch, capsys):
    monkeypatch.setattr(sys, "stdin", io.StringIO("?- InRoom(X).\n  ?- Inroom(X).\n"))
    assert main(["shell", str(RUN_DIR)]) == 2
    out, err = capsys.readouterr()
    assert out == "X = rooma\n"
    assert err == "<stdin>:2:6: unknown predicate 'Inroom' (did you mean 'InRoom'?)\n"


def test_why_prints_text_and_points_in_seconds(tmp_path, monkeypatch, capsys):
    rows = [
        {
            "time": 5.0,
            "event": "asserted",
            "fact": "Blocked(doorc)",
            "source": {"kind": "executor", "operator": "go-in-rm(roomc, doorc)", "why": "failed"},
        },
        # the recognizer's flat line (no belief base in the loop): points are ticks
        {
            "time": 2.0,
            "event": "recognized",
            "fact": "InCorridor",
            "chronicle": "leftroom",
            "points": {"t0": 40, "t1": 80},
            "tick": 80,
            "source": "chronicle",
        },
    ]
    rows.sort(key=lambda r: r["time"])
    write_run(tmp_path / "run", rows)
    script = "why Blocked(doorc)\nwhy InCorridor\n"
    monkeypatch.setattr(sys, "stdin", io.StringIO(script))
    assert main(["shell", str(tmp_path / "run")]) == 0
    out = capsys.readouterr().out
    assert "source: the executor (operator go-in-rm(roomc, doorc)): failed" in out
    assert "{" not in out
    assert "chronicle leftroom with witness points t0=1 s, t1=2 s" in out


def test_witness_points_of_an_occurrence_are_seconds_even_at_tick_0():
    from ddp.recognizer.occurrence import Occurrence

    occurrence = Occurrence("c", 0, 0.0, {"t0": 0, "t1": 0}, "InRoom", (), 0, 0.0)
    assert Source.from_occurrence(occurrence).detail["points"] == {"t0": 0.0, "t1": 0.0}
    later = Occurrence("c", 8, 0.2, {"t0": 4, "t1": 8}, "InRoom", (), 8, 0.2)
    assert Source.from_occurrence(later).detail["points"] == {"t0": 0.1, "t1": 0.2}
    event = Event.from_json(
        {
            "time": 0.2,
            "event": "recognized",
            "fact": "InRoom",
            "points": {"t0": 4},
            "tick": 8,
            "source": "chronicle",
        }
    )
    assert event.source.detail["points"] == {"t0": 0.1}


def test_ctrl_c_clears_the_line_and_ctrl_d_leaves(shell, capsys):
    with create_pipe_input() as keys:
        keys.send_text("?- InRo\x03?- InRoom(X).\r")
        keys.send_text("\x04")
        session = ShellSession(shell, PromptSession(input=keys, output=DummyOutput()))
        assert session.run(paused=False) == "continue"
    out = capsys.readouterr().out
    assert out.splitlines()[1:] == ["X = rooma"]
    assert shell.errors == 0


# -- bounded work -------------------------------------------------------------------------


def test_a_query_of_24_literals_is_refused_not_out_of_memory(shell):
    literals = ", ".join(f"DoorOf(D{i}, R{i})" for i in range(24))
    answer = shell.execute(f"?- {literals}.")
    assert answer.startswith("error: col 1: the query is too large: more than 100,000 partial")


def test_anonymous_variables_do_not_multiply_answers():
    atoms = [f"DoorOf(door{i}, room{i})" for i in range(50)]
    from ddp.beliefbase.atoms import Atom

    query = parse_query(", ".join(["DoorOf(_, _)"] * 24) + ", DoorOf(D, room3)")
    assert match_query(query, [Atom.parse(a) for a in atoms]) == [{"D": "door3"}]
    with pytest.raises(QueryError, match="more than 10 matching steps"):
        match_query(query, [Atom.parse(a) for a in atoms], max_steps=10)


def test_rules_with_a_huge_grounding_get_a_clear_answer(tmp_path, monkeypatch, capsys):
    rules = tmp_path / "big.lp"
    rules.write_text("big(A, B, C, D, E) :- atom(A), atom(B), atom(C), atom(D), atom(E).\n")
    atoms = [f"DoorOf(door{i}, room{i})" for i in range(200)]
    limits = Limits(ground_s=1.0, memory_bytes=256 << 20)
    with pytest.raises(InputError) as caught:
        BeliefBase([rules], atoms, limits=limits)
    text = str(caught.value)
    assert text.startswith(f"{rules}:1:1: the belief rules are too large: grounding them ")
    assert text.endswith(("did not finish within 1 s", "needs more than 0.25 GiB"))
    # the shell says so too, with its --time-limit
    write_run(tmp_path / "run", [asserted(i, a) for i, a in enumerate(atoms)])
    monkeypatch.setattr(sys, "stdin", io.StringIO(""))
    assert main(["shell", str(tmp_path / "run"), "--rules", str(rules), "--time-limit", "1"]) == 2
    err = capsys.readouterr().err
    assert err == (
        f"{rules}:1:1: the belief rules (with {OFFICE_RULES}) are too large: "
        "grounding them did not finish within 1 s\n"
    )


def test_a_hard_solve_times_out_with_a_clear_answer(tmp_path):
    rules = tmp_path / "pigeons.lp"
    rules.write_text(
        "pigeon(1..13). hole(1..12).\n"
        "1 { in(P, H) : hole(H) } 1 :- pigeon(P).\n"
        ":- in(P, H), in(Q, H), P < Q.\n"
    )
    with pytest.raises(InputError, match=r"too large: a solve did not finish within 0.5 s"):
        BeliefBase([rules], limits=Limits(solve_s=0.5)).seed(["InCorridor"], 0.0, Source("x"))


def test_rules_with_two_answer_sets_are_refused(tmp_path):
    rules = tmp_path / "choice.lp"
    rules.write_text("{ extra }.\n")
    with pytest.raises(InputError, match="more than one answer set: they must be stratified"):
        BeliefBase([rules]).assert_external("InCorridor", 0.0)


def test_a_run_that_rejected_a_wrong_arity_replays(tmp_path):
    """What the policy logged (a rejection, a recognition decided now) loads back."""
    base = BeliefBase([OFFICE_RULES])
    events = base.assert_external("InRoom(roomb)", 1.0)
    events += base.assert_external("InRoom(rooma, roomb)", 2.0)
    recognized = {"time": 3.0, "event": "recognized", "fact": "DoorOf(doora)"}
    write_run(tmp_path / "run", [e.to_json() for e in events] + [recognized])
    run = load_run(tmp_path / "run")
    assert run.belief_base.query("InRoom(X)") == [{"X": "roomb"}]
    rejected = [e for e in run.belief_base.events if e.event == "rejected"]
    assert [(e.fact, e.reason) for e in rejected] == [
        ("InRoom(rooma, roomb)", "InRoom(rooma, roomb): InRoom takes 0 or 1 arguments, not 2"),
        ("DoorOf(doora)", "DoorOf(doora): DoorOf takes 2 arguments, not 1"),
    ]
