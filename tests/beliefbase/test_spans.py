"""Durative facts in the belief base: believed from the start until a chronicle's ``ends``.

The expected spans are written out by hand from the events given (real clingo decides
every change); the closed-loop test compares the belief base's spans with the
recognizer's ``FactSpan``s on the same run.
"""

from __future__ import annotations

import json
import subprocess
import sys

import pytest
from support import OFFICE_RULES, ROOT

from ddp.beliefbase import Shell, Source
from ddp.beliefbase.records import BeliefEvent, Event
from ddp.beliefbase.runlog import load_run, replay
from ddp.errors import InputError


def entered() -> Source:
    return Source.chronicle("InRoomAt", {"t4": 24.0})


LEFT = Source.chronicle("ExitedRoom", {"l3": 60.0, "l": 62.0})


def test_an_end_closes_the_belief_and_says_when_the_fact_stopped(office) -> None:
    office.add_hypothesis("InRoom(rooma)", 28.0, entered(), valid_from=24.0)
    events = office.end("InRoom", 62.5, LEFT, valid_until=60.0, any_args=True)
    assert [(e.event, e.fact, e.reason) for e in events] == [
        (BeliefEvent.ENDED, "InRoom(rooma)", "ended by ExitedRoom")
    ]
    assert events[0].source.detail["valid_until"] == 60.0
    assert office.holds("InRoom(rooma)", at=62.4)
    assert not office.holds("InRoom(rooma)", at=62.5)
    assert not office.holds("InRoom(rooma)")
    [span] = office.spans("InRoom(X)")
    assert (span.since, span.until, span.valid_from, span.valid_until) == (28.0, 62.5, 24.0, 60.0)
    assert office.why("InRoom(rooma)").status == "ended"
    # nothing believed any more: a new place is accepted without superseding anything
    accepted = office.add_hypothesis("InCorridor", 62.5, LEFT)
    assert [e.event for e in accepted] == [BeliefEvent.RECOGNIZED, BeliefEvent.ACCEPTED]


def test_an_end_with_arguments_ends_only_that_fact(office) -> None:
    office.add_hypothesis("InRoom(rooma)", 28.0, entered(), valid_from=24.0)
    assert office.end("InRoom(roomb)", 40.0, LEFT, valid_until=39.0) == []
    assert office.holds("InRoom(rooma)")
    assert [e.fact for e in office.end("InRoom(rooma)", 41.0, LEFT, valid_until=40.0)] == [
        "InRoom(rooma)"
    ]


def test_an_end_not_after_the_start_ends_nothing(office) -> None:
    # a span ends at an end strictly after its start (docs/chronicles.md)
    office.add_hypothesis("InRoom(rooma)", 28.0, entered(), valid_from=24.0)
    assert office.end("InRoom", 29.0, LEFT, valid_until=24.0, any_args=True) == []
    assert office.end("InRoom", 29.0, LEFT, valid_until=23.0, any_args=True) == []
    assert office.holds("InRoom(rooma)")
    assert office.end("InRoom", 29.0, LEFT, valid_until=24.025, any_args=True) != []


def test_derived_facts_follow_an_end(office) -> None:
    office.assert_external("At(doora)", 10.0, Source("localization"))
    assert office.holds("CloseTo(rooma)")
    events = office.end("At(doora)", 12.0, LEFT)
    assert [(e.event, e.fact) for e in events] == [
        (BeliefEvent.ENDED, "At(doora)"),
        (BeliefEvent.RETRACTED, "CloseTo(rooma)"),
    ]


def test_spans_replay_from_facts_jsonl_and_integrity_holds(office, tmp_path) -> None:
    office.add_hypothesis("InRoom(rooma)", 28.0, entered(), valid_from=24.0)
    office.end("InRoom", 62.5, LEFT, valid_until=60.0, any_args=True)
    office.add_hypothesis("InCorridor", 62.5, LEFT)
    office.add_hypothesis("InRoom(roomb)", 80.0, entered(), valid_from=77.0)
    facts = tmp_path / "facts.jsonl"
    facts.write_text("".join(json.dumps(e.to_json()) + "\n" for e in office.events))
    again = load_run(tmp_path, [OFFICE_RULES]).belief_base
    shown = [(str(p.atom), p.since, p.until, p.valid_until) for p in again.spans("InRoom(X)")]
    assert shown == [
        ("InRoom(rooma)", 28.0, 62.5, 60.0),
        ("InRoom(roomb)", 80.0, None, None),
    ]
    # an ended fact cannot be believed with another place: the replay checks it
    lines = facts.read_text().splitlines()
    ended = next(i for i, line in enumerate(lines) if '"ended"' in line)
    del lines[ended]  # InRoom(rooma) still believed when InCorridor is accepted
    facts.write_text("\n".join(lines) + "\n")
    with pytest.raises(InputError, match=r"facts\.jsonl:\d+:1: accepted InCorridor breaks"):
        load_run(tmp_path, [OFFICE_RULES])


