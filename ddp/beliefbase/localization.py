"""Localization as a belief source: ``At(door)`` from the robot's pose estimate.

The pose is the dead-reckoning estimate (never ground truth). The robot is at a door when
it comes within ``enter_radius_m`` of the door's centre and stops being there beyond
``exit_radius_m`` (hysteresis, so that noise at the border does not make the fact
flicker). Doors are plain data, so this module needs nothing from the simulator.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np

from ddp.beliefbase.atoms import Atom
from ddp.beliefbase.records import Event, Source

if TYPE_CHECKING:
    from ddp.beliefbase.base import BeliefBase


@dataclass(frozen=True)
class Door:
    """A door: its name, the room it leads to, its centre in world coordinates (m)."""

    name: str
    room: str
    x: float
    y: float

    @classmethod
    def from_arena(cls, door: Any) -> Door:
        """From any object with ``name``, ``room`` and ``center_world`` (e.g. the arena's doors)."""
        x, y = door.center_world[:2]
        return cls(str(door.name), str(door.room), float(x), float(y))


class Change(NamedTuple):
    """One localization change: ``kind`` is ``assert`` or ``retract``."""

    kind: str
    atom: Atom
    door: str
    distance_m: float


class DoorLocalizer:
    """Which door, if any, the robot is at; ``update`` reports the changes."""

    def __init__(
        self, doors: Iterable[Door], enter_radius_m: float = 0.6, exit_radius_m: float = 0.9
    ) -> None:
        if not 0 < enter_radius_m <= exit_radius_m:
            raise ValueError("need 0 < enter_radius_m <= exit_radius_m")
        self.doors = list(doors)
        self.enter_radius_m = enter_radius_m
        self.exit_radius_m = exit_radius_m
        self._xy = np.array([[d.x, d.y] for d in self.doors], dtype=float).reshape(-1, 2)
        self.current: int | None = None

    @property
    def door(self) -> Door | None:
        return self.doors[self.current] if self.current is not None else None

    def door_facts(self) -> list[Atom]:
        """``DoorOf(door, room)`` for every door (static facts for the belief base)."""
        return [Atom("DoorOf", (d.name, d.room)) for d in self.doors]

    def update(self, pose_world: Sequence[float]) -> list[Change]:
        """Feed a pose estimate (x, y[, theta]); the At(door) changes it causes."""
        if not self.doors:
            return []
        distances = np.hypot(self._xy[:, 0] - pose_world[0], self._xy[:, 1] - pose_world[1])
        nearest = int(np.argmin(distances))
        changes: list[Change] = []
        current = self.current
        if current is not None and distances[current] > self.exit_radius_m:
            changes.append(self._change("retract", current, distances))
            self.current = current = None
        if distances[nearest] <= self.enter_radius_m and nearest != current:
            if current is not None:
                changes.append(self._change("retract", current, distances))
            changes.append(self._change("assert", nearest, distances))
            self.current = nearest
        return changes

    def _change(self, kind: str, index: int, distances: np.ndarray) -> Change:
        door = self.doors[index]
        return Change(kind, Atom("At", (door.name,)), door.name, float(distances[index]))


class LocalizationHook:
    """A closed-loop hook: each tick, the odometry pose updates ``At(door)`` beliefs.

    The belief events go to ``on_events`` if given, else to the loop's ``state.emit``
    (``facts.jsonl``); they are also kept in ``events``. ``every`` ticks between updates.
    With ``seed_doors`` the ``DoorOf`` facts are asserted at the start.
    """

    def __init__(
        self,
        belief_base: BeliefBase,
        doors: Iterable[Door],
        enter_radius_m: float = 0.6,
        exit_radius_m: float = 0.9,
        every: int = 1,
        on_events: Callable[[list[Event]], None] | None = None,
        seed_doors: bool = False,
    ) -> None:
        self.belief_base = belief_base
        self.localizer = DoorLocalizer(doors, enter_radius_m, exit_radius_m)
        self.every = max(1, every)
        self.on_events = on_events
        self.seed_doors = seed_doors
        self.events: list[Event] = []
        self._state: Any = None

    def on_start(self, state: Any) -> None:
        self._state = state
        if self.seed_doors:
            facts = self.localizer.door_facts()
            self._publish(self.belief_base.seed(facts, 0.0, Source("domain", {"from": "arena"})))

    def on_tick(self, tick: int, time_s: float, state: Any) -> None:
        self._state = state
        if tick % self.every:
            return
        self.apply(self.localizer.update(state.odometry_pose), time_s, state.odometry_pose)

    def _publish(self, events: list[Event]) -> None:
        if not events:
            return
        self.events += events
        if self.on_events is not None:
            self.on_events(events)
        elif hasattr(self._state, "emit"):
            for event in events:
                self._state.emit(event.to_json())

    def apply(self, changes: list[Change], time_s: float, pose: Sequence[float]) -> list[Event]:
        """Turn localization changes into belief changes."""
        events: list[Event] = []
        for change in changes:
            if change.kind == "assert":
                source = Source.localization(change.door, change.distance_m, tuple(pose))
                events += self.belief_base.assert_external(change.atom, time_s, source)
            else:
                reason = f"localization: {change.distance_m:.2f} m from door {change.door}"
                events += self.belief_base.retract(change.atom, time_s, reason)
        self._publish(events)
        return events
