"""ddp.planning.plan / plan_problem on standard IPC domains and the office domain."""

from __future__ import annotations

import pytest
from cases import DATA, IPC, OFFICE_DOMAIN, PYPERPLAN_IPC, ROOT, UNSOLVABLE, office_problem_file
from unified_planning.engines import ValidationResultStatus
from unified_planning.shortcuts import PlanValidator

from ddp.beliefbase.atoms import Atom
from ddp.domains.office.problems import office_problem
from ddp.errors import InputError
from ddp.planning import (
    PlanResult,
    UnknownPlanner,
    check_pddl,
    list_planners,
    plan,
    plan_problem,
    read_problem,
    with_initial_state,
)
from ddp.planning.planners import plan_from_pddl
from ddp.planning.result import PlanStatus


def independently_valid(domain, problem_path, actions) -> bool:
    """unified-planning's validator on a freshly parsed problem (not the planner's copy)."""
    import warnings

    from unified_planning.io import PDDLReader

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)  # pyparsing names inside the reader
        problem = PDDLReader().parse_problem(str(domain), str(problem_path))
    steps = plan_from_pddl(problem, actions)
    with PlanValidator(problem_kind=problem.kind, plan_kind=steps.kind) as validator:
        return validator.validate(problem, steps).status == ValidationResultStatus.VALID


@pytest.mark.parametrize("name", sorted(IPC))
def test_fast_downward_solves_ipc_domains_with_valid_plans(name):
    domain, problem = IPC[name]
    result = plan(domain, problem)
    assert result.status is PlanStatus.SOLVED, result.message
    assert result.planner == "fast-downward"
    assert result.actions and all(a.startswith("(") and a.endswith(")") for a in result.actions)
    assert independently_valid(domain, problem, result.actions)


@pytest.mark.parametrize("name", PYPERPLAN_IPC)
def test_pyperplan_solves_strips_ipc_domains(name):
    domain, problem = IPC[name]
    result = plan(domain, problem, planner="pyperplan")
    assert result.solved, result.message
    assert independently_valid(domain, problem, result.actions)


@pytest.mark.parametrize("rooms", [2, 5, 20])
def test_office_problems_with_fast_downward_deliver_every_letter(rooms):
    path = office_problem_file(rooms)
    result = plan(OFFICE_DOMAIN, path)
    assert result.solved, result.message
    assert independently_valid(OFFICE_DOMAIN, path, result.actions)
    letters = office_problem(rooms).letters
    delivered = {a.split()[1] for a in result.actions if a.startswith("(deliver ")}
    assert delivered == set(letters)


@pytest.mark.parametrize("rooms", [2, 5])
def test_office_problems_with_pyperplan(rooms):
    # pyperplan gets the universal effect of go-to-door compiled away by unified-planning
    path = office_problem_file(rooms)
    result = plan(OFFICE_DOMAIN, path, planner="pyperplan")
    assert result.solved, result.message
    assert independently_valid(OFFICE_DOMAIN, path, result.actions)


def test_committed_office_problems_are_the_generators_output():
    for rooms in (2, 5, 20, 50):
        assert office_problem_file(rooms).read_text() == office_problem(rooms).to_pddl()


def test_unsolvable_is_a_result_not_an_exception():
    result = plan(*UNSOLVABLE)
    assert isinstance(result, PlanResult)
    assert result.status == "unsolvable" and result.actions == []
    assert result.status is PlanStatus.UNSOLVABLE and not result.solved


def test_fast_downward_timeout_is_reported():
    result = plan(OFFICE_DOMAIN, office_problem_file(50), timeout_s=0.01)
    assert result.status == "timeout"


def test_pyperplan_timeout_kills_the_search():
    # pyperplan (in-process, no timeout of its own) needs seconds to ground 50 rooms
    result = plan(OFFICE_DOMAIN, office_problem_file(50), planner="pyperplan", timeout_s=0.5)
    assert result.status == "timeout"
    assert result.seconds < 5


def test_unknown_planner_lists_the_available_ones():
    with pytest.raises(UnknownPlanner) as info:
        plan(*IPC["blocks"], planner="no-such-planner")
    assert "fast-downward" in info.value.names and "pyperplan" in str(info.value)
    assert {"fast-downward", "pyperplan"} <= set(list_planners())


def test_negative_preconditions_are_compiled_away_for_pyperplan(tmp_path):
    domain = tmp_path / "d.pddl"
    domain.write_text(
        "(define (domain lamp) (:requirements :strips :negative-preconditions)\n"
        " (:predicates (on) (done))\n"
        " (:action switch-on :parameters () :precondition (not (on)) :effect (on))\n"
        " (:action finish :parameters () :precondition (on) :effect (done)))"
    )
    problem = tmp_path / "p.pddl"
    problem.write_text("(define (problem p) (:domain lamp) (:init) (:goal (done)))")
    result = plan(domain, problem, planner="pyperplan")
    assert result.actions == ["(switch-on)", "(finish)"]


