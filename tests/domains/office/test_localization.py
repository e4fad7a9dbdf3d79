"""At(door) from a pose estimate, with hysteresis; applied to a belief base by a hook."""

from __future__ import annotations

from pathlib import Path

import pytest

from ddp.beliefbase import BeliefBase, Source
from ddp.domains.office.localization import Door, DoorLocalizer, OfficeLocalization
from ddp.executive.localization import LocalizationHook

OFFICE_RULES = Path(__file__).resolve().parents[3] / "domains" / "pddl" / "office" / "beliefs.lp"

DOORS = [Door("doora", "rooma", 0.0, 0.0), Door("doorb", "roomb", 3.0, 0.0)]


def kinds(changes):
    return [(c.kind, str(c.atom)) for c in changes]


def test_enter_and_exit_radius_give_hysteresis():
    loc = DoorLocalizer(DOORS, enter_radius_m=0.5, exit_radius_m=0.8)
    assert loc.update((1.0, 0.0)) == []
    assert kinds(loc.update((0.45, 0.0))) == [("assert", "At(doora)")]
    assert loc.update((0.7, 0.0)) == []  # between the radii: still at the door
    assert loc.update((0.3, 0.1)) == []  # no repeated assertion
    assert kinds(loc.update((0.85, 0.0))) == [("retract", "At(doora)")]
    assert loc.update((0.7, 0.0)) == []  # outside the enter radius: not at the door again


def test_nearer_door_takes_over():
    loc = DoorLocalizer([Door("d1", "r1", 0.0, 0.0), Door("d2", "r2", 0.6, 0.0)], 0.5, 0.8)
    loc.update((0.1, 0.0))
    assert kinds(loc.update((0.55, 0.0))) == [("retract", "At(d1)"), ("assert", "At(d2)")]


def test_bad_radii():
    with pytest.raises(ValueError):
        DoorLocalizer(DOORS, enter_radius_m=1.0, exit_radius_m=0.5)


class _LoopState:
    def __init__(self, pose):
        self.odometry_pose = pose
        self.readings = None  # no laser: the office localization uses the odometry as is
        self.emitted = []

    def emit(self, event):
        self.emitted.append(event)


def test_hook_updates_the_belief_base_from_the_odometry_pose():
    base = BeliefBase([OFFICE_RULES])
    localization = OfficeLocalization(DOORS, (0.5, 0.8), corridor=None)
    hook = LocalizationHook(base, localization)
    base.seed(localization.static_facts(), 0.0, Source("domain"))
    for tick, x in enumerate([2.0, 2.6, 2.9, 3.0, 3.5, 4.0]):
        hook.on_tick(tick, tick / 40, _LoopState((x, 0.0, 0.0)))
    seen = hook.events
    facts = [(e.event, e.fact) for e in seen]
    assert facts == [
        ("asserted", "At(doorb)"),
        ("accepted", "CloseTo(roomb)"),
        ("retracted", "At(doorb)"),
        ("retracted", "CloseTo(roomb)"),
    ]
    assert seen[0].source.kind == "localization" and seen[0].source.detail["door"] == "doorb"
    assert seen[0].time == pytest.approx(1 / 40)  # x = 2.6 is 0.4 m from doorb


def test_hook_emits_to_the_loop_and_seeds_the_doors():
    base = BeliefBase([OFFICE_RULES])
    localization = OfficeLocalization(DOORS, (0.5, 0.8), corridor=None)
    hook = LocalizationHook(base, localization, seed_static=True)
    state = _LoopState((0.2, 0.0, 0.0))
    hook.on_start(state)
    hook.on_tick(1, 0.025, state)
    facts = [(e["event"], e["fact"]) for e in state.emitted]
    assert facts == [
        ("asserted", "DoorOf(doora, rooma)"),
        ("asserted", "DoorOf(doorb, roomb)"),
        ("asserted", "At(doora)"),
        ("accepted", "CloseTo(rooma)"),
    ]
    assert state.emitted[2]["source"]["kind"] == "localization"
