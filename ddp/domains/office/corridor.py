"""Localization of regions: ``InCorridor`` (or ``InRoom(room)``) when the pose estimate
comes (back) well inside the corridor (or a room).

A belief source like door localization, from the pose estimate (never ground truth):
when the estimate moves from outside a region's polygon to well inside it (every point
within ``margin_m`` of the pose is inside), the robot is believed to be there again —
which, by the belief base's rules, ends being anywhere else. Nothing is said when the
estimate leaves a region. Rooms are watched only with a corrected estimate (Monte Carlo
localization) and a deep margin, so that the chronicles recognize an entry first and the
estimate catches a room entered by mistake.
"""

from __future__ import annotations

from collections.abc import Sequence

from ddp.sim.arena import point_in_polygon

Point = tuple[float, float]


class RegionLocalizer:
    """``update(pose)`` is True on the tick the estimate comes (back) well inside the region
    (the corridor, or a room), after having been outside it."""

    def __init__(self, polygon: Sequence[Point], margin_m: float = 0.3) -> None:
        self.polygon = [tuple(p) for p in polygon]
        self.margin_m = margin_m
        self.inside: bool | None = None  # unknown until the first pose
        xs, ys = [p[0] for p in self.polygon], [p[1] for p in self.polygon]
        self.box = (min(xs) + margin_m, min(ys) + margin_m, max(xs) - margin_m, max(ys) - margin_m)

    def _well_inside(self, x: float, y: float) -> bool:
        x0, y0, x1, y1 = self.box
        if not (x0 <= x <= x1 and y0 <= y <= y1):  # cheap: outside the shrunk bounding box
            return False
        m = self.margin_m
        probes = ((x, y), (x + m, y), (x - m, y), (x, y + m), (x, y - m))
        return all(point_in_polygon(px, py, self.polygon) for px, py in probes)

    def update(self, pose_world: Sequence[float]) -> bool:
        x, y = float(pose_world[0]), float(pose_world[1])
        if self.inside is None:
            self.inside = point_in_polygon(x, y, self.polygon)
            return False
        if self.inside:
            self.inside = point_in_polygon(x, y, self.polygon)
            return False
        if self._well_inside(x, y):
            self.inside = True
            return True
        return False
