"""Localization of regions: ``InCorridor`` (or ``InRoom(room)``) when the pose estimate
comes (back) well inside the corridor (or a room).

A belief source like door localization, from the pose estimate (never ground truth):
when the estimate moves from outside a region's polygon to well inside it, the robot is
believed to be there again — which, by the belief base's rules, ends being anywhere else.
Nothing is said when the estimate leaves a region. "Well inside" is ``margin_m`` deep:
with ``openings`` (the room's doors), at least ``margin_m`` from every opening (the robot
can only have come in through one; walls need no margin, nothing passes them); without,
every point within ``margin_m`` of the pose is inside the polygon. Rooms are watched only
with a corrected estimate (Monte Carlo localization).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from ddp.sim.arena import point_in_polygon

Point = tuple[float, float]
Segment = tuple[Point, Point]


def segment_distance(x: float, y: float, segment: Segment) -> float:
    """Distance (m) from the point to the segment.

    >>> segment_distance(1.0, 1.0, ((0.0, 0.0), (0.0, 2.0)))
    1.0
    >>> segment_distance(0.0, 3.0, ((0.0, 0.0), (0.0, 2.0)))
    1.0
    """
    (ax, ay), (bx, by) = segment
    dx, dy = bx - ax, by - ay
    length2 = dx * dx + dy * dy
    t = 0.0 if length2 == 0 else max(0.0, min(1.0, ((x - ax) * dx + (y - ay) * dy) / length2))
    return math.hypot(x - (ax + t * dx), y - (ay + t * dy))


class RegionLocalizer:
    """``update(pose)`` is True on the tick the estimate comes (back) well inside the region
    (the corridor, or a room), after having been outside it."""

    def __init__(
        self,
        polygon: Sequence[Point],
        margin_m: float = 0.3,
        openings: Sequence[Segment] | None = None,
    ) -> None:
        self.polygon = [tuple(p) for p in polygon]
        self.margin_m = margin_m
        self.openings = None if openings is None else [tuple(map(tuple, s)) for s in openings]
        self.inside: bool | None = None  # unknown until the first pose
        xs, ys = [p[0] for p in self.polygon], [p[1] for p in self.polygon]
        self.bounds = (min(xs), min(ys), max(xs), max(ys))
        self.box = (min(xs) + margin_m, min(ys) + margin_m, max(xs) - margin_m, max(ys) - margin_m)

    def _inside(self, x: float, y: float) -> bool:
        x0, y0, x1, y1 = self.bounds  # cheap first: most regions are far from the robot
        return x0 <= x <= x1 and y0 <= y <= y1 and point_in_polygon(x, y, self.polygon)

    def _well_inside(self, x: float, y: float) -> bool:
        m = self.margin_m
        if self.openings is not None:
            return self._inside(x, y) and all(segment_distance(x, y, s) >= m for s in self.openings)
        x0, y0, x1, y1 = self.box
        if not (x0 <= x <= x1 and y0 <= y <= y1):  # cheap: outside the shrunk bounding box
            return False
        probes = ((x, y), (x + m, y), (x - m, y), (x, y + m), (x, y - m))
        return all(point_in_polygon(px, py, self.polygon) for px, py in probes)

    def update(self, pose_world: Sequence[float]) -> bool:
        x, y = float(pose_world[0]), float(pose_world[1])
        if self.inside is None or self.inside:
            self.inside = self._inside(x, y)
            return False
        if self._well_inside(x, y):
            self.inside = True
            return True
        return False
