"""Office robots in a team: a robot about to go through a door claims it, the others yield.

Team variables each robot exports (paper Sec. 2; written only by it, read by the others
after the link's delay, or not at all when a message is lost):

- ``DoorClaim``: 1 while the robot is about to pass or passing a door (TurnToDoor or
  GoThruDoor clearly active within ``claim_m`` of a door of the floor plan, or standing
  in a doorway), else 0;
- ``DoorX``, ``DoorY``: that door's centre (world frame, m; 0 without a claim).

A robot reads the others' claims through one percept, ``door_busy``: 1 while another
robot claims a door within ``yield_m`` of its own pose estimate, unless it claims the same
door itself and ranks first (the earlier robot in ``[[robots]]``: two claims at the same
tick cannot both wait). The HLB :class:`Yield` follows ``door_busy`` and, while active,
switches off the behaviors that drive (the door approach, wall following, wandering) and
TimeOut (waiting is not being stuck); the LLB :class:`WaitAtDoor` follows it with a stop
target, which outweighs what an operator's stimulation leaves of the others in the
mixer, and AvoidColl still keeps the robot clear of whatever comes. The wait shows in the activations as
``Yield``, like TimeOut's. A robot whose errand is done yields too, and :class:`ClearDoor`
takes it straight on, slowly, until it is 2 m from every door, then it stands (it would
otherwise stop in the doorway it has just passed).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from types import MappingProxyType
from typing import Any

from ddp.domains.office.behaviors import INVENTORY, AvoidColl, CloseToDoor, InCorridor
from ddp.domains.office.errand import deliveries
from ddp.domains.office.percepts import OfficePerception, OfficePercepts
from ddp.executive.domain import TeamSystem
from ddp.executive.localization import Setting
from ddp.runtime.behavior import Behavior, HighLevelBehavior, LowLevelBehavior

EXPORTS = ("DoorClaim", "DoorX", "DoorY")
K_YIELD = 30.0  # 1/s: well above any operator's influence, like TimeOut's


class TeamPercepts(OfficePercepts):
    """The office percepts, ``door_busy`` (another robot claims a door near this one),
    ``done`` (the robot's errand is over) and ``door_near_m`` (to the nearest door of the
    floor plan, by the pose estimate)."""

    __slots__ = ("door_busy", "done", "door_near_m")


class TeamPerception(OfficePerception):
    """The office sensor filters, and ``door_busy`` from the team variables (set by
    :class:`DoorCourtesy` before each engine step). While the robot yields it is not
    stuck: its progress windows start again when the wait ends."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        p = TeamPercepts()
        for name in OfficePercepts.__slots__:
            setattr(p, name, getattr(self.p, name))
        p.door_busy = p.done = 0.0
        p.door_near_m = math.inf
        self.p = p
        self.door_busy = 0.0
        self.done = 0.0
        self.door_near_m = math.inf
        self._waited = 0

    def update(self, r: Any) -> OfficePercepts:
        p = super().update(r)
        p.door_busy = self.door_busy  # type: ignore[attr-defined]
        p.done = self.done  # type: ignore[attr-defined]
        p.door_near_m = self.door_near_m  # type: ignore[attr-defined]
        if self.door_busy:
            self._waited = round(self.params.stuck_window_s / self.dt_s)
        if self._waited:
            self._waited -= 1
            p.stuck = 0.0
        return p


class Yield(HighLevelBehavior):
    """Active while another robot claims a door near this one (wait until it is free),
    and once the robot's errand is over (it leaves the way to the others)."""

    timescale = 1.0  # as fast as an LLB: stop before the door, not in it
    k_on = 8.0
    k_off = 3.0

    def on_force(self, p: Any, a: Mapping[str, float]) -> float:
        return self.k_on * max(p.door_busy, p.done)

    def off_force(self, p: Any, a: Mapping[str, float]) -> float:
        return self.k_off * (1.0 - max(p.door_busy, p.done))


