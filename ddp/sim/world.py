"""The pymunk world: static arena, the robots' bodies, sensing, dead reckoning and ground truth.

``World.step(command)`` advances one tick of ``dt_s`` (1/40 s): the (v, ω) command is
rate-limited, applied to the body's velocity, and pymunk resolves contacts, so walls
really stop the robot. ``sense()`` returns the readings of the laser, the four infrared
side sensors and the four bumpers; ``truth()`` is the ground truth of the tick.

Several robots share one world (``add_robot``): each is a :class:`SimRobot` with its own
sensors, odometry errors and noise, and ``step_all`` advances them together. A robot's
laser, infrared sensors and bumpers see the others; ``robot_contacts`` counts the ticks
on which two robots touch, by ground truth.

```python
world = World(arena, seed=0, start="west")
east = world.add_robot("r2", start="east")
world.robots[0].sense(), east.sense()
world.step_all([Command(0.3, 0.0), Command(0.0, 0.5)])
```
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any, NamedTuple

import numpy as np
import pymunk
from pymunk._chipmunk import ffi, lib

from ddp.command import DT_S, Command
from ddp.errors import InputError
from ddp.sim.arena import Arena, Start, Wall
from ddp.sim.raycast import RayCaster, Visible
from ddp.sim.robot import Noise, RobotSpec


class Pose(NamedTuple):
    x: float
    y: float
    theta: float


class Truth(NamedTuple):
    """Ground truth of one tick: world pose, region ("corridor" or a room), contact."""

    x: float
    y: float
    theta: float
    region: str
    contact: bool


class Readings(NamedTuple):
    """One tick of sensor data. Bumpers are (front-left, front-right, back-left, back-right)."""

    laser_m: np.ndarray
    ir_m: np.ndarray  # left front, left rear, right front, right rear
    bumpers: tuple[bool, bool, bool, bool]
    odometry: Pose
    speed_m_s: float
    turn_rad_s: float
    laser_fresh: bool = True  # a new laser scan this tick


STAND = Command(0.0, 0.0)  # a robot without a command stands still
_NO_CIRCLES = np.empty((0, 2))


def outline_edges(outlines: Sequence[np.ndarray]) -> Visible:
    """The edges of closed polylines (the other robots' bodies, each 5 x 2) prepared for
    ``RayCaster.cast``, all of them and no circles: what ``RayCaster(edges).everything()``
    gives, without building a caster for every scan."""
    starts = np.vstack([o[:-1] for o in outlines])
    ends = np.vstack([o[1:] for o in outlines])
    ax, ay = starts[:, 0], starts[:, 1]
    ex, ey = ends[:, 0] - ax, ends[:, 1] - ay
    m = len(ax)
    p = np.empty((2 * m, 2))
    p[:m, 0], p[:m, 1], p[m:, 0], p[m:, 1] = ey, -ex, -ay, ax
    return Visible(p, (ax * ey - ay * ex)[:, None], m, _NO_CIRCLES, _NO_CIRCLES[:, :1])


_PI, _TAU = math.pi, 2 * math.pi
_NO_BUMPS = (False, False, False, False)
_NO_IR_NOISE = (0.0, 0.0, 0.0, 0.0)


def wrap_angle(a: float) -> float:
    return (a + _PI) % _TAU - _PI


class World:
    """Robots in an arena. Deterministic for a given seed.

    The first robot is built with the world; its interface is the world's own
    (``sense``, ``step``, ``truth``, ``odometry``, ``pose_world``, ``body``), so a
    single-robot loop needs no more. ``add_robot`` adds more.
    """

    VISIBLE_EVERY = 4  # laser scans between updates of the set of edges rays can hit
    NOISE_BLOCK = 200  # range noise is drawn for this many ticks at once
    ROBOT_CATEGORY = 0b1  # pymunk collision category of the first robot (its sensors ignore it)
    MAX_ROBOTS = 16

    def __init__(
        self,
        arena: Arena,
        seed: int = 0,
        noise: Noise | None = None,
        robot: RobotSpec | None = None,
        start: Start | str = "default",
        dt_s: float = DT_S,
        substeps: int = 1,
        name: str = "robot",
    ) -> None:
        self.arena = arena
        self.spec = robot or RobotSpec()
        self.noise = noise if noise is not None else Noise()
        self.dt_s = dt_s
        self.substeps = substeps
        self.seed = seed
        self.rng = np.random.default_rng(seed)
        self.tick = 0
        self.space = pymunk.Space()
        self.space.gravity = (0.0, 0.0)
        self.space.collision_slop = 0.002  # metres; pymunk's default (0.1) suits pixels
        self._build_static()
        self.robots: list[SimRobot] = []
        self.robot_contacts = 0  # ticks on which two robots touch (ground truth)
        self.first = SimRobot(self, name, self.spec, self.noise, start, self.rng, 0)
        self.robots.append(self.first)
        self.start = self.first.start

    # -- construction ------------------------------------------------------------------
    def _build_static(self) -> None:
        static = self.space.static_body
        walls = list(self.arena.walls)
        for door in self.arena.doors:
            if door.closed:
                walls.append(Wall(door.jambs[0], door.jambs[1], 0.05))
        self.walls = walls
        for w in walls:
            (x1, y1), (x2, y2) = w.start, w.end
            length = math.hypot(x2 - x1, y2 - y1)
            nx, ny = -(y2 - y1) / length * w.thickness_m / 2, (x2 - x1) / length * w.thickness_m / 2
            corners = [
                (x1 + nx, y1 + ny),
                (x2 + nx, y2 + ny),
                (x2 - nx, y2 - ny),
                (x1 - nx, y1 - ny),
            ]
            shape = pymunk.Poly(static, corners)
            shape.friction = 0.3
            shape.elasticity = 0.0
            self.space.add(shape)
        for o in self.arena.obstacles:
            shape = pymunk.Circle(static, o.radius_m, o.center)
            shape.friction = 0.3
            self.space.add(shape)
        self.caster = RayCaster.for_arena(
            self.arena, [w for w in walls if w not in self.arena.walls]
        )

    def add_robot(
        self,
        name: str,
        start: Start | str = "default",
        noise: Noise | None = None,
        spec: RobotSpec | None = None,
    ) -> SimRobot:
        """Another robot in this world, with its own noise stream (seeded by the world's
        seed and its index) and odometry errors."""
        if len(self.robots) >= self.MAX_ROBOTS:
            raise ValueError(f"at most {self.MAX_ROBOTS} robots in one world")
        if any(r.name == name for r in self.robots):
            raise ValueError(f"two robots named '{name}'")
        index = len(self.robots)
        rng = np.random.default_rng([self.seed, index])
        robot = SimRobot(
            self,
            name,
            spec or self.spec,
            noise if noise is not None else self.noise,
            start,
            rng,
            index,
        )
        self.robots.append(robot)
        return robot

    def close(self) -> None:
        """Empty the pymunk space now. pymunk frees a space through Python callbacks; if
        that happens during interpreter shutdown (a World kept alive by an exception's
        traceback) it crashes, so a failed set-up closes its world explicitly."""
        space = self.space
        if space.shapes or space.bodies:
            space.remove(*space.shapes, *space.bodies)
        for obj in (*(r.body for r in self.robots), space.static_body, space):
            handle = getattr(obj, "_body", None) or getattr(obj, "_space", None)
            if handle is not None:
                try:
                    ffi.release(handle)  # run pymunk's free function now, not at exit
                except (TypeError, ValueError):
                    continue  # not a releasable handle (another pymunk version): leave it

    # -- stepping ----------------------------------------------------------------------
    def step(self, command: Command) -> None:
        """Apply a rate-limited (v, ω) command for one tick and advance the physics (the
        only robot; with several, ``step_all``)."""
        if len(self.robots) != 1:
            raise RuntimeError("this world has several robots: step them with step_all")
        robot = self.first
        robot.set_command(command)
        sub = self.dt_s / self.substeps
        body = robot.body
        handle = body._body
        a = robot._pose[2]  # the body's angle now (read after the last step)
        for k in range(self.substeps):
            if k:
                a = body.angle
            # body.velocity = ..., body.angular_velocity = ... (pymunk's setters, which
            # also pass through a Python __setattr__ of the body)
            lib.cpBodySetVelocity(handle, (robot._v * math.cos(a), robot._v * math.sin(a)))
            lib.cpBodySetAngularVelocity(handle, robot._w)
            self.space.step(sub)
        self.tick += 1
        robot.after_step()

    def step_all(self, commands: Sequence[Command | None]) -> None:
        """One tick for every robot: ``commands[i]`` for ``robots[i]`` (None: stand still)."""
        robots = self.robots
        for robot, command in zip(robots, commands, strict=True):
            robot.set_command(command if command is not None else STAND)
        sub = self.dt_s / self.substeps
        for k in range(self.substeps):
            for robot in robots:
                body = robot.body
                a = body.angle if k else robot._pose[2]  # the angle now (read after the step)
                handle = body._body  # as in step: pymunk's setters, without their overhead
                lib.cpBodySetVelocity(handle, (robot._v * math.cos(a), robot._v * math.sin(a)))
                lib.cpBodySetAngularVelocity(handle, robot._w)
            self.space.step(sub)
        self.tick += 1
        touching = False
        for robot in robots:
            robot.after_step()
            touching = touching or robot.robot_contact
        if touching:
            self.robot_contacts += 1

    # -- the first robot's interface ---------------------------------------------------
    def sense(self) -> Readings:
        return self.first.sense()

    def truth(self) -> Truth:
        return self.first.truth()

    def odometry(self) -> Pose:
        return self.first.odometry()

    def pose_world(self) -> Pose:
        return self.first.pose_world()

    @property
    def body(self) -> pymunk.Body:
        return self.first.body

    @property
    def shape(self) -> pymunk.Poly:
        return self.first.shape

    def __getattr__(self, name: str) -> Any:
        # the first robot's sensor layout (``_mounts``, ``_dirs``, ``_ray_range``, ...),
        # for benchmarks and tests that look inside
        if name.startswith("_") and not name.startswith("__") and "first" in self.__dict__:
            return getattr(self.__dict__["first"], name)
        raise AttributeError(name)

    @property
    def time_s(self) -> float:
        return self.tick * self.dt_s


class SimRobot:
    """One robot of a :class:`World`: body, drive, sensors and dead reckoning.

    It offers what a closed loop needs of a world (``sense``, ``truth``, ``odometry``,
    ``dt_s``, ``close``), so each robot of a team runs its own loop.
    """

    def __init__(
        self,
        world: World,
        name: str,
        spec: RobotSpec,
        noise: Noise,
        start: Start | str,
        rng: np.random.Generator,
        index: int,
    ) -> None:
        self.world = world
        self.name = name
        self.spec = spec
        self.noise = noise
        self.rng = rng
        self.index = index
        self.arena = world.arena
        self.dt_s = world.dt_s
        self.caster = world.caster
        self.space = world.space
        self.category = 1 << index
        self.start = start if isinstance(start, Start) else world.arena.start(start)
        self._build_robot(self.start)
        self._v = 0.0
        self._w = 0.0
        sp = self.spec  # top speeds and a tick's accelerations (set_command)
        self._limits = (
            sp.max_speed_m_s,
            sp.max_turn_rad_s,
            sp.max_accel_m_s2 * self.dt_s,
            sp.max_turn_accel_rad_s2 * self.dt_s,
        )
        # dead reckoning: systematic errors drawn once, white noise per tick
        n = self.noise
        self._odom_scale = 1.0 + self.rng.normal(0.0, n.odom_dist_frac)
        self._odom_turn_scale = 1.0 + self.rng.normal(0.0, n.odom_turn_frac)
        self._odom_drift = self.rng.normal(0.0, n.odom_turn_rad_per_m)
        self._odom = Pose(self.start.x, self.start.y, self.start.heading_rad)
        self._last = self._pose
        self._bumpers = (False, False, False, False)
        self._contact = False
        self.robot_contact = False  # touching another robot this tick
        self._laser_angles = self.spec.laser_angles()
        nl = len(self._laser_angles)
        self._ray_range = np.full(nl, self.spec.laser_range_m)
        self._mounts = np.vstack([np.full(nl, self.spec.laser_x_m), np.zeros(nl)])  # body frame
        self._dirs = np.vstack([np.cos(self._laser_angles), np.sin(self._laser_angles)])
        self._n_rays = nl
        self._mount_reach = self.spec.laser_x_m
        self._fan_ahead = self.spec.laser_fov_deg <= 180.0  # no beam points backwards
        self._bounding_radius = math.hypot(self.spec.length_m / 2, self.spec.width_m / 2)
        mx, my, ma = self.spec.ir_mounts()
        self._ir = [
            (
                float(x),
                float(y),
                math.cos(t) * self.spec.ir_range_m,
                math.sin(t) * self.spec.ir_range_m,
            )
            for x, y, t in zip(mx, my, ma, strict=True)
        ]
        self._ir_filter = pymunk.ShapeFilter(mask=pymunk.ShapeFilter.ALL_MASKS() ^ self.category)
        self._ir_hit = ffi.new("cpSegmentQueryInfo *")  # written by each infrared query
        # what each infrared query passes to chipmunk, looked up once
        self._ir_query = (
            lib.cpSpaceSegmentQueryFirst,
            self.space._space,
            self._ir_hit,
            ffi.NULL,
            self._ir_filter,
        )
        self._visible = None
        self._visible_tick = 0
        self._laser = np.full(nl, self.spec.laser_range_m)
        self._laser_tick = -1
        self._laser_every = max(1, round(1.0 / (self.spec.laser_hz * self.dt_s)))
        self._ir_every = max(1, round(1.0 / (self.spec.ir_hz * self.dt_s)))
        self._ir_tick = -1
        self._ir_ranges = np.full(4, self.spec.ir_range_m)
        self._noise_block: np.ndarray | None = None

    def _build_robot(self, start: Start) -> None:
        spec = self.spec
        hl, hw = spec.length_m / 2, spec.width_m / 2
        verts = [(-hl, -hw), (hl, -hw), (hl, hw), (-hl, hw)]
        self._corners = np.array(verts + [verts[0]], dtype=float)  # body frame, closed
        moment = pymunk.moment_for_poly(spec.mass_kg, verts)
        self.body = pymunk.Body(spec.mass_kg, moment)
        self.body.position = (start.x, start.y)
        self.body.angle = start.heading_rad
        self.shape = pymunk.Poly(self.body, verts)
        self.shape.filter = pymunk.ShapeFilter(categories=self.category)
        self.shape.friction = 0.3
        self.shape.elasticity = 0.0
        space = self.world.space
        space.add(self.body, self.shape)
        self._handle = self.body._body  # chipmunk's cpBody, for the calls of every tick
        # what Body.each_arbiter passes to chipmunk's iterator, made once (_update_contacts)
        self._visitor = ffi.new_handle((self.body, self._visit, (), {}))
        self._bumps = [False, False, False, False]
        self._found = [False, False]
        # the body's pose (x, y, angle), read from pymunk once a tick after the step: the
        # sensors, the odometry and the ground truth of the tick all use it
        self._pose = (float(start.x), float(start.y), float(start.heading_rad))
        hits = space.shape_query(self.shape)
        if hits:
            others = [r.name for r in self.world.robots if any(h.shape is r.shape for h in hits)]
            what = f"robot '{others[0]}'" if others else "a wall or obstacle"
            where = self.arena.path if self.arena.path is not None else None
            space.remove(self.body, self.shape)
            raise InputError(
                where,
                f"start pose '{start.name}' at ({start.x:.2f}, {start.y:.2f}) puts the robot "
                f"inside {what}",
                start.line,
                1,
            )

    def close(self) -> None:
        """Close the world (see :meth:`World.close`)."""
        self.world.close()

    # -- stepping ----------------------------------------------------------------------
    def set_command(self, command: Command) -> None:
        """The rate-limited (v, ω) of the coming tick: the goal clipped to the top speeds,
        approached by at most an acceleration's worth of a tick (conditionals rather
        than ``min(max(...))``: the same numbers, at a fraction of the calls)."""
        vmax, wmax, dv, dw = self._limits
        v_goal, w_goal = command.v_m_s, command.omega_rad_s
        v_goal = -vmax if v_goal < -vmax else (vmax if v_goal > vmax else v_goal)
        w_goal = -wmax if w_goal < -wmax else (wmax if w_goal > wmax else w_goal)
        step = v_goal - self._v
        self._v += -dv if step < -dv else (dv if step > dv else step)
        step = w_goal - self._w
        self._w += -dw if step < -dw else (dw if step > dw else step)

    def step(self, command: Command) -> None:
        """One tick of the world, which must have this robot alone (a closed loop)."""
        self.world.step(command)

    def after_step(self) -> None:
        """Read the body's pose from chipmunk (what ``body.position`` and ``body.angle``
        return, without building a ``Vec2d``), then the contacts and the odometry."""
        handle = self._handle
        p = lib.cpBodyGetPosition(handle)
        self._pose = (p.x, p.y, lib.cpBodyGetAngle(handle))
        self._update_contacts()
        self._update_odometry()

    def place(self, x: float, y: float, heading_rad: float | None = None) -> None:
        """Put the body at (x, y) (and ``heading_rad``), as if carried there: the wheels
        measure nothing of it."""
        body = self.body
        body.position = (x, y)
        if heading_rad is not None:
            body.angle = heading_rad
        self.space.reindex_shapes_for_body(body)
        self._pose = self._last = (float(x), float(y), body.angle)

    def _update_contacts(self) -> None:
        """Bumpers, contact and robot contact from the body's arbiters (what it touches
        after the step). ``Body.each_arbiter``, called with a handle made once: pymunk's
        method makes one per call, which costs more than the (rare) contacts."""
        self._bumps = [False, False, False, False]
        self._found = [False, False]
        lib.cpBodyEachArbiter(self._handle, lib.ext_cpBodyArbiterIteratorFunc, self._visitor)
        if self._found[0]:
            bumps = self._bumps
            self._bumpers = (bumps[0], bumps[1], bumps[2], bumps[3])
            self._contact = True
            self.robot_contact = self._found[1]
            self._v = min(self._v, 0.0) if bumps[0] or bumps[1] else self._v
        else:
            self._bumpers = _NO_BUMPS
            self._contact = False
            self.robot_contact = self._found[1]

    def _visit(self, arbiter: pymunk.Arbiter) -> None:
        """One arbiter of the body: its contact points set the bumpers of their quadrants;
        another robot's shape in it is a robot contact."""
        bumps, found, body = self._bumps, self._found, self.body
        for cp in arbiter.contact_point_set.points:
            found[0] = True
            local = body.world_to_local(cp.point_a)
            front = local.x >= 0
            left = local.y >= 0
            bumps[(0 if front else 2) + (0 if left else 1)] = True
        shapes = arbiter.shapes
        if any(r is not self and r.shape in shapes for r in self.world.robots):
            found[1] = True

    def _update_odometry(self) -> None:
        lx, ly, la = self._last
        x, y, a = self._last = self._pose
        dth = a - la
        # wheel encoders: the forward motion over the tick (the body moves along its heading
        # at the start of the step; sideways slip, e.g. against a wall, goes unmeasured)
        ds = (x - lx) * math.cos(la) + (y - ly) * math.sin(la)
        n = self.noise
        if n.odom_dist_frac or n.odom_turn_rad_per_m or n.odom_turn_frac:
            ds_m = ds * self._odom_scale
            dth_m = dth * self._odom_turn_scale + self._odom_drift * abs(ds)
        else:
            ds_m, dth_m = ds, dth
        ox, oy, oa = self._odom
        self._odom = Pose(
            ox + ds_m * math.cos(oa), oy + ds_m * math.sin(oa), (oa + dth_m + _PI) % _TAU - _PI
        )  # wrap_angle, inline

    # -- observation -------------------------------------------------------------------
    def sense(self) -> Readings:
        """Laser (beams from right to left; a new scan at ``laser_hz``), IR side ranges
        (new at ``ir_hz``), bumpers and odometry (every tick)."""
        x, y, a = self._pose
        c, s = math.cos(a), math.sin(a)
        n = self.noise
        tick = self.world.tick
        k = tick % World.NOISE_BLOCK
        if k == 0 or self._noise_block is None:
            self._noise_block = self.rng.normal(0.0, 1.0, (World.NOISE_BLOCK, self._n_rays + 4))
        fresh = tick - self._laser_tick >= self._laser_every or self._laser_tick < 0
        if fresh:
            self._scan(x, y, c, s)
            if n.laser_m:
                laser = self._laser
                laser += n.laser_m * self._noise_block[k, :-4]
                np.minimum(np.maximum(laser, 0.0, out=laser), self.spec.laser_range_m, out=laser)
            self._laser_tick = tick
        if tick - self._ir_tick >= self._ir_every or self._ir_tick < 0:
            self._ir_ranges = self._infrared(x, y, c, s, k)
            self._ir_tick = tick
        return Readings(
            self._laser,
            self._ir_ranges,
            self._bumpers,
            self._odom,
            self._v,
            self._w,
            fresh,
        )

    def _infrared(self, x: float, y: float, c: float, s: float, k: int) -> np.ndarray:
        """The four side ranges: chipmunk's first-hit segment query per sensor, called
        directly (``Space.segment_query_first`` is the same query, and builds vectors and
        a result object for each call)."""
        query, space, info, null, filt = self._ir_query
        reach, sigma = self.spec.ir_range_m, self.noise.ir_m
        noise_ir = self._noise_block[k, -4:].tolist() if sigma else _NO_IR_NOISE
        ir = []
        for (mx, my, dx, dy), e in zip(self._ir, noise_ir, strict=True):
            ox, oy = x + c * mx - s * my, y + s * mx + c * my
            hit = query(
                space, (ox, oy), (ox + c * dx - s * dy, oy + s * dx + c * dy), 0.0, filt, info
            )
            r = (reach if hit == null else info.alpha * reach) + sigma * e
            ir.append(0.0 if r < 0.0 else (reach if r > reach else r))  # min(max(r, 0), reach)
        return np.array(ir)

    def _scan(self, x: float, y: float, c: float, s: float) -> None:
        rot = np.array([[c, -s], [s, c]])
        origins = rot @ self._mounts
        origins[0] += x
        origins[1] += y
        if (
            self._visible is None
            or self.world.tick - self._visible_tick >= World.VISIBLE_EVERY * self._laser_every
        ):
            self._visible = self.caster.visible(
                x, y, self.spec.laser_range_m, margin_m=self._mount_reach + 0.15
            )
            self._visible_tick = self.world.tick
        dirs = rot @ self._dirs
        self._laser = self.caster.cast(origins, dirs, self._ray_range, self._visible)
        if len(self.world.robots) > 1:
            self._see_robots(x, y, c, s, origins, dirs)

    def _see_robots(
        self, x: float, y: float, c: float, s: float, origins: np.ndarray, dirs: np.ndarray
    ) -> None:
        """The other robots' bodies within the laser's reach, and not behind it, shorten
        its beams."""
        reach = self.spec.laser_range_m + self.spec.length_m
        # beams of a fan up to 180 degrees point into the half-plane ahead of the laser: a
        # body wholly behind it (its bounding circle, with a margin) is hit by none
        lx, ly = x + c * self._mount_reach, y + s * self._mount_reach
        ahead = self._fan_ahead
        boxes = []
        for r in self.world.robots:
            if r is not self:
                rx, ry, _ = r._pose
                if math.hypot(rx - x, ry - y) < reach and (
                    not ahead or (rx - lx) * c + (ry - ly) * s > -r._bounding_radius - 1e-6
                ):
                    boxes.append(r.outline_world())
        if not boxes:
            return
        hits = self.caster.cast(origins, dirs, self._ray_range, outline_edges(boxes))
        np.minimum(self._laser, hits, out=self._laser)

    def outline_world(self) -> np.ndarray:
        """The body's rectangle in the world frame, as a closed polyline (5 x 2)."""
        x, y, a = self._pose
        c, s = math.cos(a), math.sin(a)
        rot = np.array([[c, s], [-s, c]])
        return self._corners @ rot + (x, y)

    def truth(self) -> Truth:
        x, y, a = self._pose
        return Truth(x, y, wrap_angle(a), self.arena.region(x, y), self._contact)

    def odometry(self) -> Pose:
        return self._odom

    def pose_world(self) -> Pose:
        x, y, a = self._pose
        return Pose(x, y, wrap_angle(a))

    @property
    def time_s(self) -> float:
        return self.world.time_s

    @property
    def tick(self) -> int:
        return self.world.tick
