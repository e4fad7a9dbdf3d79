"""PDDL planning: read, plan with Fast Downward or any unified-planning engine, validate.

The data flow is in the file list. Files: ``sexpr`` → ``pddl_reader`` (DD&P's reader,
errors that name the construct) → ``pddl_task`` (plain data) → ``fd_direct`` (Fast
Downward on the files; ``fd_translate`` its translator) → ``simulator`` (the validator,
the plan's cost). unified-planning problems: ``pddl_files`` (its reader, errors with
positions) → ``planners`` (engines by name, timeouts, validation; ``fd_inprocess`` the
fast replanning engine) → ``result`` (``PlanResult``); ``state`` builds a problem from
believed atoms (and a belief base from a problem). The office domain's problem generator
is :mod:`ddp.domains.office.problems`.

    from ddp.planning import plan, plan_problem
    result = plan("domains/pddl/office/domain.pddl", "domains/pddl/office/problems/office-5.pddl")
    result.actions   # ['(go-to-door roomd)', '(go-in-rm roomd doord)', ...]
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

_LAZY = {
    "plan": "ddp.planning.planners",
    "plan_problem": "ddp.planning.planners",
    "list_planners": "ddp.planning.planners",
    "validate": "ddp.planning.planners",
    "UnknownPlanner": "ddp.planning.planners",
    "DEFAULT_PLANNER": "ddp.planning.planners",
    "PlanResult": "ddp.planning.result",
    "read_problem": "ddp.planning.pddl_files",
    "read_domain": "ddp.planning.pddl_files",
    "check_pddl": "ddp.planning.pddl_files",
    "read_task": "ddp.planning.pddl_reader",
    "check_plan": "ddp.planning.simulator",
    "with_initial_state": "ddp.planning.state",
    "goal_atoms": "ddp.planning.state",
    "initial_atoms": "ddp.planning.state",
    "belief_base_for": "ddp.planning.state",
    "problem_from_beliefs": "ddp.planning.state",
}

if TYPE_CHECKING:
    from ddp.planning.pddl_files import check_pddl, read_domain, read_problem  # noqa: F401
    from ddp.planning.pddl_reader import read_task  # noqa: F401
    from ddp.planning.planners import (  # noqa: F401
        DEFAULT_PLANNER,
        UnknownPlanner,
        list_planners,
        plan,
        plan_problem,
        validate,
    )
    from ddp.planning.result import PlanResult  # noqa: F401
    from ddp.planning.simulator import check_plan  # noqa: F401
    from ddp.planning.state import (  # noqa: F401
        belief_base_for,
        goal_atoms,
        initial_atoms,
        problem_from_beliefs,
        with_initial_state,
    )


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        import importlib

        return getattr(importlib.import_module(_LAZY[name]), name)
    raise AttributeError(f"module 'ddp.planning' has no attribute {name!r}")


__all__ = sorted(_LAZY)