class WaitAtDoor(LowLevelBehavior):
    """Follows Yield: stand still. The mixer normalizes by the activations (eq. 5), so
    switching the driving behaviors off is not enough while an operator stimulates one of
    them (FollowLeftWall at 0.1 alone still drives at full speed): this LLB's stop target
    outweighs what is left of them."""

    reads = ("Yield",)
    k_on = 8.0
    k_off = 4.0

    def on_force(self, p: Any, a: Mapping[str, float]) -> float:
        return self.k_on * a["Yield"] * (1.0 - p.done)

    def off_force(self, p: Any, a: Mapping[str, float]) -> float:
        return self.k_off * (1.0 - a["Yield"] + p.done)

    def target(self, p: Any, a: Mapping[str, float]) -> tuple[float, float]:
        return (0.0, 0.0)


class ClearDoor(LowLevelBehavior):
    """Once the errand is over: straight on, slowly, until ``clear_m`` from every door
    (the robot delivers right after passing a door, and would stand in it), then stop."""

    k_on = 8.0
    k_off = 4.0
    clear_m = 2.0
    speed = 0.2

    def on_force(self, p: Any, a: Mapping[str, float]) -> float:
        return self.k_on * p.done

    def off_force(self, p: Any, a: Mapping[str, float]) -> float:
        return self.k_off * (1.0 - p.done)

    def target(self, p: Any, a: Mapping[str, float]) -> tuple[float, float]:
        return (0.0, self.speed if p.door_near_m < self.clear_m else 0.0)


def yielding(cls: type[Behavior]) -> type[Behavior]:
    """``cls`` switched off while Yield is active (its name stays, so the influence
    matrix and the chronicles still name it): inhibited by Yield, its on-force times
    ``1 - Yield``, its off-force plus ``K_YIELD * Yield`` (``Behavior.inhibited_by``)."""
    return type(
        cls.__name__,
        (cls,),
        {
            "inhibited_by": (*cls.inhibited_by, ("Yield", K_YIELD)),
            "__doc__": f"{cls.__doc__ or cls.__name__} Yields (see ddp.domains.office.team).",
        },
    )


NOT_YIELDING = (InCorridor, CloseToDoor, AvoidColl)  # perception and safety go on


def team_behaviors(**params: dict[str, float]) -> list[Behavior]:
    """The office inventory with Yield, WaitAtDoor and ClearDoor; ``params`` maps a name
    to overrides."""
    classes = [c if c in NOT_YIELDING else yielding(c) for c in INVENTORY]
    return [c(**params.get(c.__name__, {})) for c in (*classes, Yield, WaitAtDoor, ClearDoor)]


