"""The behavior inventory of the paper's Example 1 (Table 1), reused by the office missions.

HLBs: CloseToDoor, InCorridor, TimeOut. LLBs: TurnToDoor, GoThruDoor, FollowRightWall,
FollowLeftWall, AvoidColl, Wander. Targets are (RobotDirection, RobotVelocity): a
direction in rad relative to the heading (positive = left) and a speed in m/s. Percepts
come from :class:`ddp.domains.office.percepts.OfficePerception`.
"""

from __future__ import annotations

from ddp.domains.office.percepts import OfficePercepts as P
from ddp.runtime.behavior import Behavior, HighLevelBehavior, LowLevelBehavior

MEDIUM_SPEED = 0.3
WALL_SPEED = 0.35
A = dict[str, float]


def _clip(x: float, lim: float) -> float:
    return lim if x > lim else -lim if x < -lim else x


def _clearly(a: float) -> float:
    """0 up to an activation of one half, then rising to 1: a clearly active behavior."""
    return 2.0 * a - 1.0 if a > 0.5 else 0.0


# How hard a clearly active TimeOut switches off the door approach and the wall following
# (1/s): well above any operator's influence (at most 5 in the office matrix), so that an
# operator biasing a behavior cannot keep it pushing the robot where it is stuck.
K_TIMEOUT = 30.0


# -- HLBs ----------------------------------------------------------------------------------
class CloseToDoor(HighLevelBehavior):
    """Evidence for a door wide enough to pass, near the robot."""

    reads = ("TimeOut",)
    k_on = 5.0
    k_off = 3.0

    def on_force(self, p: P, a: A) -> float:
        return self.k_on * p.door_near * (1.0 - a["TimeOut"])

    def off_force(self, p: P, a: A) -> float:
        return self.k_off * ((1.0 - p.door_near) if not p.door_known else 0.0) + (
            self.k_off * (p.door_passed + 2.0 * a["TimeOut"])
        )


class InCorridor(HighLevelBehavior):
    """Active while the robot moves in a corridor (narrow free space, open ahead)."""

    reads = ("CloseToDoor",)
    k_on = 3.0
    k_off = 2.0
    k_door = 4.0

    def on_force(self, p: P, a: A) -> float:
        return self.k_on * p.corridor * (1.0 - a["CloseToDoor"])

    def off_force(self, p: P, a: A) -> float:
        return self.k_off * (1.0 - p.corridor) + self.k_door * a["CloseToDoor"]


class TimeOut(HighLevelBehavior):
    """Rises when the robot makes no progress: pressed into a corner, blocked in a door,
    or circling (the percept ``stuck``, from the odometry's progress over a window). When
    clearly active it ends the door approach (CloseToDoor, TurnToDoor, GoThruDoor) and
    the wall following, and AvoidColl backs the robot out, turning away."""

    initial = 0.02
    k_on = 2.0
    k_off = 1.0

    def on_force(self, p: P, a: A) -> float:
        return self.k_on * p.stuck

    def off_force(self, p: P, a: A) -> float:
        return self.k_off * (1.0 - p.stuck)


# -- LLBs ----------------------------------------------------------------------------------
class TurnToDoor(LowLevelBehavior):
    """Depends on CloseToDoor; active when the robot is on a level with the door: turn to it."""

    reads = ("CloseToDoor", "GoThruDoor", "TimeOut")
    k_on = 6.0
    k_off = 6.0

    def on_force(self, p: P, a: A) -> float:
        if not (p.door_known and p.door_abeam):
            return 0.0
        # only a clearly active CloseToDoor (above one half) lets TurnToDoor in
        close = max(0.0, 2.0 * a["CloseToDoor"] - 1.0)
        free = 1.0 - _clearly(a["TimeOut"])
        return self.k_on * close * free * (0.0 if p.door_aligned else 1.0)

    def off_force(self, p: P, a: A) -> float:
        return self.k_off * (
            a["GoThruDoor"] + (1.0 - a["CloseToDoor"]) + a["TimeOut"]
        ) + K_TIMEOUT * _clearly(a["TimeOut"])

    def target(self, p: P, a: A) -> tuple[float, float]:
        if not p.door_known:
            return (0.0, 0.0)
        direction = _clip(p.door_aim, 1.5)
        return (direction, 0.08 if abs(direction) < 0.3 else 0.0)


class GoThruDoor(LowLevelBehavior):
    """Activated after TurnToDoor succeeded (aligned with the door); drives through it."""

    reads = ("TurnToDoor", "CloseToDoor", "TimeOut")
    k_on = 4.0
    k_off = 1.5

    def on_force(self, p: P, a: A) -> float:
        if not p.door_known:
            return 0.0
        self_hold = a[self.name] * a["CloseToDoor"]
        start = a["TurnToDoor"] if p.door_aligned else 0.0
        return self.k_on * max(start, self_hold) * (1.0 - _clearly(a["TimeOut"]))

    def off_force(self, p: P, a: A) -> float:
        return self.k_off * (p.door_passed + 3.0 * a["TimeOut"]) + K_TIMEOUT * _clearly(
            a["TimeOut"]
        )

    def target(self, p: P, a: A) -> tuple[float, float]:
        if not p.door_known:
            return (0.0, 0.25)
        return (_clip(p.door_aim, 0.8), 0.25)