def test_a_recognized_line_that_ends_a_fact_is_decided_on_replay() -> None:
    # a run without a belief base in its loop: the recognizer's lines, decided now
    lines = [
        {"time": 0.0, "event": "asserted", "fact": "InCorridor", "source": "domain"},
        {"time": 28.0, "event": "recognized", "fact": "InRoom(rooma)", "chronicle": "InRoomAt",
         "points": {"t4": 960, "t": 1120}, "tick": 1120, "fact_time": 24.0},
        {"time": 62.5, "event": "recognized", "fact": "InCorridor", "chronicle": "ExitedRoom",
         "points": {"l3": 2400, "l": 2480}, "tick": 2480, "fact_time": 62.0,
         "ends": [{"fact": "InRoom", "args": None, "tick": 2400, "time": 60.0}]},
    ]  # fmt: skip

    base = replay([Event.from_json(row) for row in lines], [OFFICE_RULES])
    [span] = base.spans("InRoom(X)")
    assert (span.since, span.until, span.valid_from, span.valid_until) == (28.0, 62.5, 24.0, 60.0)
    assert base.holds("InCorridor")
    assert [e.event for e in base.events if e.fact == "InRoom(rooma)"] == [
        BeliefEvent.RECOGNIZED,
        BeliefEvent.ACCEPTED,
        BeliefEvent.ENDED,
    ]


def test_shell_lists_spans_and_answers_at_a_time(office) -> None:
    office.add_hypothesis("InRoom(rooma)", 28.0, entered(), valid_from=24.0)
    office.end("InRoom", 62.5, LEFT, valid_until=60.0, any_args=True)
    office.add_hypothesis("InRoom(roomb)", 80.0, entered(), valid_from=77.0)
    shell = Shell(office)
    assert shell.execute("spans InRoom(X)").splitlines() == [
        "InRoom(rooma)  28 s .. 62.5 s  (ended by ExitedRoom; holds 24 s .. 60 s)",
        "InRoom(roomb)  80 s .. now  (holds 77 s .. now)",
    ]
    assert (
        shell.execute("spans InRoom(roomb).") == "InRoom(roomb)  80 s .. now  (holds 77 s .. now)"
    )
    assert shell.execute("at 30 ?- InRoom(rooma).") == "true."
    assert shell.execute("at 62.5 ?- InRoom(X).") == "false."
    assert shell.execute("spans InRom(X)").startswith("error: col 7: unknown predicate 'InRom'")
    assert shell.execute("at 3 spans").startswith("error:")
    assert shell.errors == 2


SETTLED = """\
signal default hi=0.8 lo=0.2 min=0.3s tol=0.1
chronicle Settled
  points a < b < t
  [a, b] fall(GoThruDoor)
  [b, t] lo(GoThruDoor)
  within 2s <= t - b
  ends InRoom at t
end
"""


@pytest.mark.scenario
def test_a_run_ends_inroom_when_its_span_ends(tmp_path) -> None:
    """The mail-delivery mission with a chronicle that ends InRoom 2 s after GoThruDoor
    fell: the belief base (what the executor sees) believes InRoom(roomb) from its
    acceptance until the ``ended`` event, and its span is the recognizer's."""
    from ddp.scenario import prepare

    example = ROOT / "examples" / "mail_delivery"
    (tmp_path / "settled.chr").write_text(SETTLED)
    text = (example / "scenario.toml").read_text()
    text = text.replace(
        '"../../chronicles/inroom_at.chr"]', '"../../chronicles/inroom_at.chr", "SETTLED"]'
    )
    text = text.replace('"../../', f'"{ROOT}/').replace('"SETTLED"', f'"{tmp_path}/settled.chr"')
    for name in ("arena.toml", "problem.pddl"):
        text = text.replace(f'"{name}"', f'"{example / name}"')
    text = text.replace('planner = "fast-downward"', 'planner = "fast-downward"\nstop = false')
    folder = tmp_path / "scenario"
    folder.mkdir()
    (folder / "scenario.toml").write_text(text)

    seen: list[tuple[float, bool]] = []

    class Probe:  # what the executor is given: the deliberation's atoms, every tick
        def on_start(self, state) -> None: ...

        def on_tick(self, tick, time_s, state) -> None:
            atoms = {str(a) for a in parts.deliberation.atoms()}
            seen.append((time_s, "InRoom(roomb)" in atoms))

        def on_finish(self, state) -> None: ...

    parts = prepare(folder, seed=0, out=tmp_path / "run")
    parts.loop.add_hook(Probe())
    try:
        parts.run(40.0)
    finally:
        parts.release()
    events = [json.loads(line) for line in (tmp_path / "run" / "facts.jsonl").open()]
    kinds = [(e["event"], e["fact"]) for e in events if e["fact"] == "InRoom(roomb)"]
    assert kinds == [("recognized", "InRoom(roomb)"), ("accepted", "InRoom(roomb)"),
                     ("ended", "InRoom(roomb)")]  # fmt: skip
    accepted, ended = (
        e for e in events if e["fact"] == "InRoom(roomb)" and e["event"] != "recognized"
    )
    believed = [t for t, held in seen if held]
    assert believed and min(believed) == pytest.approx(accepted["time"])
    assert max(believed) < ended["time"] and all(not h for t, h in seen if t >= ended["time"])
    # the recognizer's span on the same run is the belief's validity
    proc = subprocess.run(
        [sys.executable, "-m", "ddp.cli", "replay", str(tmp_path / "run"), "-c",
         str(ROOT / "chronicles" / "inroom_at.chr"), "-c", str(tmp_path / "settled.chr"), "--json"],
        capture_output=True, text=True, timeout=120,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    spans = [json.loads(line)["span"] for line in proc.stdout.splitlines() if '"span"' in line]
    assert [(s["args"], s["ended_by"]) for s in spans] == [(["roomb"], "Settled")]
    run = load_run(tmp_path / "run")  # integrity checked on every line
    [period] = run.belief_base.spans("InRoom(roomb)")
    assert period.valid_from == pytest.approx(spans[0]["start_time"])
    assert period.valid_until == pytest.approx(spans[0]["end_time"])
    assert period.until == pytest.approx(ended["time"])
