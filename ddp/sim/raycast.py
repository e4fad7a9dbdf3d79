"""Vectorized ray casting against wall edges and round obstacles (numpy, all rays at once).

All rays of a tick are intersected with the wall edges in a few matrix products (rays ×
edges at once) instead of one pymunk ``segment_query_first`` per beam; the set of edges
a ray can hit first (near enough, facing the robot) is refreshed every few ticks.
``benchmarks/sim_loop.py`` measures both ways.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from typing import NamedTuple

import numpy as np

from ddp.sim.arena import Arena, Obstacle, Wall

EDGE_TOL = 1e-9  # a ray through an edge's end point (a corner) hits it


def wall_edges(walls: Iterable[Wall]) -> np.ndarray:
    """The four edges of each wall's rectangle as rows (ax, ay, bx, by)."""
    rows = []
    for w in walls:
        (x1, y1), (x2, y2) = w.start, w.end
        length = math.hypot(x2 - x1, y2 - y1)
        ux, uy = (x2 - x1) / length, (y2 - y1) / length
        h = w.thickness_m / 2
        nx, ny = -uy * h, ux * h
        c = [(x1 + nx, y1 + ny), (x2 + nx, y2 + ny), (x2 - nx, y2 - ny), (x1 - nx, y1 - ny)]
        for k in range(4):
            a, b = c[k], c[(k + 1) % 4]
            rows.append((a[0], a[1], b[0], b[1]))
    return np.asarray(rows, dtype=float).reshape(-1, 4)


class Visible(NamedTuple):
    """Edges and circles that rays from near a point can hit first, prepared for ``cast``."""

    p: np.ndarray  # 2M x 2: rows (ey, -ex) then (-ay, ax), one pair per edge
    c: np.ndarray  # M x 1: a x e
    m: int  # number of edges
    circles: np.ndarray  # K x 2 centres
    cc: np.ndarray  # K x 1: |c|^2 - r^2