class DoorCourtesy:
    """One robot's side of the door claims (a :class:`ddp.runtime.team_loop.TeamMember`)."""

    claim_m = 1.5  # a door this near, with the door approach active: claimed
    doorway_m = 0.6  # this near a door's centre: in the doorway, claimed
    yield_m = 2.6  # another robot's claimed door this near: wait

    def __init__(
        self, setting: Setting, perception: TeamPerception, name: str, robots: Sequence[str]
    ) -> None:
        self.doors = [d.center_world for d in setting.floor_plan.doors]
        self.perception = perception
        self.name = name
        self.rank = list(robots).index(name)
        # the others' received names and ranks: (DoorClaim, DoorX, DoorY, rank)
        self._others = [
            (f"{r}_DoorClaim", f"{r}_DoorX", f"{r}_DoorY", k)
            for k, r in enumerate(robots)
            if r != name
        ]
        self._none = MappingProxyType({"DoorClaim": 0.0, "DoorX": 0.0, "DoorY": 0.0})  # shared
        self.claim: tuple[float, float] | None = None
        self._index: tuple[int, int, int] | None = None
        # where the doors were last looked up, and the nearest one's distance
        self._near = (0.0, 0.0, 0.0)

    def _pose(self, state: Any) -> tuple[float, float]:
        est = state.pose_estimate
        if est is not None:
            return float(est[0]), float(est[1])
        odom = state.odometry_pose
        return odom.x, odom.y

    def exports(self, state: Any) -> Mapping[str, float]:
        if self._index is None:
            names = state.engine.behavior_names
            self._index = (
                names.index("Yield"),
                names.index("TurnToDoor"),
                names.index("GoThruDoor"),
            )
        x, y = self._pose(state)
        self.claim = None
        found = self._door_within_reach(x, y)
        if found is not None:  # else no claim, whatever is active
            near, dist = found
            yield_, turn, go = self._index
            act = state.engine.activations
            if act[yield_] < 0.5 and (
                dist < self.doorway_m or (dist < self.claim_m and max(act[turn], act[go]) > 0.5)
            ):
                self.claim = near
        if self.claim is None:
            return self._none
        return {"DoorClaim": 1.0, "DoorX": self.claim[0], "DoorY": self.claim[1]}

    def _door_within_reach(self, x: float, y: float) -> tuple[tuple[float, float], float] | None:
        """The door nearest (x, y) and its distance if that is less than ``claim_m`` or
        ``doorway_m`` (a door it may claim), else None. The doors are looked up only
        when they may be that near: the distance at the last look-up minus how far the
        robot has moved since is a lower bound."""
        reach = max(self.claim_m, self.doorway_m)
        x0, y0, dist = self._near
        if dist - math.hypot(x - x0, y - y0) > reach + 1e-9 or not self.doors:
            return None
        near = min(self.doors, key=lambda c: (c[0] - x) ** 2 + (c[1] - y) ** 2)
        dist = math.hypot(near[0] - x, near[1] - y)
        self._near = (x, y, dist)
        return (near, dist) if dist < reach else None

    def clear(self, state: Any) -> bool:
        """Done, the robot may stand still once it is out of every doorway (it stopped
        right after passing a door, into the room it delivered to)."""
        x, y = self._pose(state)
        return all(math.hypot(cx - x, cy - y) >= ClearDoor.clear_m for cx, cy in self.doors)

    def receive(self, values: Mapping[str, float], state: Any) -> None:
        perception = self.perception
        perception.done = 1.0 if state.stop_reason is not None else 0.0
        if perception.done:
            x, y = self._pose(state)
            perception.door_near_m = min(
                (math.hypot(cx - x, cy - y) for cx, cy in self.doors), default=math.inf
            )
        busy = 0.0
        for claim, kx, ky, rank in self._others:
            if values[claim] < 0.5:
                continue
            x, y = self._pose(state)
            dx, dy = values[kx], values[ky]
            if math.hypot(dx - x, dy - y) >= self.yield_m:
                continue
            mine = self.claim
            same = mine is not None and math.hypot(mine[0] - dx, mine[1] - dy) < 0.1
            if same and self.rank < rank:
                continue  # the same door at once: the first robot goes
            busy = 1.0
            break
        self.perception.door_busy = busy


def member(setting: Setting, perception: Any, name: str, robots: Sequence[str]) -> DoorCourtesy:
    """``name``'s side of the door claims among ``robots`` (in rank order)."""
    if not isinstance(perception, TeamPerception):
        raise TypeError("office robots in a team need TeamPerception (door_busy)")
    return DoorCourtesy(setting, perception, name, robots)


def check_errands(robots: Sequence[tuple[str, Any]]) -> None:
    """Each letter goes to one robot: a letter in two robots' errands is an error at
    the second (each would carry it, and both would claim its delivery)."""
    owner: dict[str, str] = {}
    for name, scenario in robots:
        if scenario.section("errand") is None:
            continue
        table = scenario.table("errand")
        for d in deliveries(table):
            if d.letter in owner:
                raise table.error(
                    "deliver",
                    f"letter '{d.letter}' is in the errands of {owner[d.letter]} and {name}: "
                    "each letter goes to one robot",
                )
            owner[d.letter] = name


TEAM = TeamSystem(
    exports=EXPORTS,
    behaviors=team_behaviors,
    perception=TeamPerception,
    member=member,
    check=check_errands,
)
