"""The belief-update policy: exclusivity, derived facts, conflicts, events."""

from __future__ import annotations

import pytest
from support import OFFICE_RULES, chronicle

from ddp.beliefbase import Atom, BeliefBase, Source
from ddp.errors import InputError
from ddp.planning import belief_base_for, problem_from_beliefs


def kinds(events):
    return [(e.event, e.fact) for e in events]


def test_accepting_in_room_retracts_every_other_place(office):
    office.add_hypothesis("InRoom(rooma)", 5.0, chronicle())
    events = office.add_hypothesis("InRoom(roomb)", 9.0, chronicle())
    assert kinds(events) == [
        ("recognized", "InRoom(roomb)"),
        ("retracted", "InRoom(rooma)"),
        ("accepted", "InRoom(roomb)"),
    ]
    assert events[1].reason == "superseded by InRoom(roomb)"
    assert office.query("InRoom(X)") == [{"X": "roomb"}]
    assert not office.holds("InCorridor")


def test_first_in_room_ends_in_corridor(office):
    events = office.add_hypothesis("InRoom(rooma)", 5.0, chronicle())
    assert ("retracted", "InCorridor") in kinds(events)
    events = office.assert_external("InCorridor", 7.0)
    assert kinds(events) == [("retracted", "InRoom(rooma)"), ("asserted", "InCorridor")]


def test_at_a_door_implies_close_to_its_room(office):
    events = office.assert_external(
        "At(doorb)", 3.0, Source("localization", {"door": "doorb", "distance_m": 0.4})
    )
    assert kinds(events) == [("asserted", "At(doorb)"), ("accepted", "CloseTo(roomb)")]
    assert events[1].source.kind == "rule"
    assert events[1].source.detail["premises"] == ["At(doorb)", "DoorOf(doorb, roomb)"]
    assert office.holds("CloseTo(roomb)") and not office.holds("CloseTo(rooma)")
    # the derived fact goes with its premise
    events = office.retract("At(doorb)", 4.0, "left")
    assert kinds(events) == [("retracted", "At(doorb)"), ("retracted", "CloseTo(roomb)")]
    assert not office.holds("CloseTo(roomb)")


def test_moving_to_another_door_moves_close_to(office):
    office.assert_external("At(doora)", 1.0)
    events = office.assert_external("At(doorb)", 2.0)
    assert set(kinds(events)) == {
        ("retracted", "At(doora)"),
        ("asserted", "At(doorb)"),
        ("retracted", "CloseTo(rooma)"),
        ("accepted", "CloseTo(roomb)"),
    }
    assert office.query("CloseTo(R)") == [{"R": "roomb"}]


def test_conflicting_hypothesis_is_rejected_with_reason_and_changes_nothing(office):
    office.assert_external("At(doorb)", 3.0)
    before = office.atoms()
    events = office.add_hypothesis("InRoom(rooma)", 4.0, chronicle())
    assert kinds(events) == [("recognized", "InRoom(rooma)"), ("rejected", "InRoom(rooma)")]
    assert "another room's door" in events[1].reason
    assert office.atoms() == before
    assert office.why("InRoom(rooma)").status == "rejected"
    # consistent evidence for the room whose door the robot is at is accepted
    events = office.add_hypothesis("InRoom(roomb)", 5.0, chronicle())
    assert ("accepted", "InRoom(roomb)") in kinds(events)


def test_integrity_constraint_rejects_instead_of_crashing(tmp_path, office):
    rules = tmp_path / "no_delivery.lp"
    rules.write_text(":- holds(delivered(L)), not holds(in_room(_)).\n")
    base = BeliefBase([OFFICE_RULES, rules])
    events = base.assert_external("Delivered(letter1)", 1.0)
    assert kinds(events) == [("rejected", "Delivered(letter1)")]
    assert "integrity constraint" in events[0].reason
    base.assert_external("InRoom(rooma)", 2.0)
    assert kinds(base.assert_external("Delivered(letter1)", 3.0)) == [
        ("asserted", "Delivered(letter1)")
    ]


