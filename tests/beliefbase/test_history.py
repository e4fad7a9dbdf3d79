"""What was believed when: history queries, why, replaying facts.jsonl."""

from __future__ import annotations

import json

from support import OFFICE_RULES, RUN_DIR, chronicle

from ddp.beliefbase import BeliefBase, Source
from ddp.beliefbase.runlog import fact_events, load_run, replay


def test_queries_at_past_times(office):
    office.add_hypothesis("InRoom(rooma)", 10.0, chronicle(t4=8.0), valid_from=8.0)
    office.add_hypothesis("InRoom(roomb)", 20.0, chronicle())
    assert office.query("InRoom(X)", at=5.0) == []
    assert office.query("InRoom(X)", at=10.0) == [{"X": "rooma"}]
    assert office.query("InRoom(X)", at=19.99) == [{"X": "rooma"}]
    assert office.query("InRoom(X)", at=20.0) == [{"X": "roomb"}]
    assert office.holds("InCorridor", at=9.0) and not office.holds("InCorridor", at=10.0)
    why = office.why("InRoom(rooma)", at=15.0)
    assert (why.status, why.since, why.valid_from) == ("believed", 10.0, 8.0)
    assert why.source.detail["points"] == {"t4": 8.0}
    later = office.why("InRoom(rooma)")
    assert later.status == "retracted" and later.reason == "superseded by InRoom(roomb)"


def test_derived_facts_have_history_too(office):
    office.assert_external("At(doora)", 3.0)
    office.retract("At(doora)", 6.0, "left")
    assert office.query("CloseTo(R)", at=4.0) == [{"R": "rooma"}]
    assert office.query("CloseTo(R)", at=6.0) == []
    assert office.why("CloseTo(rooma)", at=4.0).status == "derived"


def test_conjunctive_queries(office):
    office.assert_external("At(doorb)", 3.0)
    assert office.query("At(D), DoorOf(D, R)") == [{"D": "doorb", "R": "roomb"}]
    assert office.query("CloseTo(R), DoorOf(_, R)") == [{"R": "roomb"}]
    assert office.query("InCorridor") == [{}]
    assert office.query("InRoom(rooma)") == []


def test_time_never_goes_backwards(office):
    office.add_hypothesis("InRoom(rooma)", 10.0, chronicle())
    (event, *_) = office.assert_external("At(doora)", 4.0)
    assert event.time == 10.0


def test_replay_of_decided_events_rebuilds_the_same_history(office, tmp_path):
    office.assert_external("At(doora)", 3.0)
    office.add_hypothesis("InRoom(rooma)", 8.0, chronicle())
    office.retract("At(doora)", 9.0, "left")
    path = tmp_path / "facts.jsonl"
    path.write_text("".join(json.dumps(e.to_json()) + "\n" for e in office.events))
    again = BeliefBase.from_events(fact_events(path), [OFFICE_RULES])
    for t in (0.0, 3.0, 5.0, 8.0, 9.5):
        assert again.atoms(at=t) == office.atoms(at=t), t
    assert again.atoms() == office.atoms()
    # and it goes on deciding with the rules after the replay
    events = again.add_hypothesis("InRoom(roomb)", 12.0, chronicle())
    assert ("retracted", "InRoom(rooma)") in [(e.event, e.fact) for e in events]


def test_recognitions_only_log_is_decided_by_the_rules():
    events = [
        {
            "time": 5.0,
            "event": "recognized",
            "fact": "InRoom(rooma)",
            "source": "chronicle",
            "chronicle": "inroom",
            "points": {"t4": 180},
            "fact_time": 4.5,
        },
        {
            "time": 9.0,
            "event": "recognized",
            "fact": "InRoom(roomb)",
            "source": "chronicle",
            "chronicle": "inroom",
            "points": {"t4": 340},
            "fact_time": 8.5,
        },
    ]
    from ddp.beliefbase.records import Event

    parsed = [Event.from_json(e) for e in events]
    base = replay(parsed, [OFFICE_RULES])
    assert base.query("InRoom(X)") == [{"X": "roomb"}]
    assert base.query("InRoom(X)", at=6.0) == [{"X": "rooma"}]


def test_load_run_directory_with_plan_log():
    run = load_run(RUN_DIR)
    base = run.belief_base
    assert base.query("InRoom(X)") == [{"X": "rooma"}]
    assert base.query("CloseTo(X)", at=13.0) == [{"X": "rooma"}]
    assert base.why("InRoom(rooma)").source.detail["points"]["t4"] == 24.0
    assert run.plans.plan() == ["(go-to-door rooma)", "(go-in-rm rooma doora)"]
    assert run.plans.goals() == ["(in-room rooma)"]
    # run.json lists the office rules: exclusivity applies to new facts
    base.assert_external("InRoom(roomb)", 30.0, Source.external("test"))
    assert base.query("InRoom(X)") == [{"X": "roomb"}]


def test_malformed_facts_line_is_an_input_error(tmp_path):
    import pytest

    from ddp.errors import InputError

    (tmp_path / "facts.jsonl").write_text('{"time": 1, "event": "asserted", "fact": "A"}\n{oops\n')
    with pytest.raises(InputError) as info:
        load_run(tmp_path)
    assert info.value.line == 2


def test_undecided_recognitions_in_a_mixed_log_are_decided_on_replay():
    from ddp.beliefbase.records import Event

    rows = [
        {"time": 0.0, "event": "asserted", "fact": "InCorridor", "source": {"kind": "domain"}},
        {
            "time": 21.15,
            "event": "recognized",
            "fact": "InRoom",
            "source": "chronicle",
            "chronicle": "InRoom",
            "points": {"t4": 802},
            "fact_time": 20.05,
        },
    ]
    base = replay([Event.from_json(r) for r in rows], [OFFICE_RULES])
    assert base.holds("InRoom") and not base.holds("InCorridor")
    assert base.why("InRoom").valid_from == 20.05