class _FollowWall(LowLevelBehavior):
    """Keeps the side at ``wall_ref_m`` from a wall seen by both side sensors of one side."""

    side = 1.0  # +1 left, -1 right
    k_on = 2.5
    k_off = 4.0
    k_inhibit = 6.0
    wall_ref_m = 0.4
    other = ""

    def _seen_free(self, p: P) -> tuple[float, float]:
        return (p.left_seen, p.left_free) if self.side > 0 else (p.right_seen, p.right_free)

    def on_force(self, p: P, a: A) -> float:
        seen, _ = self._seen_free(p)
        return (
            self.k_on
            * seen
            * (1.0 - a["TurnToDoor"])
            * (1.0 - a["GoThruDoor"])
            * (1.0 - a[self.other])
            * (1.0 - _clearly(a["TimeOut"]))
        )

    def off_force(self, p: P, a: A) -> float:
        _, free = self._seen_free(p)
        return (
            self.k_off * free
            + self.k_inhibit * (a["TurnToDoor"] + a["GoThruDoor"] + a[self.other])
            + K_TIMEOUT * _clearly(a["TimeOut"])
        )

    def target(self, p: P, a: A) -> tuple[float, float]:
        front, rear = (p.lf, p.lr) if self.side > 0 else (p.rf, p.rr)
        see = p.ir_range - 0.03
        if front < see and rear < see and abs(front - rear) < 0.2:
            dist = 0.5 * (front + rear)
            turn = 1.5 * (dist - self.wall_ref_m) + 1.2 * _clip((front - rear) / 0.34, 0.5)
        elif rear < see:
            turn = 1.5 * (rear - self.wall_ref_m)
        elif front < see:
            turn = 1.5 * (front - self.wall_ref_m)
        else:
            turn = 0.0  # across a door or gap: keep the heading
        return (self.side * _clip(turn, 0.8), WALL_SPEED)


class FollowLeftWall(_FollowWall):
    reads = ("TurnToDoor", "GoThruDoor", "FollowRightWall", "TimeOut")
    side = 1.0
    other = "FollowRightWall"


class FollowRightWall(_FollowWall):
    reads = ("TurnToDoor", "GoThruDoor", "FollowLeftWall", "TimeOut")
    side = -1.0
    other = "FollowLeftWall"
    k_on = 2.0


class AvoidColl(LowLevelBehavior):
    """Active when there is an obstacle in front of the robot: steer away, slow down; with
    TimeOut clearly active, get out of where the robot is stuck: turn to the direction
    where a swath as wide as the robot is free the longest (``open_dir``), backing off
    while something is right ahead (it may keep the robot from turning), then drive
    there."""

    reads = ("TimeOut",)
    k_on = 8.0
    k_off = 3.0
    k_escape = 6.0
    escape_speed = -0.12

    def on_force(self, p: P, a: A) -> float:
        return self.k_on * (1.0 if p.danger else 0.0) + self.k_escape * _clearly(a["TimeOut"])

    def off_force(self, p: P, a: A) -> float:
        if _clearly(a["TimeOut"]):
            return 0.0
        return self.k_off * (0.0 if p.danger_recent else 1.0)

    def target(self, p: P, a: A) -> tuple[float, float]:
        if _clearly(a["TimeOut"]):
            if p.bump_front:
                return (p.open_dir, self.escape_speed)
            if abs(p.open_dir) < 0.35 and p.open_free_m > 0.3:
                return (p.open_dir, 0.2)
            close = p.front_m < 0.25 and not p.bump_back
            return (p.open_dir, self.escape_speed / 2 if close else 0.0)
        if p.bump_front:
            return (p.avoid_dir, -0.08)
        speed = 0.25 * min(1.0, max(0.0, (p.front_m - 0.12) / 0.4))
        return (p.avoid_dir, speed)


class Wander(LowLevelBehavior):
    """Active when no other LLB is: eqs. 6-9 of the paper."""

    reads = ("CloseToDoor", "FollowRightWall", "FollowLeftWall", "AvoidColl")
    k1 = 4.0
    k2 = 4.0
    k3 = 3.0
    k4 = 4.0
    k5 = 4.0

    def on_force(self, p: P, a: A) -> float:  # eq. 6
        return (
            self.k1
            * (1.0 - a["CloseToDoor"])
            * (1.0 - a["FollowRightWall"])
            * (1.0 - a["FollowLeftWall"])
            * (1.0 - a["AvoidColl"])
        )

    def off_force(self, p: P, a: A) -> float:  # eq. 7
        return (
            self.k2 * a["AvoidColl"]
            + self.k3 * a["CloseToDoor"]
            + self.k4 * a["FollowRightWall"]
            + self.k5 * a["FollowLeftWall"]
        )

    def target(self, p: P, a: A) -> tuple[float, float]:  # eqs. 8-10
        return (p.random_direction, MEDIUM_SPEED)


INVENTORY: tuple[type[Behavior], ...] = (
    InCorridor,
    CloseToDoor,
    TimeOut,
    TurnToDoor,
    GoThruDoor,
    FollowRightWall,
    FollowLeftWall,
    AvoidColl,
    Wander,
)


def office_behaviors(**params: dict[str, float]) -> list[Behavior]:
    """The nine Example 1 behaviors in a fixed order; ``params`` maps a name to overrides."""
    return [cls(**params.get(cls.__name__, {})) for cls in INVENTORY]
