"""Sensor filters of the office behaviors: walls, obstacles, corridor, doors.

One :class:`OfficePerception` per robot turns each tick's readings into an
:class:`OfficePercepts` record. The laser is processed in a few numpy operations; the
door detector looks for an opening whose two jambs are 0.6-1.3 m apart (narrow gaps are
ignored) and tracks the nearest such door in the odometry frame, so that the behaviors
can still turn to it and pass it once the laser no longer sees it.
"""

from __future__ import annotations

import bisect
import math
from dataclasses import dataclass

import numpy as np

from ddp.runtime.filters import HeldFor, Latch, Progress, SeenWithin, Smooth
from ddp.sim.robot import RobotSpec
from ddp.sim.world import Readings, wrap_angle


@dataclass(frozen=True)
class OfficeParams:
    wall_see_m: float = 0.6  # an IR side range below this sees a wall
    wall_ref_m: float = 0.4  # wall-following distance (robot side to wall)
    wall_lost_s: float = 2.0  # both side sensors free this long: the wall has ended
    danger_ahead_m: float = 0.45  # obstacle this close in the swept path: avoid
    danger_half_width_m: float = 0.33
    repulse_m: float = 0.7
    repulse_gain: float = 0.6
    door_min_m: float = 0.6
    door_max_m: float = 1.3
    door_near_m: float = 1.8  # evidence for CloseToDoor within this distance
    door_abeam_m: float = 0.35  # "on a level with the door": centre this far ahead at most
    door_memory_s: float = 30.0
    door_behind_m: float = 0.8  # a door this far behind, not passed through, is forgotten
    door_refractory_s: float = 25.0  # a passed door is ignored this long
    door_passed_hold_s: float = 4.0  # 'just passed a door' lasts this long
    corridor_max_width_m: float = 2.8
    wander_tau_s: float = 1.0
    wander_sigma: float = 0.6
    stuck_window_s: float = 8.0  # no progress: moved less than stuck_m over this window
    stuck_m: float = 0.25
    pressed_window_s: float = 2.5  # pressed: blocked ahead and moved less than pressed_m
    pressed_m: float = 0.08
    pressed_turn_rad: float = (
        0.3  # ... and turned less than this (turning on the spot is not stuck)
    )
    circling_window_s: float = 40.0  # circling: a long path that got nowhere
    circling_m: float = 1.0
    circling_path_m: float = 5.0
    escape_hold_s: float = 6.0  # the escape direction is computed this long after stuck


def _slice(mask: np.ndarray) -> slice:
    """The contiguous index range where ``mask`` holds (beams are sorted by angle)."""
    idx = np.flatnonzero(mask)
    return slice(int(idx[0]), int(idx[-1]) + 1)


@dataclass
class TrackedDoor:
    cx: float  # centre, odometry frame
    cy: float
    nx: float  # unit normal pointing through the door (away from where it was seen)
    ny: float
    width_m: float
    last_seen_tick: int
    passed: bool = False


class OfficePercepts:
    """Percepts of one tick (attributes; updated in place by OfficePerception)."""

    __slots__ = (
        "tick",
        "lf",
        "lr",
        "rf",
        "rr",
        "left_wall",
        "left_free",
        "right_wall",
        "right_free",
        "left_seen",
        "right_seen",
        "danger",
        "danger_recent",
        "front_m",
        "avoid_dir",
        "open_dir",
        "open_free_m",
        "left_lat_m",
        "right_lat_m",
        "bump_front",
        "bump_back",
        "corridor",
        "door_known",
        "door_near",
        "door_bearing",
        "door_dist",
        "door_progress",
        "door_aim",
        "door_abeam",
        "door_aligned",
        "door_passed",
        "random_direction",
        "stuck",
        "ir_range",
    )

    def __init__(self) -> None:
        for name in self.__slots__:
            setattr(self, name, 0.0)


