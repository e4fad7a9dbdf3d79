"""What a domain package supplies, so that the core knows no domain.

A domain (the office: :mod:`ddp.domains.office`) is a package that exports ``DOMAIN``, a
:class:`Domain`: its behaviors and sensor filters, its localization (the belief source
from the pose estimate, see :mod:`ddp.executive.localization`), default time-outs of its
operator schemas, and extra scenario sections (the office: ``[faults]``). A scenario
names it with ``[scenario] domain = "ddp.domains.office"`` (the default). Its text files
(PDDL, influence matrix, belief rules, chronicles) stay where users look for them and are
named by the scenario.

```python
DOMAIN = Domain(
    name="warehouse",
    behaviors=warehouse_behaviors,            # callable(**params) -> list of behaviors
    perception=WarehousePerception,           # callable(spec=, seed=, dt_s=) -> percepts
    localization=lambda setting, options: ShelfLocalization(setting.floor_plan.rooms),
)
```
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from ddp.executive.localization import Localization, Setting
from ddp.runtime.behavior import Behavior
from ddp.tomlfile import Table


@dataclass(frozen=True)
class Section:
    """An extra scenario section a domain understands (e.g. ``[faults]``).

    ``edit_world(scenario, arena, noise) -> (arena, noise)`` runs before the world is
    built; ``hooks(scenario, loop) -> [hook, ...]`` after the deliberation hook exists.
    """

    edit_world: Callable[[Any, Any, Any], tuple[Any, Any]] | None = None
    hooks: Callable[[Any, Any], list[Any]] | None = None


@dataclass(frozen=True)
class TeamSystem:
    """How a domain's robots cooperate through team variables (paper Sec. 2), for
    scenarios with ``[[robots]]``.

    ``exports``: the names each robot's behavior system exports (only it writes them;
    the others read them as ``<robot>_<name>``); ``behaviors`` and ``perception``: the
    inventory and sensor filters of a robot in a team (they read the received values);
    ``member(setting, perception, name, robots)``: robot ``name``'s side of the link, a
    :class:`ddp.runtime.team_loop.TeamMember` (what it exports each tick, how the
    received values reach its behaviors); ``robots`` are all the team's names in the
    scenario's order (e.g. who goes first where two claim the same thing at once).
    ``check(robots)``, optional: the robots' scenarios together, as ``(name, scenario)``
    pairs in the scenario's order, before anything is built; it raises a located
    ``InputError`` for what no single robot's sections show (the same letter given to
    two robots).
    """

    exports: tuple[str, ...]
    behaviors: Callable[..., list[Behavior]]
    perception: Callable[..., Any]
    member: Callable[[Setting, Any, str, Sequence[str]], Any]
    check: Callable[[Sequence[tuple[str, Any]]], None] | None = None


def _no_options(table: Table) -> None:
    return None


@dataclass(frozen=True)
class Domain:
    """A domain package's parts (see the module docstring)."""

    name: str
    behaviors: Callable[..., list[Behavior]]
    perception: Callable[..., Any] | None = None
    # (Setting, options from parse_localization) -> the belief source from the pose estimate
    localization: Callable[[Setting, Any], Localization] | None = None
    # the domain's own keys of [deliberation], read by parse_localization
    localization_keys: frozenset[str] = frozenset()
    parse_localization: Callable[[Table], Any] = _no_options
    operator_timeouts_s: Mapping[str, float] = field(default_factory=dict)
    sections: Mapping[str, Section] = field(default_factory=dict)
    # ``--fault NAME[=VALUE]`` on the command line -> (section key, value) of [faults]
    parse_fault: Callable[[str], tuple[str, Any]] | None = None
    # (scenario, arena, start pose name) -> PDDL problem text, for a [deliberation] that
    # names no problem (the office: from the floor plan and the [errand])
    generate_problem: Callable[[Any, Any, str], str] | None = None
    # the section ``faults=`` / ``--fault`` set keys of
    fault_section: str = "faults"
    # (scenario, ["letter1=roomb", ...]): errands from the command line (``--deliver``)
    apply_errands: Callable[[Any, list[str]], None] | None = None
    # sections that only make sense with the deliberation (left out without it)
    needs_deliberation: frozenset[str] = frozenset()
    # several robots on one floor: the team variables of its behavior systems
    team: TeamSystem | None = None

    def behavior_names(self) -> list[str]:
        return [b.name for b in self.behaviors()]
