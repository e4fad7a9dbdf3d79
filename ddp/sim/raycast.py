"""Vectorized ray casting against wall edges and round obstacles (numpy, all rays at once).

Rays are cast against every edge of every wall rectangle and every circle in one batch of
array operations; on the project's arenas this is several times faster than one pymunk
``segment_query_first`` per beam (see ``benchmarks/sim_loop.py``).
"""

from __future__ import annotations

import math
from collections.abc import Iterable

import numpy as np

from ddp.sim.arena import Arena, Obstacle, Wall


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


class RayCaster:
    """Casts batches of rays against fixed segments and circles.

    ``cast(ox, oy, dx, dy, max_range)`` takes per-ray origins and unit directions (1-D
    arrays) and returns the distance to the first hit, or ``max_range`` for a miss.
    """

    def __init__(self, edges: np.ndarray, circles: np.ndarray) -> None:
        self.ax = edges[:, 0].copy()
        self.ay = edges[:, 1].copy()
        self.bx = edges[:, 2].copy()
        self.by = edges[:, 3].copy()
        self.ex = edges[:, 2] - edges[:, 0]
        self.ey = edges[:, 3] - edges[:, 1]
        self.len2 = self.ex**2 + self.ey**2
        # outward normals: edges come in rectangles of four, so face away from its centre
        nx, ny = self.ey.copy(), -self.ex.copy()
        if len(edges) % 4 == 0 and len(edges):
            cx = edges[:, 0].reshape(-1, 4).mean(axis=1).repeat(4)
            cy = edges[:, 1].reshape(-1, 4).mean(axis=1).repeat(4)
            flip = nx * (self.ax + self.ex / 2 - cx) + ny * (self.ay + self.ey / 2 - cy) < 0
            nx[flip] *= -1
            ny[flip] *= -1
            self.closed = True
        else:
            self.closed = False
        norm = np.hypot(nx, ny)
        self.nx, self.ny = nx / norm, ny / norm
        self.cx = circles[:, 0].copy() if len(circles) else np.zeros(0)
        self.cy = circles[:, 1].copy() if len(circles) else np.zeros(0)
        self.cr = circles[:, 2].copy() if len(circles) else np.zeros(0)
        self.r2 = self.cr**2

    @classmethod
    def for_arena(cls, arena: Arena, extra_walls: Iterable[Wall] = ()) -> RayCaster:
        edges = wall_edges(list(arena.walls) + list(extra_walls))
        circles = np.asarray(
            [(o.center[0], o.center[1], o.radius_m) for o in arena.obstacles], dtype=float
        ).reshape(-1, 3)
        return cls(edges, circles)

    @classmethod
    def for_obstacles(cls, walls: Iterable[Wall], obstacles: Iterable[Obstacle]) -> RayCaster:
        circles = np.asarray(
            [(o.center[0], o.center[1], o.radius_m) for o in obstacles], dtype=float
        ).reshape(-1, 3)
        return cls(wall_edges(walls), circles)

    def cast(
        self,
        ox: np.ndarray,
        oy: np.ndarray,
        dx: np.ndarray,
        dy: np.ndarray,
        max_range: np.ndarray | float,
        edges: np.ndarray | None = None,
    ) -> np.ndarray:
        """Rays with their own origins, against all edges or the given edge indices."""
        best = np.array(np.broadcast_to(max_range, ox.shape), dtype=float)
        idx = np.arange(len(self.ax)) if edges is None else edges
        if len(idx):
            ex = self.ex[idx]
            ey = self.ey[idx]
            aox = self.ax[idx] - ox[:, None]
            aoy = self.ay[idx] - oy[:, None]
            dxc = dx[:, None]
            dyc = dy[:, None]
            denom = dxc * ey - dyc * ex
            denom[denom == 0.0] = 1e-300  # parallel: u and t become huge, no hit
            inv = 1.0 / denom
            t = (aox * ey - aoy * ex) * inv
            u = (aox * dyc - aoy * dxc) * inv
            t[(u < 0.0) | (u > 1.0) | (t <= 0.0)] = np.inf
            np.minimum(best, t.min(axis=1), out=best)
        if len(self.cx):
            fx = ox[:, None] - self.cx
            fy = oy[:, None] - self.cy
            b = fx * dx[:, None] + fy * dy[:, None]
            c = fx * fx + fy * fy - self.r2
            disc = b * b - c
            t = -b - np.sqrt(np.maximum(disc, 0.0))
            t[(disc < 0.0) | (t <= 0.0)] = np.inf
            np.minimum(best, t.min(axis=1), out=best)
        return best

    def visible(
        self,
        x: float,
        y: float,
        reach_m: float,
        hx: float = 0.0,
        hy: float = 0.0,
        margin_m: float = 0.0,
    ) -> np.ndarray:
        """Indices of edges that can be the first hit of a ray from (x, y) within reach.

        Drops edges farther than ``reach_m``, edges facing away from the origin (a ray
        enters a closed wall rectangle through a face turned toward it) and, when a
        heading (hx, hy) is given, edges wholly behind it (the fan covers ±90°). With
        ``margin_m`` > 0 the set stays valid for ray origins within that distance of (x, y).
        """
        px, py = x - self.ax, y - self.ay
        s = np.clip((px * self.ex + py * self.ey) / self.len2, 0.0, 1.0)
        qx, qy = px - s * self.ex, py - s * self.ey
        reach = reach_m + margin_m
        keep = qx * qx + qy * qy < reach * reach
        if self.closed:
            keep &= px * self.nx + py * self.ny > -margin_m
        if hx or hy:
            keep &= ((self.ax - x) * hx + (self.ay - y) * hy > 0.0) | (
                (self.bx - x) * hx + (self.by - y) * hy > 0.0
            )
        return np.flatnonzero(keep)

    def fan(
        self,
        x: float,
        y: float,
        dx: np.ndarray,
        dy: np.ndarray,
        max_range: float,
        hx: float = 0.0,
        hy: float = 0.0,
    ) -> np.ndarray:
        """Rays from one origin (a laser scan): cull edges first, then intersect."""
        idx = self.visible(x, y, max_range, hx, hy)
        best = np.full(dx.shape, max_range)
        if len(idx):
            aox = self.ax[idx] - x
            aoy = self.ay[idx] - y
            ex = self.ex[idx]
            ey = self.ey[idx]
            dxc = dx[:, None]
            dyc = dy[:, None]
            denom = dxc * ey - dyc * ex
            denom[denom == 0.0] = 1e-300  # parallel: u and t become huge, no hit
            inv = 1.0 / denom
            t = (aox * ey - aoy * ex) * inv
            u = (aox * dyc - aoy * dxc) * inv
            t[(u < 0.0) | (u > 1.0) | (t <= 0.0)] = np.inf
            np.minimum(best, t.min(axis=1), out=best)
        if len(self.cx):
            near = np.flatnonzero(np.hypot(self.cx - x, self.cy - y) < max_range + self.cr)
            if len(near):
                fx = x - self.cx[near]
                fy = y - self.cy[near]
                b = fx * dx[:, None] + fy * dy[:, None]
                c = fx * fx + fy * fy - self.r2[near]
                disc = b * b - c
                t = -b - np.sqrt(np.maximum(disc, 0.0))
                t[(disc < 0.0) | (t <= 0.0)] = np.inf
                np.minimum(best, t.min(axis=1), out=best)
        return best