class OfficePerception:
    """Sensor filters for the office behaviors. Deterministic given the seed."""

    def __init__(
        self,
        spec: RobotSpec | None = None,
        params: OfficeParams | None = None,
        seed: int = 0,
        dt_s: float = 1.0 / 40.0,
    ) -> None:
        self.spec = spec or RobotSpec()
        self.params = params or OfficeParams()
        self.dt_s = dt_s
        self.rng = np.random.default_rng([seed, 7])
        ang = self.spec.laser_angles()
        self.cos = np.cos(ang)
        self.sin = np.sin(ang)
        self.angles = ang
        self.front = _slice(np.abs(ang) <= math.radians(80))
        self.left_side = _slice((ang >= math.radians(55)) & (ang <= math.radians(90)))
        self.right_side = _slice((ang <= -math.radians(55)) & (ang >= -math.radians(90)))
        self.ahead = _slice(np.abs(ang) <= math.radians(10))
        q = self.params
        front = np.zeros_like(ang)
        front[self.front] = 1.0
        self._rep_cos = self.cos * front * (q.repulse_gain / q.repulse_m)
        self._rep_sin = self.sin * front * (q.repulse_gain / q.repulse_m)
        self._normals = np.zeros(0)
        # escape directions: every 10 degrees across the laser's field, and for each the
        # beams' coordinates along and across it (for the free length of the robot's swath)
        phi = np.radians(np.arange(-90.0, 90.1, 10.0))
        self._escape_dirs = phi
        self._escape_cos = np.cos(phi)[:, None]
        self._escape_sin = np.sin(phi)[:, None]
        self._scan: tuple | None = None
        p = self.p = OfficePercepts()
        p.ir_range = self.spec.ir_range_m
        self.tick = 0
        self._left = Smooth(0.35, dt_s)
        self._right = Smooth(0.35, dt_s)
        self._left_free = HeldFor(self.params.wall_lost_s, dt_s)
        self._right_free = HeldFor(self.params.wall_lost_s, dt_s)
        self._danger = SeenWithin(0.3, dt_s)
        self._corridor = Smooth(0.5, dt_s)
        self._aligned = HeldFor(0.2, dt_s)
        self._abeam = Latch()
        self._progress = Progress(self.params.stuck_window_s, 0.5, dt_s)
        self._pressed = Progress(self.params.pressed_window_s, 0.25, dt_s)
        self._turned = Progress(
            self.params.pressed_window_s, 0.25, dt_s
        )  # heading on a unit circle
        self._circling = Progress(self.params.circling_window_s, 1.0, dt_s)
        self._near = Smooth(0.2, dt_s)
        self._passed = SeenWithin(self.params.door_passed_hold_s, dt_s)
        # the escape direction is needed only while TimeOut is up: from the first stuck
        # tick until well after the last (TimeOut falls below one half about 1.5 s after)
        self._stuck_lately = SeenWithin(self.params.escape_hold_s, dt_s)
        self._escaping = False
        self.door: TrackedDoor | None = None
        self.passed_doors: list[tuple[float, float, int]] = []
        self._wander = 0.0
        # per-tick constants of the spec and the parameters (both fixed for a robot)
        self._ir_free_m = self.spec.ir_range_m - 0.03
        self._half_width_m = self.spec.width_m / 2
        self._refractory_ticks = round(self.params.door_refractory_s / dt_s)
        self._memory_ticks = round(self.params.door_memory_s / dt_s)
        self._wander_noise = self.params.wander_sigma * math.sqrt(dt_s)

    def forget_passed_doors(self) -> None:
        """End the refractory time of passed doors (e.g. when an operator asks to leave a room)."""
        self.passed_doors.clear()

    # -- per tick ----------------------------------------------------------------------
    def update(self, r: Readings) -> OfficePercepts:
        p, q, dt = self.p, self.params, self.dt_s
        self.tick += 1
        p.tick = self.tick
        lf, lr, rf, rr = r.ir_m.tolist()
        p.lf, p.lr, p.rf, p.rr = lf, lr, rf, rr
        see = q.wall_see_m
        p.left_wall = lf < see and lr < see
        p.right_wall = rf < see and rr < see
        p.left_seen = self._left.update(1.0 if p.left_wall else 0.0)
        p.right_seen = self._right.update(1.0 if p.right_wall else 0.0)
        free = self._ir_free_m
        p.left_free = 1.0 if self._left_free.update(lf >= free and lr >= free) else 0.0
        p.right_free = 1.0 if self._right_free.update(rf >= free and rr >= free) else 0.0
        b = r.bumpers
        p.bump_front = b[0] or b[1]
        p.bump_back = b[2] or b[3]

        if r.laser_fresh or self._scan is None:
            self._scan = self._laser_features(r.laser_m)
        front, avoid_dir, corr, openings, open_dir, open_free, lat_l, lat_r = self._scan
        p.left_lat_m = lat_l - self._half_width_m  # side to the nearest thing (laser)
        p.right_lat_m = lat_r - self._half_width_m
        p.front_m = front
        danger = front < q.danger_ahead_m or p.bump_front
        p.danger = danger
        p.danger_recent = self._danger.update(danger)
        p.avoid_dir = avoid_dir
        p.open_dir = open_dir
        p.open_free_m = open_free
        p.corridor = self._corridor.update(1.0 if corr else 0.0)
        self._update_door(r, openings if r.laser_fresh else [])
        k = self.tick % 400
        if k == 0 or not len(self._normals):
            self._normals = self.rng.standard_normal(400)
        self._wander += -self._wander * dt / q.wander_tau_s + self._wander_noise * float(
            self._normals[k]
        )
        p.random_direction = max(-1.0, min(1.0, self._wander))
        ox, oy = r.odometry[0], r.odometry[1]
        still = self._progress.update(ox, oy) and self._progress.displacement_m < q.stuck_m
        blocked = p.bump_front or p.bump_back or front < 0.3
        full = self._pressed.update(ox, oy)
        oa = r.odometry[2]
        self._turned.update(math.cos(oa), math.sin(oa))  # chord ~ net heading change (rad)
        pressed = (
            blocked
            and full
            and self._pressed.displacement_m < q.pressed_m
            and self._turned.displacement_m < q.pressed_turn_rad
        )
        c = self._circling
        circling = (
            c.update(ox, oy) and c.displacement_m < q.circling_m and c.path_m > q.circling_path_m
        )
        p.stuck = 1.0 if still or pressed or circling else 0.0
        self._escaping = self._stuck_lately.update(p.stuck > 0.0)
        return p

    def _laser_features(
        self, rng_m: np.ndarray
    ) -> tuple[float, float, bool, list[tuple], float, float, float, float]:
        """Free distance in the swept path, avoidance direction, corridor test, openings,
        the escape direction and its free length, the lateral distances to the left and to
        the right."""
        q = self.params
        px = rng_m * self.cos  # laser frame
        py = rng_m * self.sin
        fs = self.front
        in_path = np.abs(py[fs]) < q.danger_half_width_m
        front = float(np.where(in_path, px[fs], np.inf).min())
        # repulsion: beams closer than repulse_m push the direction away
        w = np.maximum(q.repulse_m - rng_m, 0.0)
        avoid = math.atan2(-float(w @ self._rep_sin), 1.0 - float(w @ self._rep_cos))
        # corridor: narrow free space across, open ahead
        lat_l = float(py[self.left_side].min())
        lat_r = -float(py[self.right_side].max())
        ahead = float(rng_m[self.ahead].min())
        corr = lat_l + lat_r < q.corridor_max_width_m and ahead > 1.2
        openings = self._detect(rng_m, px + self.spec.laser_x_m, py)
        open_dir, open_free = (
            self._escape_direction(px + self.spec.laser_x_m, py)
            if self._escaping
            else (0.0, math.inf)  # not stuck lately: nobody asks (AvoidColl's escape)
        )
        avoid = max(-1.2, min(1.2, avoid))
        return front, avoid, corr, openings, open_dir, open_free, lat_l, lat_r

    def _escape_direction(self, bx: np.ndarray, by: np.ndarray) -> tuple[float, float]:
        """The direction (body frame, rad) in which a swath as wide as the robot is free the
        longest (capped at 2 m; nearer the heading wins a tie), and that free length: where
        to get out when stuck. A gap the robot does not fit through is not open."""
        along = self._escape_cos * bx + self._escape_sin * by  # (directions, beams)
        across = self._escape_cos * by - self._escape_sin * bx
        half = self.spec.width_m / 2 + 0.05
        blocking = (np.abs(across) < half) & (along > 0)
        free = np.where(blocking, along, np.inf).min(axis=1)
        score = np.minimum(free, 2.0) - 0.05 * np.abs(self._escape_dirs)
        best = int(np.argmax(score))
        return float(self._escape_dirs[best]), float(free[best])

    # -- doors -------------------------------------------------------------------------
    def _detect(self, rng_m: np.ndarray, bx: np.ndarray, by: np.ndarray) -> list[tuple]:
        """Openings between a range jump up and the next jump down (body frame)."""
        q = self.params
        d = rng_m[1:] - rng_m[:-1]  # np.diff
        ups = (d > 0.5).nonzero()[0]  # np.flatnonzero, without its wrappers
        if not len(ups):
            return []
        downs = (d < -0.5).nonzero()[0].tolist()
        found = []
        for i in ups.tolist():
            later = bisect.bisect_right(downs, i)  # the first jump down after i
            if later == len(downs):
                break
            j = downs[later]
            ax, ay = float(bx[i]), float(by[i])
            cx, cy = float(bx[j + 1]), float(by[j + 1])
            width = math.hypot(cx - ax, cy - ay)
            if not q.door_min_m <= width <= q.door_max_m:
                continue
            if (ay > 0) != (cy > 0) and abs(ay) > 0.2 and abs(cy) > 0.2:
                continue
            depth = float(rng_m[i + 1 : j + 1].min())
            if depth < max(rng_m[i], rng_m[j + 1]) + 0.3:
                continue
            if math.hypot((ax + cx) / 2, (ay + cy) / 2) > 3.0:
                continue
            found.append((ax, ay, cx, cy, width))
        return found

    def _behind(self, door: TrackedDoor, ox: float, oy: float, c: float, s: float) -> bool:
        """The door's centre lies well behind the robot, and the robot is not through it."""
        dx, dy = door.cx - ox, door.cy - oy
        return c * dx + s * dy < -self.params.door_behind_m and dx * door.nx + dy * door.ny > 0

    def _update_door(self, r: Readings, openings: list[tuple]) -> None:
        p, q = self.p, self.params
        ox, oy, oa = r.odometry
        c, s = math.cos(oa), math.sin(oa)
        if self.passed_doors:
            refractory = self._refractory_ticks
            self.passed_doors = [d for d in self.passed_doors if self.tick - d[2] < refractory]
        for ax, ay, cx, cy, width in openings:
            mx, my = (ax + cx) / 2, (ay + cy) / 2
            wx, wy = ox + c * mx - s * my, oy + s * mx + c * my
            if any(math.hypot(wx - x, wy - y) < 1.0 for x, y, _ in self.passed_doors):
                continue
            ux, uy = cx - ax, cy - ay
            nbx, nby = -uy / width, ux / width
            if nbx * mx + nby * my < 0:
                nbx, nby = -nbx, -nby
            nwx, nwy = c * nbx - s * nby, s * nbx + c * nby
            door = self.door
            if door is not None and math.hypot(wx - door.cx, wy - door.cy) < 0.6:
                k = 0.3
                door.cx += k * (wx - door.cx)
                door.cy += k * (wy - door.cy)
                nx, ny = door.nx + k * (nwx - door.nx), door.ny + k * (nwy - door.ny)
                norm = math.hypot(nx, ny) or 1.0
                door.nx, door.ny = nx / norm, ny / norm
                door.width_m += k * (width - door.width_m)
                door.last_seen_tick = self.tick
            elif (
                door is None
                or self._behind(door, ox, oy, c, s)
                or (
                    not self._abeam.value
                    and math.hypot(wx - ox, wy - oy) < math.hypot(door.cx - ox, door.cy - oy) - 0.5
                )
            ):
                self.door = TrackedDoor(wx, wy, nwx, nwy, width, self.tick)
                self._abeam.value = False  # a new door: not on a level with it yet
        door = self.door
        if door is not None and self.tick - door.last_seen_tick > self._memory_ticks:
            door = self.door = None
        if door is not None and self._behind(door, ox, oy, c, s):
            door = self.door = None  # driven past without entering: forget it
        if door is None:
            p.door_known = False
            p.door_near = self._near.update(0.0)
            p.door_bearing = p.door_dist = p.door_progress = p.door_aim = 0.0
            p.door_abeam = self._abeam.update(False, True)
            p.door_aligned = self._aligned.update(False)
            p.door_passed = self._passed.update(False)
            return
        dx, dy = door.cx - ox, door.cy - oy
        bxd, byd = c * dx + s * dy, -s * dx + c * dy  # body frame
        dist = math.hypot(bxd, byd)
        progress = -(dx * door.nx + dy * door.ny)  # robot's signed distance past the door line
        look = progress + 0.6
        aim_x, aim_y = door.cx + door.nx * look - ox, door.cy + door.ny * look - oy
        p.door_known = True
        p.door_bearing = math.atan2(byd, bxd)
        p.door_dist = dist
        p.door_progress = progress
        p.door_aim = wrap_angle(math.atan2(aim_y, aim_x) - oa)
        passed = progress > 0.0
        p.door_passed = self._passed.update(passed)
        p.door_near = self._near.update(1.0 if (dist < q.door_near_m and not passed) else 0.0)
        p.door_abeam = self._abeam.update(
            dist < 1.2 and bxd < q.door_abeam_m and progress < 0, passed
        )
        p.door_aligned = self._aligned.update(abs(p.door_aim) < 0.2 and p.door_abeam)
        if passed:
            self.passed_doors.append((door.cx, door.cy, self.tick))
            self.door = None
