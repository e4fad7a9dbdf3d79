"""The executor's rules with a tiny fake belief base and planner (no clingo, no physics).

Operators come from the real office domain and the mission's problem (grounded by
unified-planning), so the preconditions and effects are the ones the mission runs with;
the belief base is a set.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from ddp.beliefbase.atoms import Atom
from ddp.executive.executor import Executor, ExecutorConfig, Planned
from ddp.executive.operators import ground, project

ROOT = Path(__file__).resolve().parents[2]
MISSION = ROOT / "examples" / "mail_delivery"
OFFICE_DOMAIN = ROOT / "domains" / "pddl" / "office" / "domain.pddl"
PLAN = ["(go-to-door roomb)", "(go-in-rm roomb doorb)", "(deliver letter1 roomb)"]
STATIC = {"DoorOf(doora, rooma)", "DoorOf(doorb, roomb)", "Destination(letter1, roomb)"}


@pytest.fixture(scope="module")
def problem():
    from ddp.planning import read_problem

    return read_problem(OFFICE_DOMAIN, MISSION / "problem.pddl")


class FakeBeliefs:
    def __init__(self, atoms) -> None:
        self.set = {Atom.parse(a) for a in atoms}
        self.log: list[tuple[str, str]] = []

    def atoms(self):
        return sorted(self.set)

    def assert_external(self, atom, time_s, source=None):
        self.set.add(Atom.parse(atom))
        self.log.append(("asserted", str(atom)))
        return [atom]

    def retract(self, atom, time_s, reason="retracted"):
        self.set.discard(Atom.parse(atom))
        self.log.append(("retracted", str(atom)))
        return [atom]

    def change(self, add=(), remove=()):
        self.set |= {Atom.parse(a) for a in add}
        self.set -= {Atom.parse(a) for a in remove}


class Harness:
    """An executor over FakeBeliefs whose planner returns scripted plans in turn."""

    SYMBOLIC = {"deliver", "pick-up"}

    def __init__(self, problem, atoms, plans, goals=("Delivered(letter1)",), **config):
        self.beliefs = FakeBeliefs(atoms)
        self.events: list[dict] = []
        self.influence: list[np.ndarray | None] = []
        self.calls: list[set[Atom]] = []
        scripted = [] if callable(plans) else list(plans)

        def plan_fn(believed, goal):
            self.calls.append(set(believed))
            if callable(plans):  # a planner of the test's own: (believed, goals) -> actions
                actions = plans(believed, goal)
            else:
                actions = scripted.pop(0) if scripted else None
            if actions is None:
                return Planned("unsolvable", [], "fake", 0.01, "no plan")
            return Planned("solved", [ground(problem, a) for a in actions], "fake", 0.01)

        def column(schema):
            return np.zeros(3) if schema in self.SYMBOLIC else np.array([5.0, -5.0, 0.0])

        self.executor = Executor(
            self.beliefs,
            plan_fn,
            goals,
            column,
            self.influence.append,
            self.events.append,
            ExecutorConfig(**config),
            parameters=lambda s: [p.name for p in problem.action(s).parameters],
        )

    def step(self, t, add=(), remove=()):
        if add or remove:
            self.beliefs.change(add, remove)
            self.executor.notify()
        self.executor.step(t)

    def kinds(self):
        return [(e["event"], e.get("operator")) for e in self.events]


START = {"InCorridor", "Carrying(letter1)", *STATIC}


def test_operators_ground_from_the_domain(problem) -> None:
    op = ground(problem, "(go-in-rm roomb doorb)")
    assert op.name == "go-in-rm(roomb, doorb)"
    assert op.pre_pos == {
        Atom.parse(a) for a in ("CloseTo(roomb)", "InCorridor", "DoorOf(doorb, roomb)")
    }
    assert op.pre_neg == {Atom.parse("Blocked(doorb)")}
    assert op.add == {Atom.parse("InRoom(roomb)")}
    assert op.delete == {Atom.parse("InCorridor"), Atom.parse("CloseTo(roomb)")}
    steps = [ground(problem, a) for a in PLAN]
    assert project(steps, {Atom.parse(a) for a in START}) is None
    broken = project(steps[1:], {Atom.parse(a) for a in START})
    assert broken == (0, ["CloseTo(roomb)"])


def test_first_operator_and_its_influence(problem) -> None:
    h = Harness(problem, START, [PLAN])
    h.step(0.0)
    assert h.kinds() == [("plan", None), ("operator", "go-to-door(roomb)")]
    assert h.events[0]["plan"] == [
        "go-to-door(roomb)",
        "go-in-rm(roomb, doorb)",
        "deliver(letter1, roomb)",
    ]
    assert h.influence[-1] is not None and h.influence[-1][0] == 5.0
    h.step(0.025)
    h.step(0.05)
    assert len(h.events) == 2, "nothing changed: no new decision"
    assert len(h.calls) == 1


def test_whole_mission_done_by_effects(problem) -> None:
    h = Harness(problem, START, [PLAN])
    h.step(0.0)
    h.step(10.0, add=["At(doorb)", "CloseTo(roomb)"])
    assert h.kinds()[-2:] == [("done", "go-to-door(roomb)"), ("operator", "go-in-rm(roomb, doorb)")]
    # going through the door ends being at it: the operator stays current
    h.step(12.0, remove=["At(doorb)", "CloseTo(roomb)"])
    assert h.executor.operator.name == "go-in-rm(roomb, doorb)"
    assert ("replan", None) not in h.kinds()
    h.step(15.0, add=["InRoom(roomb)"], remove=["InCorridor"])
    kinds = h.kinds()
    assert ("done", "go-in-rm(roomb, doorb)") in kinds
    # deliver is symbolic: the executor asserts its effects, the influence is cleared
    assert ("asserted", "Delivered(letter1)") in h.beliefs.log
    assert ("retracted", "Carrying(letter1)") in h.beliefs.log
    assert kinds[-2:] == [("done", "deliver(letter1, roomb)"), ("goal_reached", None)]
    assert h.influence[-1] is None
    assert h.executor.status == "reached"


def test_current_operator_achieved_at_once_is_done(problem) -> None:
    h = Harness(problem, START, [PLAN])
    h.step(0.0)
    # the first localization fix: the robot is at doorb already
    h.step(0.025, add=["At(doorb)", "CloseTo(roomb)"])
    assert h.kinds()[-2:] == [("done", "go-to-door(roomb)"), ("operator", "go-in-rm(roomb, doorb)")]


def test_achieved_step_is_skipped(problem) -> None:
    # a plan made for the corridor, while CloseTo(roomb) already holds
    h = Harness(problem, {*START, "CloseTo(roomb)"}, [PLAN])
    h.step(0.0)
    assert h.kinds()[1:] == [("skip", "go-to-door(roomb)"), ("operator", "go-in-rm(roomb, doorb)")]
    skip = next(e for e in h.events if e["event"] == "skip")
    assert "effects already hold: CloseTo(roomb)" in skip["reason"]


def test_opportunism_jumps_to_a_later_step(problem) -> None:
    h = Harness(problem, START, [PLAN])
    h.step(0.0)
    # the robot ends up in roomb while still heading for the door (e.g. pushed in)
    h.step(5.0, add=["InRoom(roomb)"], remove=["InCorridor"])
    kinds = h.kinds()
    assert ("skip", "go-in-rm(roomb, doorb)") in kinds
    assert ("goal_reached", None) in kinds
    assert len(h.calls) == 1, "no replanning was needed"


def test_timeout_replans_with_the_failure_believed(problem) -> None:
    second = ["(go-to-door roomb)", "(go-in-rm roomb doorb)", "(deliver letter1 roomb)"]
    h = Harness(
        problem,
        START,
        [PLAN, second, None],
        timeouts_s={"go-to-door": 20.0, "go-in-rm": 10.0},
        failure_beliefs={"go-in-rm": ["Blocked(?d)"]},
        failure_tries=1,  # no retry: the first failure is final
    )
    h.step(0.0)
    h.step(19.9)
    assert ("replan", None) not in h.kinds()
    h.step(20.1)  # go-to-door ran too long
    replan = next(e for e in h.events if e["event"] == "replan")
    assert replan["reason"].startswith("time-out: go-to-door(roomb)")
    assert h.kinds()[-1] == ("operator", "go-to-door(roomb)")
    h.step(21.0, add=["At(doorb)", "CloseTo(roomb)"])
    h.step(31.5)  # go-in-rm timed out at doorb
    assert ("asserted", "Blocked(doorb)") in h.beliefs.log
    assert Atom.parse("Blocked(doorb)") in h.calls[-1], "the replan sees the failure"
    last = h.events[-1]
    assert last["event"] == "goal_unreachable" and "unsolvable" in last["reason"]
    assert "go-in-rm(roomb, doorb) failed 1 time (Blocked(doorb))" in last["reason"]
    assert h.executor.status == "unreachable" and h.influence[-1] is None


FAILING = {"timeouts_s": {"go-in-rm": 10.0}, "failure_beliefs": {"go-in-rm": ["Blocked(?d)"]}}


def test_a_failure_belief_is_retried_before_it_is_final(problem) -> None:
    h = Harness(problem, START, [PLAN, None, PLAN, None], **FAILING)  # failure_tries = 2
    h.step(0.0)
    h.step(1.0, add=["At(doorb)", "CloseTo(roomb)"])  # go-to-door done: go-in-rm runs
    h.step(11.5)  # go-in-rm timed out: Blocked(doorb), no plan, so retry without it
    assert h.beliefs.log[:2] == [("asserted", "Blocked(doorb)"), ("retracted", "Blocked(doorb)")]
    assert h.executor.operator.name == "go-in-rm(roomb, doorb)"  # tried again
    assert h.executor.status == "running"
    h.step(22.0)  # fails again: now final
    assert h.beliefs.log[-1] == ("asserted", "Blocked(doorb)")
    last = h.events[-1]
    assert last["event"] == "goal_unreachable"
    assert "go-in-rm(roomb, doorb) failed 2 times (Blocked(doorb))" in last["reason"]
    assert Atom.parse("Blocked(doorb)") in h.beliefs.set


def test_a_failure_belief_is_dropped_when_the_operator_succeeds_after_all(problem) -> None:
    h = Harness(
        problem, START, [PLAN, None, ["(deliver letter1 roomb)"]], **FAILING, failure_tries=1
    )
    h.step(0.0)
    h.step(1.0, add=["At(doorb)", "CloseTo(roomb)"])
    h.step(11.5)  # go-in-rm timed out, no plan: unreachable while Blocked(doorb) is believed
    assert h.executor.status == "unreachable"
    # the robot got into roomb after all (e.g. pushed through): the door was not blocked
    h.step(12.0, add=["InRoom(roomb)"], remove=["InCorridor", "CloseTo(roomb)"])
    assert ("retracted", "Blocked(doorb)") in h.beliefs.log
    assert h.executor.failed == {}
    assert h.executor.status == "reached"  # replanned: deliver, done
    assert Atom.parse("Delivered(letter1)") in h.beliefs.set


def test_other_goals_first_while_a_failure_is_believed(problem) -> None:
    goals = ("Delivered(letter1)", "Delivered(letter2)")
    start = {*START, "Carrying(letter2)", "Destination(letter2, rooma)"}
    both = [*PLAN, "(leave-rm roomb)", "(go-to-door rooma)", "(go-in-rm rooma doora)"]
    both.append("(deliver letter2 rooma)")
    only_a = ["(go-to-door rooma)", "(go-in-rm rooma doora)", "(deliver letter2 rooma)"]
    blocked, letter1 = Atom.parse("Blocked(doorb)"), Atom.parse("Delivered(letter1)")

    def planner(believed, wanted):  # roomb cannot be reached while its door is blocked
        if blocked in believed:
            return None if letter1 in wanted else only_a
        return PLAN if Atom.parse("Delivered(letter2)") in believed else both

    h = Harness(problem, start, planner, goals=goals, **FAILING)
    h.step(0.0)
    h.step(1.0, add=["At(doorb)", "CloseTo(roomb)"])
    h.step(11.5)  # go-in-rm(roomb) failed: no plan for both, a plan for letter2 alone
    deferred = [e for e in h.events if e["event"] == "plan" and "deferred" in e["reason"]]
    assert len(deferred) == 1 and "deferred Delivered(letter1)" in deferred[0]["reason"]
    assert deferred[0]["goals"] == ["Delivered(letter2)"]
    assert h.executor.deferred == [Atom.parse("Delivered(letter1)")]
    assert h.executor.operator.name == "go-to-door(rooma)"
    # letter2 delivered: the deferred goal is retried without the failure belief
    h.step(30.0, add=["Delivered(letter2)"], remove=["Carrying(letter2)", "CloseTo(roomb)"])
    assert ("retracted", "Blocked(doorb)") in h.beliefs.log
    assert h.executor.deferred == [] and h.executor.operator.name == "go-to-door(roomb)"


def test_plan_that_cannot_reach_the_goal_is_replaced(problem) -> None:
    h = Harness(problem, START, [["(go-to-door roomb)"], PLAN])
    h.step(0.0)
    replan = [e for e in h.events if e["event"] == "replan"]
    assert len(replan) == 1
    assert replan[0]["reason"] == "serious change: the plan no longer reaches Delivered(letter1)"
    assert h.executor.operator.name == "go-to-door(roomb)"
    assert len(h.executor.steps) == 3


def test_new_goal_replans(problem) -> None:
    h = Harness(problem, START, [PLAN, PLAN])
    h.step(0.0)
    h.executor.add_goal("Delivered(letter1)", 4.0)  # already a goal: still a replan request
    h.executor.add_goal("InRoom(roomb)", 4.0)
    h.step(4.0)
    replan = [e for e in h.events if e["event"] == "replan"]
    assert len(replan) == 1 and "new goal InRoom(roomb)" in replan[0]["reason"]
    assert h.events[-2]["goals"] == ["Delivered(letter1)", "InRoom(roomb)"]


def test_serious_change_replans(problem) -> None:
    h = Harness(problem, START, [PLAN, PLAN])
    h.step(0.0)
    h.step(2.0, remove=["Carrying(letter1)"])  # deliver relies on it
    replan = next(e for e in h.events if e["event"] == "replan")
    assert replan["reason"] == "serious change: deliver(letter1, roomb) needs Carrying(letter1)"


def test_replans_are_bounded(problem) -> None:
    h = Harness(problem, START, [PLAN] * 10, max_replans=2)
    h.step(0.0)
    for k in range(4):  # every new plan at once loses a fact it relies on
        h.step(1.0 + k, remove=["Carrying(letter1)"])
        h.beliefs.change(add=["Carrying(letter1)"])
    assert h.executor.status == "unreachable"
    assert len([e for e in h.events if e["event"] == "replan"]) == 3
    assert "gave up after 2 replans" in h.events[-1]["reason"]


def test_goal_achieved_on_the_way_skips_the_rest(problem) -> None:
    h = Harness(problem, START, [PLAN])
    h.step(0.0)
    # the addressee met in the corridor takes the letter: an external fact
    h.step(6.0, add=["Delivered(letter1)"], remove=["Carrying(letter1)"])
    kinds = h.kinds()
    assert kinds[-4:] == [
        ("skip", "go-to-door(roomb)"),
        ("skip", "go-in-rm(roomb, doorb)"),
        ("skip", "deliver(letter1, roomb)"),
        ("goal_reached", None),
    ]
    assert ("done", "go-to-door(roomb)") not in kinds
    assert h.influence[-1] is None


def test_operator_that_went_elsewhere_fails(problem) -> None:
    h = Harness(
        problem,
        START,
        [PLAN, None],
        failure_beliefs={"go-in-rm": ["Blocked(?d)"]},
        failure_tries=1,
    )
    h.step(0.0)
    h.step(10.0, add=["At(doorb)", "CloseTo(roomb)"])
    h.step(14.0, remove=["At(doorb)", "CloseTo(roomb)"])  # passing the door: still fine
    assert ("replan", None) not in h.kinds()
    # the robot ends up in roomc instead
    h.step(30.0, add=["InRoom(roomc)"], remove=["InCorridor"])
    replan = next(e for e in h.events if e["event"] == "replan")
    assert "go-in-rm(roomb, doorb) went elsewhere" in replan["reason"]
    assert ("asserted", "Blocked(doorb)") in h.beliefs.log
    assert h.events[-1]["event"] == "goal_unreachable"
    assert "Blocked(doorb)" in h.events[-1]["reason"]