def test_replanning_from_believed_atoms():
    base = read_problem(OFFICE_DOMAIN, office_problem_file(2))
    believed = [
        Atom.parse(a) for a in ("InRoom(roomb)", "Carrying(letter1)", "DoorOf(doora, rooma)")
    ]
    result = plan_problem(with_initial_state(base, believed))
    assert result.actions == ["(deliver letter1 roomb)"]
    # the parsed problem itself is untouched
    assert plan_problem(base).actions[0] != "(deliver letter1 roomb)"


def test_with_initial_state_replaces_dynamic_and_keeps_static_facts():
    base = read_problem(OFFICE_DOMAIN, office_problem_file(2))
    state = with_initial_state(base, [Atom.parse("InRoom(rooma)")])
    true = {str(k) for k, v in state.explicit_initial_values.items() if v.is_true()}
    assert "in-room(rooma)" in true
    assert "in-corridor" not in true  # dynamic: taken from the beliefs
    assert "door-of(doora, rooma)" in true  # static: kept from the problem
    assert "letter-at(letter1, rooma)" not in true  # dynamic, not believed


def test_malformed_problem_raises_input_error_with_position(tmp_path):
    bad = tmp_path / "bad.pddl"
    bad.write_text(
        "(define (problem x) (:domain office)\n (:objects a - room)\n"
        " (:init (in-corridor) (foo a))\n (:goal (in-room a)))"
    )
    with pytest.raises(InputError) as info:
        plan(OFFICE_DOMAIN, bad)
    assert (info.value.path, info.value.line, info.value.col) == (bad, 3, 24)
    assert info.value.message == "unknown predicate 'foo'"


def test_check_pddl_finds_the_domain_of_a_problem(tmp_path):
    assert check_pddl(OFFICE_DOMAIN).startswith("ok (PDDL domain office: 5 actions")
    assert "office-5" in check_pddl(office_problem_file(5))
    assert "blocks-4-0" in check_pddl(DATA / "blocks" / "problem.pddl")
    lonely = tmp_path / "p.pddl"
    lonely.write_text("(define (problem p) (:domain d) (:init) (:goal (and)))")
    with pytest.raises(InputError):
        check_pddl(lonely)


def test_check_pddl_takes_the_domain_a_scenario_names_for_the_problem(tmp_path):
    mission = ROOT / "examples" / "mail_delivery"
    assert "mail-delivery-mailroom" in check_pddl(mission / "problem_mailroom.pddl")
    problem = tmp_path / "mission.pddl"
    problem.write_text(office_problem_file(2).read_text())
    other = tmp_path / "other.toml"
    other.write_text(f'[deliberation]\ndomain = "{OFFICE_DOMAIN}"\nproblem = "elsewhere.pddl"\n')
    with pytest.raises(InputError, match="no scenario next to it names its domain"):
        check_pddl(problem)
    (tmp_path / "scenario.toml").write_text(
        f'[deliberation]\ndomain = "{OFFICE_DOMAIN}"\nproblem = "mission.pddl"\n'
    )
    assert check_pddl(problem).endswith(f"domain {OFFICE_DOMAIN})")


def test_fast_downward_does_not_use_the_current_directory(tmp_path, monkeypatch):
    # another planner call in the same directory would overwrite ./output.sas; a directory
    # of that name makes any use of it fail
    (tmp_path / "output.sas").mkdir()
    monkeypatch.chdir(tmp_path)
    result = plan(*IPC["blocks"])
    assert result.solved, result.message


@pytest.mark.parametrize("name", ["blocks", "miconic-adl"])
def test_in_process_fast_downward_solves_ipc_domains(name):
    domain, problem = IPC[name]
    result = plan(domain, problem, planner="fast-downward-inprocess")
    assert result.solved, result.message
    assert independently_valid(domain, problem, result.actions)


def test_replanning_with_fast_downward_translates_in_this_process(monkeypatch):
    # the executor's default planner name takes the fastest path: the translator runs in
    # this process (fd_inprocess), not in FD's driver's subprocesses
    from ddp.planning import fd_inprocess

    calls, original = [], fd_inprocess.translate

    def spy(*args):
        calls.append(args)
        return original(*args)

    monkeypatch.setattr(fd_inprocess, "translate", spy)
    problem = read_problem(OFFICE_DOMAIN, office_problem_file(20))
    default = plan_problem(problem, "fast-downward")
    assert default.solved and default.planner == "fast-downward" and len(calls) == 1
    named = plan_problem(problem, "fast-downward-inprocess")
    assert named.actions == default.actions and len(calls) == 2


def test_in_process_fast_downward_unsolvable_and_timeout():
    assert plan(*UNSOLVABLE, planner="fast-downward-inprocess").status == "unsolvable"
    result = plan(
        OFFICE_DOMAIN, office_problem_file(50), planner="fast-downward-inprocess", timeout_s=0.001
    )
    assert result.status == "timeout"