class RayCaster:
    """Casts batches of rays against fixed wall edges and circles.

    ``cast(ox, oy, dx, dy, max_range, visible)`` takes per-ray origins and unit
    directions (1-D arrays) and returns the distance to the first hit, or ``max_range``
    for a miss.
    """

    def __init__(self, edges: np.ndarray, circles: np.ndarray) -> None:
        edges = np.asarray(edges, dtype=float).reshape(-1, 4)
        circles = np.asarray(circles, dtype=float).reshape(-1, 3)
        self.ax = edges[:, 0].copy()
        self.ay = edges[:, 1].copy()
        self.bx = edges[:, 2].copy()
        self.by = edges[:, 3].copy()
        self.ex = self.bx - self.ax
        self.ey = self.by - self.ay
        self.len2 = self.ex**2 + self.ey**2
        # outward normals: edges come in rectangles of four, so face away from its centre
        nx, ny = self.ey.copy(), -self.ex.copy()
        self.closed = bool(len(edges)) and len(edges) % 4 == 0
        if self.closed:
            cx = edges[:, 0].reshape(-1, 4).mean(axis=1).repeat(4)
            cy = edges[:, 1].reshape(-1, 4).mean(axis=1).repeat(4)
            flip = nx * (self.ax + self.ex / 2 - cx) + ny * (self.ay + self.ey / 2 - cy) < 0
            nx[flip] *= -1
            ny[flip] *= -1
        norm = np.hypot(nx, ny) if len(nx) else nx
        self.nx, self.ny = nx / norm, ny / norm
        self.cx = circles[:, 0].copy()
        self.cy = circles[:, 1].copy()
        self.cr = circles[:, 2].copy()
        self.r2 = self.cr**2

    @classmethod
    def for_arena(cls, arena: Arena, extra_walls: Iterable[Wall] = ()) -> RayCaster:
        return cls.for_obstacles(list(arena.walls) + list(extra_walls), arena.obstacles)

    @classmethod
    def for_obstacles(cls, walls: Iterable[Wall], obstacles: Iterable[Obstacle]) -> RayCaster:
        circles = [(o.center[0], o.center[1], o.radius_m) for o in obstacles]
        return cls(wall_edges(walls), np.asarray(circles, dtype=float).reshape(-1, 3))

    def visible(self, x: float, y: float, reach_m: float, margin_m: float = 0.0) -> Visible:
        """What rays of length ``reach_m`` from within ``margin_m`` of (x, y) can hit first.

        Drops edges and circles out of reach and edges facing away (a ray enters a closed
        wall rectangle through a face turned toward it).
        """
        px, py = x - self.ax, y - self.ay
        s = px * self.ex
        s += py * self.ey
        s /= self.len2
        np.minimum(np.maximum(s, 0.0, out=s), 1.0, out=s)  # np.clip, without its overhead
        qx, qy = px - s * self.ex, py - s * self.ey
        reach = reach_m + margin_m
        keep = qx * qx + qy * qy < reach * reach
        if self.closed:
            keep &= px * self.nx + py * self.ny > -margin_m
        near = (np.hypot(self.cx - x, self.cy - y) < reach + self.cr).nonzero()[0]
        return self._prepare(keep.nonzero()[0], near)

    def everything(self) -> Visible:
        """All edges and circles, no culling."""
        return self._prepare(np.arange(len(self.ax)), np.arange(len(self.cx)))

    def _prepare(self, i: np.ndarray, near: np.ndarray) -> Visible:
        ex, ey, ax, ay = self.ex[i], self.ey[i], self.ax[i], self.ay[i]
        cx, cy = self.cx[near], self.cy[near]
        m = len(i)
        p = np.empty((2 * m, 2))
        p[:m, 0], p[:m, 1], p[m:, 0], p[m:, 1] = ey, -ex, -ay, ax
        circles = np.empty((len(near), 2))
        circles[:, 0], circles[:, 1] = cx, cy
        return Visible(
            p,
            (ax * ey - ay * ex)[:, None],
            m,
            circles,
            (cx * cx + cy * cy - self.r2[near])[:, None],
        )

    def cast(
        self,
        origins: np.ndarray,
        directions: np.ndarray,
        max_range: np.ndarray | float,
        visible: Visible | None = None,
    ) -> np.ndarray:
        """Distance along each ray to its first hit, ``max_range`` if none.

        ``origins`` and ``directions`` are 2 x N (rows x and y; directions unit length).
        With d a ray direction, o its origin and e = b - a an edge, the hit lies at
        t = (a - o) x e / (d x e) along the ray and u = (a - o) x d / (d x e) along the
        edge; every cross product is one matrix product over all edges and rays.
        """
        vis = visible if visible is not None else self.everything()
        n = origins.shape[1]
        best = np.empty(n)
        best[...] = max_range
        dx, dy = directions[0], directions[1]
        ox, oy = origins[0], origins[1]
        if vis.m:
            # a few dozen edges by a hundred rays: numpy's per-call overhead counts, so
            # the arrays are worked on in place
            m = vis.m
            q = vis.p @ directions  # rows 0..m-1: d x e; rows m..: a x d
            denom = q[:m]
            denom[denom == 0.0] = 1e-300  # parallel: t and u become huge, no hit
            inv = np.divide(1.0, denom, out=denom)
            t = np.subtract(vis.c, vis.p[:m] @ origins)
            t *= inv
            cross = ox * dy
            cross -= oy * dx
            u = np.subtract(q[m:], cross, out=q[m:])
            u *= inv
            miss = u < -EDGE_TOL
            miss |= u > 1.0 + EDGE_TOL
            miss |= t <= 0.0
            np.copyto(t, np.inf, where=miss)
            np.minimum(best, t.min(axis=0), out=best)
        if len(vis.circles):
            # |o + t d - c|^2 = r^2  ->  t^2 + 2 b t + cc' = 0 with b = d.(o - c)
            b = (ox * dx + oy * dy) - vis.circles @ directions
            cc = (ox * ox + oy * oy) - 2.0 * (vis.circles @ origins) + vis.cc
            disc = b * b - cc
            t = -b - np.sqrt(np.maximum(disc, 0.0))
            t[(disc < 0.0) | (t <= 0.0)] = np.inf
            np.minimum(best, t.min(axis=0), out=best)
        return best


def cast_reference(
    caster: RayCaster, origins: np.ndarray, directions: np.ndarray, max_range: float
) -> np.ndarray:
    """Plain per-ray, per-edge intersection (for tests): the same answer, slowly."""
    ox, oy = origins
    dx, dy = directions
    out = np.full(len(ox), float(max_range))
    for i in range(len(ox)):
        for j in range(len(caster.ax)):
            den = dx[i] * caster.ey[j] - dy[i] * caster.ex[j]
            if den == 0:
                continue
            aox, aoy = caster.ax[j] - ox[i], caster.ay[j] - oy[i]
            t = (aox * caster.ey[j] - aoy * caster.ex[j]) / den
            u = (aox * dy[i] - aoy * dx[i]) / den
            if -EDGE_TOL <= u <= 1 + EDGE_TOL and 0 < t < out[i]:
                out[i] = t
        for k in range(len(caster.cx)):
            fx, fy = ox[i] - caster.cx[k], oy[i] - caster.cy[k]
            b = fx * dx[i] + fy * dy[i]
            disc = b * b - (fx * fx + fy * fy - caster.r2[k])
            if disc >= 0:
                t = -b - math.sqrt(disc)
                if 0 < t < out[i]:
                    out[i] = t
    return out
