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


ROOM = [(-4.0, 0.0), (0.0, 0.0), (0.0, 4.5), (-4.0, 4.5)]
DOOR = ((0.0, 1.5), (0.0, 2.5))


def test_a_room_is_entered_once_past_its_door_by_the_margin() -> None:
    loc = RegionLocalizer(ROOM, margin_m=0.5, openings=[DOOR])
    assert loc.update((0.6, 2.0)) is False  # in the corridor
    assert loc.update((-0.3, 2.0)) is False  # in the door, 0.3 m past it
    assert loc.update((-0.55, 2.0)) is True  # 0.55 m past the door line
    assert loc.update((-3.7, 4.2)) is False  # once


def test_walls_need_no_margin_only_the_door_does() -> None:
    # the robot keeps to the walls, 0.3 m off them: never 0.5 m from every wall, but far
    # from the door, so it is in the room (without openings it would not be)
    along_the_wall = [(0.6, 2.0), (-0.3, 2.0), (-0.3, 3.9), (-1.5, 4.2), (-3.7, 4.2)]
    with_door = RegionLocalizer(ROOM, margin_m=0.5, openings=[DOOR])
    all_sides = RegionLocalizer(ROOM, margin_m=0.5)
    assert [with_door.update(p) for p in along_the_wall] == [False, False, True, False, False]
    assert not any(all_sides.update(p) for p in along_the_wall)
