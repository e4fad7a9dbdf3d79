"""Monte Carlo localization on the laser against the known floor plan.

The robot's pose estimate must stay right over a long errand: dead reckoning alone
drifted 1.7-10.8 m after a few room visits. A particle filter (Thrun, Burgard & Fox,
*Probabilistic Robotics*, ch. 8) keeps it right with the floor plan the robot is given
(walls and pillars; never the simulator's state, so a closed door or a box it does not
know of is just unexplained range):

- **motion**: each particle moves by the odometry increment since the last update, in its
  own frame, with noise growing with the distance and the turn. Odometry errs
  systematically (a wrong wheel radius: a distance scale; a turn scale; a heading drift
  per metre), which per-step noise cannot follow, so each particle also carries its own
  guess of the three calibration factors, and resampling keeps the guesses that explain
  the scans (self-calibrating MCL);
- **sensor**: the *likelihood field* model: a beam's end point should lie on a mapped
  surface; a precomputed grid holds each cell's distance to the nearest one, so weighing
  all particles is one array lookup (no ray casting per particle). A mixture with a
  uniform term keeps unmapped obstacles from ruining a particle;
- **resampling**: low-variance, when the effective sample size falls below half;
- **when**: with the first scan after 0.2 m or 0.2 rad of motion since the last update
  (AMCL's rule): scans from about the same pose are not independent evidence, and
  weighing each of them makes the particles overconfident.

The estimate is the weighted mean. Everything is seeded: a run is reproducible.

>>> import numpy as np
>>> field = LikelihoodField.for_segments(np.array([[0.0, 0.0, 4.0, 0.0]]), np.zeros((0, 3)))
>>> [round(float(d), 1) for d in field.distance(np.array([1.0, 1.0]), np.array([0.0, 0.5]))]
[0.0, 0.5]
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from ddp.sim.raycast import wall_edges


class LikelihoodField:
    """Distance (m) from each grid cell to the nearest mapped surface, capped at ``cap_m``."""

    def __init__(
        self, grid: np.ndarray, x0: float, y0: float, resolution_m: float, cap_m: float
    ) -> None:
        self.grid = grid
        self.x0, self.y0 = x0, y0
        self.resolution_m = resolution_m
        self.cap_m = cap_m
        self.ny, self.nx = grid.shape

    @classmethod
    def for_segments(
        cls,
        segments: np.ndarray,
        circles: np.ndarray,
        resolution_m: float = 0.05,
        cap_m: float = 1.0,
        margin_m: float = 1.0,
    ) -> LikelihoodField:
        """From segments (rows ax, ay, bx, by) and circles (rows cx, cy, r)."""
        pts = np.vstack([segments[:, :2], segments[:, 2:]]) if len(segments) else np.zeros((1, 2))
        x0, y0 = pts.min(axis=0) - margin_m
        x1, y1 = pts.max(axis=0) + margin_m
        xs = x0 + resolution_m * (np.arange(int(math.ceil((x1 - x0) / resolution_m))) + 0.5)
        ys = y0 + resolution_m * (np.arange(int(math.ceil((y1 - y0) / resolution_m))) + 0.5)
        gx, gy = np.meshgrid(xs, ys)
        best = np.full(gx.shape, cap_m)
        for ax, ay, bx, by in segments:
            ex, ey = bx - ax, by - ay
            len2 = ex * ex + ey * ey or 1e-12
            s = np.clip(((gx - ax) * ex + (gy - ay) * ey) / len2, 0.0, 1.0)
            np.minimum(best, np.hypot(gx - ax - s * ex, gy - ay - s * ey), out=best)
        for cx, cy, r in circles:
            np.minimum(best, np.abs(np.hypot(gx - cx, gy - cy) - r), out=best)
        return cls(best, float(x0), float(y0), resolution_m, cap_m)

    @classmethod
    def for_arena(cls, arena: object, resolution_m: float = 0.05) -> LikelihoodField:
        """The floor plan's walls (their rectangles) and round obstacles."""
        circles = np.array(
            [(o.center[0], o.center[1], o.radius_m) for o in arena.obstacles], dtype=float
        ).reshape(-1, 3)
        return cls.for_segments(wall_edges(arena.walls), circles, resolution_m)

    def distance(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        """Distance to the nearest surface at each point (``cap_m`` off the grid)."""
        return self.lookup(self.padded(self.grid, self.cap_m), x, y)

    @staticmethod
    def padded(values: np.ndarray, outside: float) -> np.ndarray:
        """``values`` (one per cell) with a border of ``outside``, flattened for
        :meth:`lookup`: so that a lookup needs no mask for points off the grid."""
        return np.pad(values, 1, constant_values=outside).ravel()

    def lookup(self, padded: np.ndarray, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        """The cell value at each point, from a :meth:`padded` grid (its border off the
        grid; indices truncate toward zero, as the cells are counted from ``x0, y0``)."""
        i = ((y - self.y0) / self.resolution_m).astype(np.intp) + 1
        j = ((x - self.x0) / self.resolution_m).astype(np.intp) + 1
        np.clip(i, 0, self.ny + 1, out=i)
        np.clip(j, 0, self.nx + 1, out=j)
        return padded[i * (self.nx + 2) + j]


class MonteCarloLocalizer:
    """A particle filter over (x, y, theta), fed with odometry poses and laser scans."""

    def __init__(
        self,
        field: LikelihoodField,
        start: Sequence[float],
        beam_angles: np.ndarray,
        laser_x_m: float,
        laser_range_m: float,
        particles: int = 200,
        seed: int = 0,
        beam_step: int = 2,
        sigma_hit_m: float = 0.1,
        z_rand: float = 0.15,
        start_sigma: tuple[float, float] = (0.05, 0.03),
        calibration_sigma: tuple[float, float, float] = (0.12, 0.08, 0.08),
        lost_below: float = -0.6,
        lost_after: int = 3,
        recovery_fraction: float = 0.25,
        recovery_sigma: tuple[float, float] = (0.3, 0.25),
        update_min_m: float = 0.2,
        update_min_rad: float = 0.2,
    ) -> None:
        self.field = field
        self.rng = np.random.default_rng([seed, 23])
        self.n = particles
        x, y, a = (float(v) for v in start[:3])
        s_xy, s_a = start_sigma
        self.x = x + s_xy * self.rng.standard_normal(particles)
        self.y = y + s_xy * self.rng.standard_normal(particles)
        self.a = a + s_a * self.rng.standard_normal(particles)
        s_scale, s_turn, s_drift = calibration_sigma
        self.k_dist = 1.0 + s_scale * self.rng.standard_normal(particles)
        self.k_turn = 1.0 + s_turn * self.rng.standard_normal(particles)
        self.drift = s_drift * self.rng.standard_normal(particles)  # rad per metre
        self.w = np.full(particles, 1.0 / particles)
        self.beams = slice(0, None, beam_step)
        ang = np.asarray(beam_angles, dtype=float)[self.beams]
        self.cos_b, self.sin_b = np.cos(ang), np.sin(ang)
        self.laser_x_m = laser_x_m
        self.max_m = laser_range_m - 0.05
        self.inv_2s2 = 1.0 / (2.0 * sigma_hit_m * sigma_hit_m)
        self.z_hit, self.z_rand = 1.0 - z_rand, z_rand
        # the beam model's log-likelihood of each cell's distance, computed once (a scan
        # then costs a lookup per end point, no exp or log)
        off_grid = float(self._log_likelihood(np.array(field.cap_m)))
        self._loglike = LikelihoodField.padded(self._log_likelihood(field.grid), off_grid)
        # the odometry pose at the last update, with the cos and sin of its heading
        self._odom: tuple[float, float, float, float, float] | None = None
        self.update_min_m = update_min_m
        self.update_min_rad = update_min_rad
        self.estimate = (x, y, a)  # the estimate at the last update
        self._carried = (x, y, a, math.cos(a), math.sin(a))  # and its heading's cos, sin
        self.updates = 0
        # lost: even the best particle explains the scan poorly (mean log-likelihood per
        # beam below ``lost_below``, where a matching scan scores about -0.1 and one off by
        # a metre about -1.5) for ``lost_after`` updates; then a share of the particles is
        # drawn anew around the estimate (e.g. after a slip against a wall that the wheels
        # did not measure), so that the filter can find the pose again
        self.lost_below = lost_below
        self.lost_after = lost_after
        self.recovery_fraction = recovery_fraction
        self.recovery_sigma = recovery_sigma
        self.fit = 0.0  # the best particle's mean log-likelihood per beam, last update
        self._poor = 0
        self.recoveries = 0
        # scratch for the end points of a scan, beams down and particles across (so that
        # every array operation runs along the particles, not along a few dozen beams)
        size = len(self.cos_b) * particles
        self._fx, self._fy, self._ft = np.empty(size), np.empty(size), np.empty(size)
        self._ci = np.empty(size, dtype=np.intp)
        # cos and sin of the headings, kept while the headings stay as they are (between
        # scans, and from the weighing to the estimate): (the array they are of, cos, sin)
        self._trig: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None

    def update(
        self, odom: Sequence[float], laser_m: np.ndarray | None
    ) -> tuple[float, float, float]:
        """The estimate (x, y, theta), world frame, for this tick's odometry pose.

        The filter updates only with a fresh scan (``laser_m``) once the robot has moved
        ``update_min_m`` or turned ``update_min_rad`` since its last update (as AMCL
        does: scans from about the same pose add little, and weighing them over and over
        makes the particles overconfident): the particles then move by the whole odometry
        increment since that update and are weighed. Otherwise the last estimate is
        carried on by the odometry increment alone, which costs nothing.
        """
        ox, oy, oa = float(odom[0]), float(odom[1]), float(odom[2])
        if self._odom is None:
            self._odom = (ox, oy, oa, math.cos(oa), math.sin(oa))
            return self.estimate
        # the increment since the last update, in the frame of its odometry pose: forward,
        # leftward (m) and turn (rad)
        px, py, pa, pc, ps = self._odom
        dx, dy = ox - px, oy - py
        fwd, side = pc * dx + ps * dy, -ps * dx + pc * dy
        turn = math.atan2(math.sin(oa - pa), math.cos(oa - pa))
        if laser_m is None or (
            math.hypot(fwd, side) <= self.update_min_m and abs(turn) <= self.update_min_rad
        ):
            ex, ey, ea, c, s = self._carried  # the last estimate, on by the odometry
            return (ex + c * fwd - s * side, ey + s * fwd + c * side, ea + turn)
        self._odom = (ox, oy, oa, math.cos(oa), math.sin(oa))
        self._move(fwd, side, turn, math.hypot(fwd, side))
        self._sense(np.asarray(laser_m, dtype=float)[self.beams])
        w = self.w
        sin_a, cos_a = self._sin_cos()
        self.estimate = ex, ey, ea = (
            float(w @ self.x),
            float(w @ self.y),
            math.atan2(float(w @ sin_a), float(w @ cos_a)),
        )
        self._carried = (ex, ey, ea, math.cos(ea), math.sin(ea))
        return self.estimate

    def _sin_cos(self) -> tuple[np.ndarray, np.ndarray]:
        """sin and cos of the particles' headings (computed once per change of them)."""
        trig = self._trig
        if trig is None or trig[0] is not self.a:
            trig = self._trig = (self.a, np.sin(self.a), np.cos(self.a))
        return trig[1], trig[2]

    def _move(self, fwd: float, side: float, turn: float, dist: float) -> None:
        n = self.n
        s_trans = 0.03 * dist + 0.0005
        s_rot = 0.03 * abs(turn) + 0.01 * dist + 0.0003
        # one draw for the three noise terms: the same numbers as three draws of n, in order
        noise = self.rng.standard_normal(3 * n)
        n_fwd, n_lat, n_rot = noise[:n], noise[n : 2 * n], noise[2 * n :]
        k = self.k_dist
        f = fwd * k
        f += np.multiply(s_trans, n_fwd, out=n_fwd)
        lat = side * k
        lat += np.multiply(s_trans, n_lat, out=n_lat)
        s, c = self._sin_cos()
        self._trig = None  # the headings change below
        step = c * f
        step -= np.multiply(s, lat, out=n_fwd)
        self.x += step
        np.multiply(s, f, out=step)
        step += np.multiply(c, lat, out=n_fwd)
        self.y += step
        np.multiply(turn, self.k_turn, out=step)
        step -= np.multiply(self.drift, dist, out=n_fwd)
        step += np.multiply(s_rot, n_rot, out=n_rot)
        self.a += step

    def _log_likelihood(self, d: np.ndarray) -> np.ndarray:
        """log(z_hit N(d; 0, sigma) + z_rand) of a distance to the map, unnormalized."""
        return np.log(self.z_hit * np.exp(-d * d * self.inv_2s2) + self.z_rand)

    def _sense(self, ranges: np.ndarray) -> None:
        hit = ranges < self.max_m
        if np.count_nonzero(hit) < 4:
            return
        r = ranges[hit]
        bx = self.laser_x_m + r * self.cos_b[hit]  # end points, body frame
        by = r * self.sin_b[hit]
        like = self._scan_loglike(bx, by)
        self.fit = float(like.max()) / len(r)
        logw = np.log(self.w + 1e-300) + like
        logw -= logw.max()
        w = np.exp(logw)
        self.w = w / w.sum()
        self.updates += 1
        if 1.0 / float(self.w @ self.w) < self.n / 2:
            self._resample()
        self._poor = self._poor + 1 if self.fit < self.lost_below else 0
        if self._poor >= self.lost_after:
            self._recover()
            self._poor = 0

    def _scan_loglike(self, bx: np.ndarray, by: np.ndarray) -> np.ndarray:
        """Each particle's log-likelihood of the end points (bx, by) (body frame).

        The world end points x + c·bx − s·by, y + s·bx + c·by and their cells are those of
        ``LikelihoodField.lookup``, operation by operation, but laid out beams × particles
        in scratch arrays (inner loops of a few hundred, no temporaries); the sum over
        the beams is taken particles × beams, as a plain lookup would."""
        field, n, k = self.field, self.n, len(bx)
        s, c = self._sin_cos()
        bx, by = bx[:, None], by[:, None]
        wx = self._fx[: k * n].reshape(k, n)
        wy = self._fy[: k * n].reshape(k, n)
        tmp = self._ft[: k * n].reshape(k, n)
        np.add(self.x, np.multiply(c, bx, out=wx), out=wx)
        np.subtract(wx, np.multiply(s, by, out=tmp), out=wx)
        np.add(self.y, np.multiply(s, bx, out=wy), out=wy)
        np.add(wy, np.multiply(c, by, out=tmp), out=wy)
        # the cells of lookup: (v - v0) / resolution truncated toward zero, plus a border
        # cell each side; clipping the row to [-1, ny] and the column to [-1, nx] before
        # truncating gives the same integers, and row · (nx + 2) + column + (nx + 3) is
        # exact in floats (a NaN, which lookup would send to the border, becomes an
        # index out of range that take's "clip" sends to the border cell 0)
        res = field.resolution_m
        row = np.divide(np.subtract(wy, field.y0, out=wy), res, out=wy)
        col = np.divide(np.subtract(wx, field.x0, out=wx), res, out=wx)
        np.trunc(np.minimum(np.maximum(row, -1.0, out=row), field.ny, out=row), out=row)
        np.trunc(np.minimum(np.maximum(col, -1.0, out=col), field.nx, out=col), out=col)
        np.multiply(row, field.nx + 2, out=row)
        np.add(row, col, out=row)
        np.add(row, field.nx + 3, out=row)
        cells = self._ci[: k * n].reshape(k, n)
        np.copyto(cells, row, casting="unsafe")
        return np.take(self._loglike, cells.T, mode="clip").sum(axis=1)

    def _recover(self) -> None:
        """Draw ``recovery_fraction`` of the particles anew around the weighted mean
        (weights equal again): the next scans weigh them against the rest."""
        n, rng, w = self.n, self.rng, self.w
        k = max(1, round(self.recovery_fraction * n))
        idx = rng.choice(n, size=k, replace=False)
        ex, ey = float(w @ self.x), float(w @ self.y)
        sin_a, cos_a = self._sin_cos()
        ea = math.atan2(float(w @ sin_a), float(w @ cos_a))
        self._trig = None  # some headings are drawn anew
        s_xy, s_a = self.recovery_sigma
        self.x[idx] = ex + s_xy * rng.standard_normal(k)
        self.y[idx] = ey + s_xy * rng.standard_normal(k)
        self.a[idx] = ea + s_a * rng.standard_normal(k)
        self.w = np.full(n, 1.0 / n)
        self.recoveries += 1

    def _resample(self) -> None:
        """Low-variance resampling (one random offset, evenly spaced pointers)."""
        n = self.n
        pointers = (self.rng.random() + np.arange(n)) / n
        idx = np.minimum(np.searchsorted(np.cumsum(self.w), pointers), n - 1)
        self.x, self.y, self.a = self.x[idx], self.y[idx], self.a[idx]
        # calibration guesses are resampled too, and roughened so they keep adapting
        rough = 0.003 * self.rng.standard_normal((3, n))
        self.k_dist = self.k_dist[idx] + rough[0]
        self.k_turn = self.k_turn[idx] + rough[1]
        self.drift = self.drift[idx] + rough[2]
        self.w = np.full(n, 1.0 / n)
