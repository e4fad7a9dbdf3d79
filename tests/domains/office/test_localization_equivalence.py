"""Door and region localization skip the tests while the pose has not moved far enough to
change anything: along random walks they decide exactly as testing every tick does."""

from __future__ import annotations

import numpy as np
import pytest

from ddp.domains.office.corridor import RegionLocalizer, segment_distance
from ddp.domains.office.localization import Door, DoorLocalizer
from ddp.sim.arena import point_in_polygon


class EveryTickRegion:
    """The region test done in full on every tick (the reference)."""

    def __init__(self, polygon, margin_m, openings=None):
        self.polygon, self.margin_m, self.openings = polygon, margin_m, openings
        self.inside = None

    def _inside(self, x, y):
        return point_in_polygon(x, y, self.polygon)

    def _well_inside(self, x, y):
        m = self.margin_m
        if self.openings is not None:
            return self._inside(x, y) and all(segment_distance(x, y, s) >= m for s in self.openings)
        probes = ((x, y), (x + m, y), (x - m, y), (x, y + m), (x, y - m))
        return all(point_in_polygon(px, py, self.polygon) for px, py in probes)

    def update(self, pose):
        x, y = pose[0], pose[1]
        if self.inside is None or self.inside:
            self.inside = self._inside(x, y)
            return False
        if self._well_inside(x, y):
            self.inside = True
            return True
        return False


def every_tick_doors(xy, enter, exit_, pose, current):
    """The door test done in full (the reference): the changes and the new current door."""
    d = np.hypot(xy[:, 0] - pose[0], xy[:, 1] - pose[1])
    nearest = int(np.argmin(d))
    out = []
    if current is not None and d[current] > exit_:
        out.append(("retract", current, float(d[current])))
        current = None
    if d[nearest] <= enter and nearest != current:
        if current is not None:
            out.append(("retract", current, float(d[current])))
        out.append(("assert", nearest, float(d[nearest])))
        current = nearest
    return out, current


def walk(rng, n, lo, hi):
    """A robot-like walk (up to 2.5 cm a tick) with the odd jump (a relocalization)."""
    p = rng.uniform(lo, hi)
    heading = rng.uniform(-np.pi, np.pi)
    for _ in range(n):
        if rng.random() < 0.01:
            p = rng.uniform(lo, hi)
        heading += rng.normal(0.0, 0.3)
        p = np.clip(
            p + rng.uniform(0.0, 0.025) * np.array([np.cos(heading), np.sin(heading)]), lo, hi
        )
        yield (float(p[0]), float(p[1]), 0.0)


ROOM = [(-4.0, 0.0), (0.0, 0.0), (0.0, 4.5), (-4.0, 4.5)]
ELL = [(0.0, 0.0), (3.0, 0.0), (3.0, 1.0), (1.0, 1.0), (1.0, 3.0), (0.0, 3.0)]
DOOR = ((0.0, 1.5), (0.0, 2.5))


@pytest.mark.parametrize(
    ("polygon", "margin", "openings"),
    [
        (ROOM, 0.5, [DOOR]),
        (ROOM, 0.3, None),
        (ELL, 0.2, None),
        (ELL, 0.4, [((1.0, 1.0), (3.0, 1.0))]),
    ],
)
@pytest.mark.parametrize("seed", range(4))
def test_regions_decide_as_every_tick(polygon, margin, openings, seed):
    rng = np.random.default_rng(seed)
    fast = RegionLocalizer(polygon, margin, openings)
    ref = EveryTickRegion(polygon, margin, openings)
    lo, hi = np.array([-5.0, -1.0]), np.array([4.0, 5.5])
    tested = 0
    for pose in walk(rng, 20000, lo, hi):
        anchor = fast._anchor
        assert fast.update(pose) == ref.update(pose)
        assert bool(fast.inside) == bool(ref.inside)
        tested += fast._anchor is not anchor
    assert tested < 20000 / 4  # most ticks skip the test


@pytest.mark.parametrize("seed", range(4))
def test_doors_decide_as_every_tick(seed):
    rng = np.random.default_rng(seed)
    doors = [
        Door(f"d{k}", f"r{k}", float(x), float(y))
        for k, (x, y) in enumerate(rng.uniform(0, 6, (5, 2)))
    ]
    loc = DoorLocalizer(doors, 0.6, 0.9)
    xy = np.array([[d.x, d.y] for d in doors])
    current = None
    changes = 0
    for pose in walk(rng, 20000, np.array([-1.0, -1.0]), np.array([7.0, 7.0])):
        want, current = every_tick_doors(xy, 0.6, 0.9, pose, current)
        got = [(c.kind, int(c.door[1:]), c.distance_m) for c in loc.update(pose)]
        assert got == want
        assert loc.current == current
        changes += len(got)
    assert changes > 10  # the walk did come to doors


def test_office_localization_decides_as_every_tick():
    """The whole office localization on the shipped floor (doors, corridor, rooms) along a
    walk through it: the same beliefs, on the same ticks, as every test done in full."""
    from pathlib import Path

    from ddp.domains.office.localization import OfficeLocalization
    from ddp.sim.arena import load_arena

    plan = load_arena(Path(__file__).resolve().parents[3] / "examples" / "office" / "floor.toml")
    doors = [Door.from_arena(d) for d in plan.doors]
    rooms = [(r.name, r.polygon) for r in plan.rooms]
    openings = {r.name: [d.jambs for d in plan.doors if d.room == r.name] for r in plan.rooms}
    loc = OfficeLocalization(doors, (1.3, 1.6), plan.corridor, 0.3, None, rooms, 0.5, openings)
    corridor = EveryTickRegion(plan.corridor, 0.3)
    regions = [(name, EveryTickRegion(poly, 0.5, openings[name])) for name, poly in rooms]
    xy = np.array([[d.x, d.y] for d in doors])
    current = None
    rng = np.random.default_rng(5)
    xs = [p[0] for r in plan.rooms for p in r.polygon]
    ys = [p[1] for r in plan.rooms for p in r.polygon]
    lo, hi = np.array([min(xs), min(ys)]), np.array([max(xs), max(ys)])
    evaluated = beliefs = 0
    for pose in walk(rng, 30000, lo, hi):
        anchor = loc._anchor
        got = [(c.kind, str(c.atom)) for c in loc.update(pose)]
        beliefs += len(got)
        evaluated += loc._anchor is not anchor
        changes, current = every_tick_doors(xy, 1.3, 1.6, pose, current)
        want = [(kind, f"At({doors[i].name})") for kind, i, _ in changes]
        if corridor.update(pose):
            want.append(("assert", "InCorridor"))
        want += [("assert", f"InRoom({name})") for name, region in regions if region.update(pose)]
        assert got == want
    assert beliefs > 100  # the walk went through doors, rooms and the corridor
    assert evaluated < 30000 / 4  # most ticks test nothing
