"""The office's localization, a belief source: ``At(door)`` and ``InCorridor`` from the
robot's pose estimate.

The pose is the robot's estimate (Monte Carlo localization on the laser, or dead
reckoning; never ground truth). The robot is at a door when
it comes within ``enter_radius_m`` of the door's centre and stops being there beyond
``exit_radius_m`` (hysteresis, so that noise at the border does not make the fact
flicker). When the estimate comes back well inside the corridor, ``InCorridor`` is
asserted (see :mod:`ddp.domains.office.corridor`). Doors are plain data from the floor
plan, never the simulator's state; :class:`OfficeLocalization` is the office domain's
:class:`ddp.executive.localization.Localization`.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any, NamedTuple

import numpy as np

from ddp.beliefbase.atoms import Atom
from ddp.beliefbase.records import Source
from ddp.domains.office.corridor import RegionLocalizer, Segment
from ddp.domains.office.mcl import MonteCarloLocalizer
from ddp.executive.localization import BeliefChange, ChangeKind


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


def door_source(door: str, distance_m: float, pose_world: Sequence[float]) -> Source:
    """Where ``At(door)`` came from: the door, how far the estimate was, the estimate."""
    detail = {
        "door": door,
        "distance_m": round(distance_m, 4),
        "pose": [round(v, 4) for v in pose_world],
    }
    return Source("localization", detail)


SLACK_TOLERANCE_M = 1e-9  # far above the rounding of a distance of a few metres


class Change(NamedTuple):
    """One door change: the robot came to a door (assert) or left it (retract)."""

    kind: ChangeKind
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
        # nothing can change while the pose stays within _slack_m of _anchor (no door
        # distance can cross a radius by more than the pose moved): most ticks cost one
        # hypot instead of the distances to every door
        self._anchor: tuple[float, float] | None = None
        self._slack_m = 0.0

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
        x, y = pose_world[0], pose_world[1]
        anchor = self._anchor
        if anchor is not None and math.hypot(x - anchor[0], y - anchor[1]) < self._slack_m:
            return []
        distances = np.hypot(self._xy[:, 0] - x, self._xy[:, 1] - y)
        nearest = int(np.argmin(distances))
        changes: list[Change] = []
        current = self.current
        if current is not None and distances[current] > self.exit_radius_m:
            changes.append(self._change(ChangeKind.RETRACT, current, distances))
            self.current = current = None
        if distances[nearest] <= self.enter_radius_m and nearest != current:
            if current is not None:
                changes.append(self._change(ChangeKind.RETRACT, current, distances))
            changes.append(self._change(ChangeKind.ASSERT, nearest, distances))
            self.current = nearest
        self._anchor, self._slack_m = (x, y), self._slack(distances)
        return changes

    def slack_from(self, x: float, y: float) -> float:
        """How far the pose may move from (x, y) before an update could change anything."""
        if not self.doors:
            return math.inf
        if self._anchor is None:
            return -math.inf
        return self._slack_m - math.hypot(x - self._anchor[0], y - self._anchor[1])

    def _slack(self, distances: np.ndarray) -> float:
        """How far the pose may move before a decision could differ: the current door
        must stay within the exit radius, every other door outside the enter radius."""
        others = distances.tolist()
        slack = math.inf
        if self.current is not None:
            slack = self.exit_radius_m - others.pop(self.current)
        if others:
            slack = min(slack, min(others) - self.enter_radius_m)
        return slack - SLACK_TOLERANCE_M

    def _change(self, kind: ChangeKind, index: int, distances: np.ndarray) -> Change:
        door = self.doors[index]
        return Change(kind, Atom("At", (door.name,)), door.name, float(distances[index]))


class OfficeLocalization:
    """Doors and the corridor as beliefs: ``At(door)`` (mirrored to the recognizer, so
    that ``holds At(?d) at t4`` can bind), ``InCorridor`` on re-entering the corridor,
    and ``DoorOf(door, room)`` from the floor plan.

    The pose comes from ``mcl`` (Monte Carlo localization on the laser against the floor
    plan) when given, else from the odometry (dead reckoning).
    """

    mirrored = frozenset({"At"})

    def __init__(
        self,
        doors: Iterable[Door],
        at_door_m: tuple[float, float] = (0.6, 0.9),
        corridor: Sequence[tuple[float, float]] | None = None,
        corridor_margin_m: float | None = 0.3,
        mcl: MonteCarloLocalizer | None = None,
        rooms: Sequence[tuple[str, Sequence[tuple[float, float]]]] = (),
        room_margin_m: float = 0.5,
        room_doors: Mapping[str, Sequence[Segment]] | None = None,
    ) -> None:
        self.doors = DoorLocalizer(doors, *at_door_m)
        self.corridor = (
            RegionLocalizer(corridor, corridor_margin_m)
            if corridor is not None and corridor_margin_m is not None
            else None
        )
        self.mcl = mcl
        # rooms the estimate is well inside of: InRoom(room) (where the robot really is,
        # e.g. in a room it entered by mistake); only given with a corrected estimate
        # past the room's doors by ``room_margin_m`` (given ``room_doors``: name -> jambs)
        doors_of = room_doors or {}
        self.rooms = [
            (name, RegionLocalizer(poly, room_margin_m, doors_of.get(name))) for name, poly in rooms
        ]
        self.pose_estimate: tuple[float, float, float] | None = None
        # none of the door and region tests can change while the estimate stays within
        # _slack_m of _anchor (the least slack of any of them, see slack_from)
        self._anchor: tuple[float, float] | None = None
        self._slack_m = 0.0

    def static_facts(self) -> list[Atom]:
        return self.doors.door_facts()

    def update(self, odometry_pose: Sequence[float], readings: Any = None) -> list[BeliefChange]:
        if self.mcl is not None:
            fresh = readings is not None and readings.laser_fresh
            pose_world = self.mcl.update(odometry_pose, readings.laser_m if fresh else None)
        else:
            pose_world = tuple(float(v) for v in odometry_pose[:3])
        self.pose_estimate = pose_world
        x, y = float(pose_world[0]), float(pose_world[1])
        anchor = self._anchor
        if anchor is not None and math.hypot(x - anchor[0], y - anchor[1]) < self._slack_m:
            return []
        out: list[BeliefChange] = []
        for change in self.doors.update(pose_world):
            if change.kind == ChangeKind.ASSERT:
                source = door_source(change.door, change.distance_m, pose_world)
                out.append(BeliefChange(ChangeKind.ASSERT, change.atom, source))
            else:
                reason = f"localization: {change.distance_m:.2f} m from door {change.door}"
                out.append(BeliefChange(ChangeKind.RETRACT, change.atom, reason=reason))
        if self.corridor is not None and self.corridor.update(pose_world):
            where = {"region": "corridor", "pose": [round(float(v), 4) for v in pose_world]}
            source = Source("localization", where)
            out.append(BeliefChange(ChangeKind.ASSERT, Atom("InCorridor"), source))
        for name, region in self.rooms:
            if region.update(pose_world):
                where = {"region": name, "pose": [round(float(v), 4) for v in pose_world]}
                source = Source("localization", where)
                out.append(BeliefChange(ChangeKind.ASSERT, Atom("InRoom", (name,)), source))
        watched = [self.doors, *(region for _, region in self.rooms)]
        if self.corridor is not None:
            watched.append(self.corridor)
        self._anchor = (x, y)
        self._slack_m = min(w.slack_from(x, y) for w in watched)
        return out
