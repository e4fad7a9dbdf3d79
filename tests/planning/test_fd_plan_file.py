"""The in-process Fast Downward engine reads FD's plan file as unified-planning's own
PDDL reader does (the oracle: ``PDDLPlanner._plan_from_str``), and leaves what it does
not read to that reader."""

from __future__ import annotations

from pathlib import Path

import pytest
from unified_planning.engines.pddl_planner import PDDLPlanner
from unified_planning.io import PDDLWriter

from ddp.planning.fd_inprocess import InProcessFastDownward
from ddp.planning.pddl_files import read_problem

DATA = Path(__file__).parent / "data" / "gripper"


@pytest.fixture(scope="module")
def setting():
    problem = read_problem(DATA / "domain.pddl", DATA / "problem.pddl")
    writer = PDDLWriter(problem)
    writer.get_domain()  # the writer's renamings exist once it has written
    writer.get_problem()
    return problem, writer.get_item_named


PLAN = """(pick ball1 rooma left)
( MOVE rooma   roomb )
(drop ball1 roomb left)
; cost = 3 (unit cost)
"""


def test_a_plan_file_is_read_as_unified_planning_reads_it(setting):
    problem, named = setting
    ours = InProcessFastDownward()._plan_from_str(problem, PLAN, named)
    theirs = PDDLPlanner._plan_from_str(InProcessFastDownward(), problem, PLAN, named)
    assert [str(a) for a in ours.actions] == [str(a) for a in theirs.actions]
    assert len(ours.actions) == 3
    assert ours.actions[1].action.name == "move"
    assert [str(p) for p in ours.actions[1].actual_parameters] == ["rooma", "roomb"]


def test_an_empty_plan_is_an_empty_plan(setting):
    problem, named = setting
    assert InProcessFastDownward()._plan_from_str(problem, "; cost = 0\n", named).actions == []


def test_what_it_cannot_read_raises_unified_plannings_error(setting):
    problem, named = setting
    with pytest.raises(Exception) as ours:
        InProcessFastDownward()._plan_from_str(problem, "pick ball1 rooma left\n", named)
    with pytest.raises(Exception) as theirs:
        PDDLPlanner._plan_from_str(
            InProcessFastDownward(), problem, "pick ball1 rooma left\n", named
        )
    assert type(ours.value) is type(theirs.value)


def test_a_plan_computes_the_problems_kind_once_and_leaves_the_problem_as_it_was(monkeypatch):
    import copy
    import pickle

    from unified_planning.model import Problem

    from ddp.planning.planners import _kind_computed_once, plan_problem
    from ddp.planning.result import PlanStatus

    problem = read_problem(DATA / "domain.pddl", DATA / "problem.pddl")
    kind_before = problem.kind
    calls = []
    factory = Problem._kind_factory
    monkeypatch.setattr(Problem, "_kind_factory", lambda self: calls.append(1) or factory(self))
    result = plan_problem(problem)
    assert result.status == PlanStatus.SOLVED and len(result.actions) == 11
    assert len(calls) == 1
    assert type(problem) is Problem
    assert problem.kind == kind_before and len(calls) == 2  # computed again, as before
    # nested blocks (a plan call inside another's) share the outer registration, and the
    # problem pickles and copies inside a block as anywhere else
    with _kind_computed_once(problem):
        assert plan_problem(problem).status == PlanStatus.SOLVED
        assert problem.kind == kind_before
        restored = pickle.loads(pickle.dumps(problem))
        assert type(restored) is Problem and str(restored) == str(problem)
        copied = copy.deepcopy(problem)
    assert len(calls) == 3
    assert type(copied) is Problem and copied.kind == kind_before and len(calls) == 4
