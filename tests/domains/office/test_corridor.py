"""Corridor localization: InCorridor only when the pose estimate comes back well inside."""

from ddp.domains.office.corridor import RegionLocalizer

CORRIDOR = [(0.0, 0.0), (2.2, 0.0), (2.2, 16.0), (0.0, 16.0)]


def test_reentering_the_corridor_is_reported_once() -> None:
    loc = RegionLocalizer(CORRIDOR, margin_m=0.3)
    assert loc.update((0.75, 0.6)) is False  # starts inside: nothing new
    assert loc.update((0.1, 8.4)) is False
    assert loc.update((-0.5, 8.4)) is False  # into a room: not for localization to say
    assert loc.update((0.2, 8.4)) is False  # back, but not well inside yet
    assert loc.update((0.35, 8.4)) is True
    assert loc.update((0.8, 8.4)) is False  # once
    assert loc.update((-0.2, 8.4)) is False
    assert loc.update((0.4, 8.4)) is True


def test_starting_in_a_room() -> None:
    loc = RegionLocalizer(CORRIDOR)
    assert loc.update((-1.5, 3.95)) is False
    assert loc.update((0.5, 3.95)) is True
