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

Every tick asks every region, but the answer rarely changes: after each test a region
knows how far the pose may move before any test could come out otherwise (the distance
to its polygon's edges, to the margin, to its bounding box), and until the pose has
moved that far an update is one ``hypot``.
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


SLACK_TOLERANCE_M = 1e-9  # far above the rounding of a distance of a few metres


def _box_distance(x: float, y: float, box: tuple[float, float, float, float]) -> float:
    """Distance (m) from the point to the rectangle (x0, y0, x1, y1); 0 inside it."""
    x0, y0, x1, y1 = box
    return math.hypot(max(x0 - x, 0.0, x - x1), max(y0 - y, 0.0, y - y1))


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
        n = len(self.polygon)
        self._edges = [(self.polygon[i - 1], self.polygon[i]) for i in range(n)]
        m = margin_m
        self._probes = ((0.0, 0.0), (m, 0.0), (-m, 0.0), (0.0, m), (0.0, -m))
        # no test can come out otherwise while the pose is within _slack_m of _anchor
        self._anchor: Point | None = None
        self._slack_m = 0.0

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

    def _edge_distance(self, x: float, y: float) -> float:
        """Distance from the point to the polygon's edges: its side of them holds that far."""
        return min(segment_distance(x, y, e) for e in self._edges)

    def _not_well_inside_slack(self, x: float, y: float) -> float:
        """How far from a pose inside the polygon but not well inside it the pose may move
        and still not be well inside (a door, a probe or the shrunk box stays in the way)."""
        m = self.margin_m
        if self.openings is not None:
            return max((m - segment_distance(x, y, s) for s in self.openings), default=0.0)
        slack = _box_distance(x, y, self.box)
        for dx, dy in self._probes:
            px, py = x + dx, y + dy
            if not point_in_polygon(px, py, self.polygon):
                slack = max(slack, self._edge_distance(px, py))
        return slack

    def slack_from(self, x: float, y: float) -> float:
        """How far the pose may move from (x, y) before an update could change anything."""
        if self._anchor is None:
            return -math.inf
        return self._slack_m - math.hypot(x - self._anchor[0], y - self._anchor[1])

    def update(self, pose_world: Sequence[float]) -> bool:
        x, y = float(pose_world[0]), float(pose_world[1])
        anchor = self._anchor
        if anchor is not None and math.hypot(x - anchor[0], y - anchor[1]) < self._slack_m:
            return False  # nothing can have changed
        self._anchor = (x, y)
        off = _box_distance(x, y, self.bounds)
        if off > 0.0:  # most regions: far off, and outside until the pose gets here
            self.inside = False
            self._slack_m = off - SLACK_TOLERANCE_M
            return False
        came = False
        if self.inside is None or self.inside:
            self.inside = self._inside(x, y)
        elif self._well_inside(x, y):
            self.inside = came = True
        if self.inside or not point_in_polygon(x, y, self.polygon):
            slack = self._edge_distance(x, y)  # inside stays inside, outside outside
        else:
            slack = self._not_well_inside_slack(x, y)
        self._slack_m = slack - SLACK_TOLERANCE_M
        return came