def test_letter_is_in_one_place(office):
    office.seed(["LetterAt(letter1, rooma)"], 0.0, Source("domain"))
    events = office.assert_external("Carrying(letter1)", 2.0)
    assert kinds(events) == [
        ("retracted", "LetterAt(letter1, rooma)"),
        ("asserted", "Carrying(letter1)"),
    ]
    events = office.assert_external("Delivered(letter1)", 3.0)
    assert ("retracted", "Carrying(letter1)") in kinds(events)


def test_repeated_evidence_changes_nothing(office):
    office.add_hypothesis("InRoom(rooma)", 5.0, chronicle())
    events = office.add_hypothesis("InRoom(rooma)", 6.0, chronicle())
    assert kinds(events) == [("recognized", "InRoom(rooma)")]
    assert office.why("InRoom(rooma)").since == 5.0


def test_event_json_is_the_facts_jsonl_line(office):
    (event,) = office.retract("InCorridor", 2.5, "test")
    assert event.to_json() == {
        "time": 2.5,
        "event": "retracted",
        "fact": "InCorridor",
        "source": {"kind": "domain"},
        "reason": "test",
    }


def test_retracting_what_is_not_believed_gives_no_events(office):
    assert office.retract("InRoom(rooma)", 1.0) == []


def test_declared_vocabulary_is_grounded_once():
    atoms = [f"InRoom(room{i})" for i in range(20)] + [f"At(door{i})" for i in range(20)]
    base = BeliefBase([OFFICE_RULES], atoms)
    grounded = base.groundings
    for i in range(20):
        base.add_hypothesis(f"InRoom(room{i})", float(i), chronicle())
        base.assert_external(f"At(door{i})", float(i))
    assert base.groundings == grounded
    base.assert_external("InCorridor", 30.0)  # new vocabulary: one more grounding
    assert base.groundings == grounded + 1


def test_pddl_init_and_problem_state(office):
    office.add_hypothesis("InRoom(roomb)", 5.0, chronicle())
    assert office.to_pddl_init() == [
        "(door-of doora rooma)",
        "(door-of doorb roomb)",
        "(in-room roomb)",
    ]


def test_bad_rules_file_is_an_input_error_with_position(tmp_path):
    rules = tmp_path / "bad.lp"
    rules.write_text("exclusive(a, b) :-\n   atom(a) atom(b).\n")
    with pytest.raises(InputError) as info:
        BeliefBase([rules])
    assert info.value.path == str(rules) and info.value.line == 2


def test_atom_names_map_mechanically():
    atom = Atom.parse("CloseTo(roomb)")
    assert atom.to_pddl() == "(close-to roomb)" and atom.asp_name == "close_to"
    assert Atom.from_pddl("(door-of doora rooma)") == Atom("DoorOf", ("doora", "rooma"))
    assert str(Atom.parse("InCorridor")) == "InCorridor"
    with pytest.raises(ValueError):
        Atom.parse("inroom(")


def test_domain_rules_file_sits_next_to_the_domain():
    from ddp.beliefbase import domain_rules

    assert domain_rules(OFFICE_RULES.parent / "domain.pddl") == [OFFICE_RULES]
    assert domain_rules(OFFICE_RULES.parent) == [OFFICE_RULES]
    assert domain_rules(OFFICE_RULES.parent / "problems" / "office-2.pddl") == []


def test_belief_base_for_a_problem_declares_it_and_seeds_its_initial_state():
    from ddp import planning

    folder = OFFICE_RULES.parent
    problem = planning.read_problem(folder / "domain.pddl", folder / "problems" / "office-5.pddl")
    base = belief_base_for(problem, [OFFICE_RULES])
    grounded = base.groundings
    assert base.holds("InCorridor") and base.holds("DoorOf(doorc, roomc)")
    base.add_hypothesis("InRoom(roomc)", 3.0, chronicle())
    base.assert_external("Carrying(letter1)", 4.0)
    assert base.groundings == grounded  # every atom was declared up front
    current = problem_from_beliefs(base, problem)
    result = planning.plan_problem(current)
    assert result.solved and result.actions[0] == "(leave-rm roomc)"
