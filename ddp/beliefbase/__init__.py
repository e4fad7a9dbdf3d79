"""The belief base: ground facts with time and provenance, kept consistent by clingo.

Files follow the data flow: ``atoms`` (names: ``InRoom(roomb)`` ↔ ASP ↔ PDDL) →
``records`` (sources, events, history) → ``solver`` (rules files grounded once, beliefs
as externals) → ``base`` (``BeliefBase``: the policy, queries, ``why``, PDDL state);
``query`` parses queries and shell lines, ``shell`` answers them, ``runlog`` loads a run
directory. Localization (``At(door)`` from a pose) belongs to a domain:
``ddp.domains.office.localization``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

_LAZY = {
    "Atom": "ddp.beliefbase.atoms",
    "BeliefBase": "ddp.beliefbase.base",
    "Explanation": "ddp.beliefbase.base",
    "Event": "ddp.beliefbase.records",
    "Source": "ddp.beliefbase.records",
    "Shell": "ddp.beliefbase.shell",
    "load_run": "ddp.beliefbase.runlog",
    "domain_rules": "ddp.beliefbase.solver",
}

if TYPE_CHECKING:
    from ddp.beliefbase.atoms import Atom  # noqa: F401
    from ddp.beliefbase.base import BeliefBase, Explanation  # noqa: F401
    from ddp.beliefbase.records import Event, Source  # noqa: F401
    from ddp.beliefbase.runlog import load_run  # noqa: F401
    from ddp.beliefbase.shell import Shell  # noqa: F401
    from ddp.beliefbase.solver import domain_rules  # noqa: F401


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        import importlib

        return getattr(importlib.import_module(_LAZY[name]), name)
    raise AttributeError(f"module 'ddp.beliefbase' has no attribute {name!r}")


__all__ = sorted(_LAZY)
