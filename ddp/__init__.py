"""DD&P: a Dual Dynamics behavior system and a deliberative layer working as peers.

The front door for users is small (``run_scenario``, ``ScenarioRun``); the packages are
layers, each importing only from those below it (the order is in pyproject.toml):

- ``ddp.cli``: the ``ddp`` command; ``ddp.testing``: the pytest plugin;
- ``ddp.scenario``: scenario files, the assembly of one closed loop, run results;
- ``ddp.domains``: domain packages (``ddp.domains.office``: behaviors, percepts,
  localization, faults, problems, floors);
- ``ddp.executive``: plan-as-advice execution, and what a domain supplies;
- ``ddp.runtime``: the DD engine and the closed loop; ``ddp.planning``: PDDL through
  unified-planning;
- ``ddp.recognizer``, ``ddp.beliefbase``, ``ddp.sim``: chronicles in ASP, facts kept
  consistent by clingo, the pymunk world with ground truth;
- ``ddp.logio``, ``ddp.tomlfile``, ``ddp.command``, ``ddp.errors``: shared small parts.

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
