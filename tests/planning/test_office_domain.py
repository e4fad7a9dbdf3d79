"""The office domain's files: actions, influence matrix (Table 2), problem generator."""

from __future__ import annotations

import numpy as np
import pytest
from cases import OFFICE, OFFICE_DOMAIN, office_problem_file
from unified_planning.shortcuts import SequentialSimulator

from ddp.domains.office.problems import office_problem
from ddp.planning import plan, read_domain, read_problem
from ddp.planning.detours import self_overwriting, without_detours
from ddp.planning.planners import plan_from_pddl
from ddp.runtime.influence import InfluenceMatrix

BEHAVIORS = [
    "CloseToDoor",
    "InCorridor",
    "TimeOut",
    "TurnToDoor",
    "GoThruDoor",
    "FollowRightWall",
    "FollowLeftWall",
    "AvoidColl",
    "Wander",
]
TABLE_2 = [5, 0, 0, 0, 0, -5, -5, 0, -2]  # the paper's GO-IN-RM(x) column


def test_domain_has_the_operators_and_predicates():
    domain = read_domain(OFFICE_DOMAIN)
    assert {a.name for a in domain.actions} == {
        "go-to-door",
        "go-in-rm",
        "leave-rm",
        "pick-up",
        "deliver",
    }
    names = {f.name for f in domain.fluents}
    for predicate in (
        "in-room",
        "close-to",
        "at",
        "in-corridor",
        "door-of",
        "carrying",
        "letter-at",
        "delivered",
        "blocked",
    ):
        assert predicate in names
    go_in = domain.action("go-in-rm")
    assert [p.name for p in go_in.parameters] == ["r", "d"]
    assert [str(p) for p in go_in.preconditions] == [
        "(close-to(r) and in-corridor and door-of(d, r) and (not blocked(d)))"
    ]


@pytest.mark.parametrize("rooms", [5, 20])
def test_plans_go_into_a_room_through_its_own_door(rooms):
    generated = office_problem(rooms)
    door_of = dict(zip(generated.rooms, generated.doors, strict=True))
    actions = plan(OFFICE_DOMAIN, office_problem_file(rooms)).actions
    entries = [a.strip("()").split()[1:] for a in actions if a.startswith("(go-in-rm ")]
    assert entries
    assert all(door == door_of[room] for room, door in entries), entries


def test_a_blocked_door_rules_its_room_out(tmp_path):
    """Blocking the door of a room a letter must reach makes the problem unsolvable;
    blocking the door of a room no letter involves changes nothing."""
    free = office_problem(5)
    door_of = dict(zip(free.rooms, free.doors, strict=True))
    involved = {room for trip in free.letters.values() for room in trip}
    needed = door_of[sorted(involved)[0]]
    idle = door_of[sorted(set(free.rooms) - involved)[0]]
    path = tmp_path / "office-5-blocked.pddl"
    path.write_text(office_problem(5, blocked=(needed,)).to_pddl())
    assert f"(blocked {needed})" in path.read_text()
    assert plan(OFFICE_DOMAIN, path).status == "unsolvable"
    path.write_text(office_problem(5, blocked=(idle,)).to_pddl())
    assert plan(OFFICE_DOMAIN, path).solved
    with pytest.raises(ValueError, match="not a door"):
        office_problem(5, blocked=("doorz",))


def test_plans_are_close_to_one_door_at_a_time():
    """After every go-to-door only its room is close-to (the universal effect)."""
    problem = read_problem(OFFICE_DOMAIN, office_problem_file(5))
    result = plan(OFFICE_DOMAIN, office_problem_file(5))
    assert result.solved, result.message
    went = 0
    close_to = problem.fluent("close-to")
    rooms = list(problem.objects(problem.user_type("room")))
    with SequentialSimulator(problem) as simulator:
        state = simulator.get_initial_state()
        for step in plan_from_pddl(problem, result.actions).actions:
            state = simulator.apply(state, step)
            near = [r for r in rooms if state.get_value(close_to(r)).is_true()]
            assert len(near) <= 1, (step, near)
            went += step.action.name == "go-to-door"
    assert went >= 2


def test_influence_matrix_loads_and_has_table_2():
    domain = read_domain(OFFICE_DOMAIN)
    matrix = InfluenceMatrix.load(
        OFFICE / "influence.txt", behaviors=BEHAVIORS, operators=[a.name for a in domain.actions]
    )
    assert set(matrix.operators) == {a.name for a in domain.actions}
    np.testing.assert_array_equal(matrix.column("go-in-rm", BEHAVIORS), TABLE_2)
    for symbolic in ("pick-up", "deliver"):
        assert not matrix.column(symbolic, BEHAVIORS).any()
    for schema in matrix.operators:
        assert np.all(np.abs(matrix.column(schema, BEHAVIORS)) <= 40)


@pytest.mark.parametrize("rooms", [2, 5, 20, 50])
def test_generated_problems_parse_with_the_right_sizes(rooms):
    problem = read_problem(OFFICE_DOMAIN, office_problem_file(rooms))
    room_type = problem.user_type("room")
    assert len(list(problem.objects(room_type))) == rooms


def test_generator_is_deterministic_and_seeded():
    assert office_problem(20, seed=1) == office_problem(20, seed=1)
    assert office_problem(20, seed=1).letters != office_problem(20, seed=2).letters
    problem = office_problem(30, letters=7, start="roomab")
    assert len(problem.letters) == 7 and problem.rooms[27] == "roomab"
    assert "(in-room roomab)" in problem.init()
    for here, there in problem.letters.values():
        assert here != there
    with pytest.raises(ValueError):
        office_problem(1)


def test_only_go_to_door_is_self_overwriting():
    domain = read_domain(OFFICE_DOMAIN)
    assert {a.name for a in domain.actions if self_overwriting(a)} == {"go-to-door"}


@pytest.mark.parametrize("rooms", [5, 20])
def test_plans_have_no_detours_between_doors(rooms):
    actions = plan(OFFICE_DOMAIN, office_problem_file(rooms)).actions
    assert actions
    schemas = [a.split()[0] for a in actions]
    assert all(not (a == b == "(go-to-door") for a, b in zip(schemas, schemas[1:], strict=False)), (
        actions
    )


def test_detour_is_dropped_and_the_rest_kept():
    problem = read_problem(OFFICE_DOMAIN, office_problem_file(2))
    steps = ["(go-to-door roomb)", "(go-to-door rooma)", "(go-in-rm rooma doora)"]
    shorter = without_detours(plan_from_pddl(problem, steps))
    assert [str(a) for a in shorter.actions] == ["go-to-door(rooma)", "go-in-rm(rooma, doora)"]
