"""Faults a scenario can switch on (``[faults]`` in scenario.toml, ``ddp run --fault``).

```toml
[faults]
door_closed = "doorb"              # a leaf closes the door (true: the goal room's door;
                                   # a list or "doorb,doorc" closes several)
door_blocked = "doorb"             # a box stands in the doorway (true: the goal room's door)
odometry_drift = 3.0               # odometry noise x3 (true: x3; dead reckoning drifts faster)
new_goal = "Delivered(letter2)@15" # a goal asserted from outside at 15 s (or {at, goal})
assert_fact = "Delivered(letter1)@10"  # an external fact at 10 s (or {at, fact})
```

Door faults and drift change the world before it is built (``edit_world``); timed goals
and facts are a loop hook (``hooks_from_scenario``) talking to the deliberation hook.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any

from ddp.beliefbase.atoms import Atom, AtomError
from ddp.beliefbase.records import Source
from ddp.executive.deliberation import Deliberation
from ddp.planning import goal_atoms, initial_atoms, read_problem
from ddp.sim.arena import Obstacle
from ddp.tomlfile import Table, load_dataclass

FAULTS = ("door_closed", "door_blocked", "odometry_drift", "new_goal", "assert_fact")
DEFAULT_DRIFT = 3.0
BOX_RADIUS_M = 0.3


@dataclass
class FaultsSection:
    """The ``[faults]`` keys as written (see the module docstring)."""

    door_closed: bool | str | list[str] = False
    door_blocked: bool | str | list[str] = False
    odometry_drift: bool | float = False
    new_goal: bool | str | dict[str, Any] = False
    assert_fact: bool | str | dict[str, Any] = False


def faults_of(scenario: Any) -> tuple[FaultsSection, Table]:
    """The ``[faults]`` section read and checked (with command-line faults merged in)."""
    table = scenario.table("faults")
    section = load_dataclass(FaultsSection, table)
    for key in ("new_goal", "assert_fact"):
        _timed(section, table, key)  # checked now, not when the time comes
    return section, table


def parse_cli_fault(text: str) -> tuple[str, Any]:
    """``door_closed``, ``door_closed=doorc``, ``odometry_drift=8``, ``new_goal=Delivered(letter2)@15``."""
    name, _, value = text.partition("=")
    name = name.strip().replace("-", "_")
    if name not in FAULTS:
        raise ValueError(f"unknown fault '{name}' (known: {', '.join(FAULTS)})")
    if not value:
        return name, True
    try:
        return name, float(value)
    except ValueError:
        return name, value.strip()


def goal_doors(scenario: Any) -> list[str]:
    """The doors of the rooms the mission's goal is about (``Delivered(l)`` → l's destination)."""
    delib = scenario.section("deliberation") or {}
    if "domain" not in delib or "problem" not in delib:
        return []
    problem = read_problem(scenario.folder / delib["domain"], scenario.folder / delib["problem"])
    init = initial_atoms(problem)
    goals = delib.get("goal") or [str(Atom.from_pddl(g)) for g in goal_atoms(problem)]
    if isinstance(goals, str):
        goals = [goals]
    rooms = {str(o) for o in problem.all_objects if str(o.type) == "room"}
    wanted: list[str] = []
    for text in goals:
        for arg in Atom.parse(text).args:
            if arg in rooms:
                wanted.append(arg)
            wanted += [a.args[1] for a in init if a.predicate == "Destination" and a.args[0] == arg]
    return [a.args[0] for r in wanted for a in init if a.predicate == "DoorOf" and a.args[1] == r]


def edit_world(scenario: Any, arena: Any, noise: Any) -> tuple[Any, Any]:
    """Apply the faults that change the arena or the robot before the world is built."""
    data, table = faults_of(scenario)
    for key in ("door_closed", "door_blocked"):
        value = getattr(data, key)
        if value is False:
            continue
        names = goal_doors(scenario) if value is True else [str(v) for v in _listed(value)]
        known = {d.name for d in arena.doors}
        if not names or any(n not in known for n in names):
            raise table.error(
                key, f"{key}: no such door {value!r} (doors: {', '.join(sorted(known))})"
            )
        doors, obstacles = [], list(arena.obstacles)
        for door in arena.doors:
            if door.name in names and key == "door_closed":
                door = replace(door, closed=True)
            elif door.name in names:
                x, y = door.center_world
                obstacles.append(Obstacle((x, y), BOX_RADIUS_M, f"box-in-{door.name}"))
            doors.append(door)
        arena = replace(arena, doors=tuple(doors), obstacles=tuple(obstacles))
    if data.odometry_drift is not False:
        factor = DEFAULT_DRIFT if data.odometry_drift is True else data.odometry_drift
        if factor < 0:
            raise table.error("odometry_drift", "odometry_drift must be a factor >= 0")
        noise = replace(
            noise,
            odom_dist_frac=noise.odom_dist_frac * factor,
            odom_turn_rad_per_m=noise.odom_turn_rad_per_m * factor,
            odom_turn_frac=noise.odom_turn_frac * factor,
        )
    return arena, noise


def _listed(value: Any) -> list[Any]:
    """A door name, a list of them, or ``"doorb,doorc"`` from the command line."""
    if isinstance(value, list):
        return value
    return [v.strip() for v in str(value).split(",") if v.strip()]


def _timed(section: FaultsSection, table: Table, key: str) -> tuple[float, Atom] | None:
    """``"ATOM@SECONDS"`` or ``{ at = S, goal|fact = "ATOM" }``, checked."""
    value = getattr(section, key)
    field_name = "goal" if key == "new_goal" else "fact"
    if value is False:
        return None
    at: Any
    what: Any
    if isinstance(value, str) and "@" in value:
        what, _, at = value.rpartition("@")
    elif isinstance(value, dict) and field_name in value:
        what, at = value[field_name], value.get("at", 0.0)
    else:
        raise table.error(
            key, f'{key} must be "ATOM@SECONDS" or {{ at = S, {field_name} = "ATOM" }}'
        )
    try:
        seconds = float(at)
    except (TypeError, ValueError):
        raise table.error(key, f"{key}: {at!r} is not a time in seconds") from None
    if not math.isfinite(seconds) or seconds < 0:
        raise table.error(key, f"{key}: the time must be >= 0 s")
    try:
        atom = Atom.parse(str(what).strip())
    except AtomError as exc:
        raise table.error(key, f"{key}: {exc}") from None
    return seconds, atom


class TimedFaults:
    """A hook: at the given simulated times, add a goal or assert a fact from outside
    (through the deliberation hook; without deliberation there is nobody to tell)."""

    def __init__(
        self,
        new_goal: tuple[float, Atom] | None,
        fact: tuple[float, Atom] | None,
        deliberation: Deliberation | None,
    ) -> None:
        self.new_goal = new_goal
        self.fact = fact
        self.deliberation = deliberation

    def on_start(self, state: Any) -> None:
        # the run must not stop at the goal before the last timed event has happened
        times = [event[0] for event in (self.new_goal, self.fact) if event is not None]
        if self.deliberation is not None:
            self.deliberation.hold_stop_until_s = max(times, default=0.0)

    def on_tick(self, tick: int, time_s: float, state: Any) -> None:
        delib = self.deliberation
        if delib is None:
            return
        if self.new_goal is not None and time_s >= self.new_goal[0]:
            goal = self.new_goal[1]
            self.new_goal = None
            delib.executor.add_goal(goal, time_s)
        if self.fact is not None and time_s >= self.fact[0]:
            fact = self.fact[1]
            self.fact = None
            delib.assert_external(fact, time_s, Source.external("fault"))


def hooks_from_scenario(scenario: Any, loop: Any) -> list[Any]:
    """The ``[faults]`` hooks: timed goals and facts, told to the run's deliberation."""
    section, table = faults_of(scenario)
    new_goal = _timed(section, table, "new_goal")
    fact = _timed(section, table, "assert_fact")
    if not (new_goal or fact):
        return []
    deliberation = next((h for h in loop.hooks if isinstance(h, Deliberation)), None)
    return [TimedFaults(new_goal, fact, deliberation)]
