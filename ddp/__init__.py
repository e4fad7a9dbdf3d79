"""DD&P: a Dual Dynamics behavior system and a deliberative layer working as peers.

The front door for users is small; each subpackage is usable on its own:

- ``ddp.sim``: pymunk arenas, the robot, its sensors and ground truth;
- ``ddp.runtime``: the DD engine, the closed loop, plan-as-advice execution, recording;
- ``ddp.recognizer``: qualitative activations, chronicles, ASP compilation, clingo matching;
- ``ddp.beliefbase``: facts with time and provenance, ASP rules, queries, the shell;
- ``ddp.planning``: PDDL through unified-planning.

Heavy modules load lazily, so ``import ddp`` is cheap.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

__version__ = "0.1.0"

_LAZY = {
    "run_scenario": ("ddp.scenario", "run_scenario"),
    "ScenarioRun": ("ddp.scenario", "ScenarioRun"),
}

if TYPE_CHECKING:
    from ddp.scenario import ScenarioRun, run_scenario  # noqa: F401


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        import importlib

        module_name, attr = _LAZY[name]
        return getattr(importlib.import_module(module_name), attr)
    raise AttributeError(f"module 'ddp' has no attribute {name!r}")


__all__ = ["__version__", "run_scenario", "ScenarioRun"]
