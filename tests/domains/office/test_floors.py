"""The floor generator: valid arenas with rooms on both sides, the widths asked for."""

from __future__ import annotations

import pytest

from ddp.domains.office.floors import FloorSpec, floor_toml
from ddp.sim.arena import parse_arena
from ddp.sim.world import World

SPECS = [
    FloorSpec(4, 2, 2.4, pillars=2, seed=3),
    FloorSpec(1, 3, 1.8, (0.9, 0.9), seed=7),
    FloorSpec(3, 0, 3.0, (1.2, 1.2), stagger=False, seed=1),
]


@pytest.mark.parametrize("spec", SPECS, ids=lambda s: f"{s.left}l{s.right}r-{s.corridor_m}m")
def test_a_generated_floor_is_a_valid_arena(spec):
    arena = parse_arena(floor_toml(spec), "floor.toml")
    assert len(arena.rooms) == len(arena.doors) == spec.left + spec.right
    assert {d.room for d in arena.doors} == {r.name for r in arena.rooms}
    World(arena)  # the robot fits at the start pose, clear of walls and pillars
    xs = [x for x, _ in arena.corridor]
    assert max(xs) - min(xs) == pytest.approx(spec.corridor_m)
    left = [d for d in arena.doors if d.jambs[0][0] == 0.0]
    right = [d for d in arena.doors if d.jambs[0][0] == pytest.approx(spec.corridor_m)]
    assert (len(left), len(right)) == (spec.left, spec.right)
    lo, hi = spec.door_m
    assert all(lo - 1e-3 <= d.width_m <= hi + 1e-3 for d in arena.doors)
    for door in arena.doors:  # each door leads from the corridor into its own room
        (x0, y0), (x1, y1) = door.jambs
        cy = (y0 + y1) / 2
        inside = -0.3 if door in left else spec.corridor_m + 0.3
        assert arena.region(inside, cy) == door.room
    assert len(arena.obstacles) <= spec.pillars


def test_the_seed_fixes_the_floor_and_changes_it():
    assert floor_toml(FloorSpec(seed=5)) == floor_toml(FloorSpec(seed=5))
    assert floor_toml(FloorSpec(seed=5)) != floor_toml(FloorSpec(seed=6))


@pytest.mark.parametrize(
    ("spec", "message"),
    [
        (FloorSpec(0, 0), "at least one room"),
        (FloorSpec(corridor_m=5.0), "corridor width"),
        (FloorSpec(door_m=(0.5, 0.6)), "door widths"),
    ],
)
def test_impossible_floors_are_refused(spec, message):
    with pytest.raises(ValueError, match=message):
        floor_toml(spec)
