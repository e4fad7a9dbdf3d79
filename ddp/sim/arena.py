"""Arena files: walls, doors, rooms, the corridor, obstacles and start poses, in TOML.

```toml
[arena]
name = "example1"

[[walls]]                      # a straight wall; thickness in metres (default 0.1)
from = [0.0, 0.0]
to = [0.0, 4.0]
thickness = 0.1

[[doors]]                      # an opening between two jambs, leading into a room
name = "doora"
room = "rooma"
jambs = [[0.0, 4.0], [0.0, 4.9]]
closed = false                 # true: a leaf blocks the opening

[[rooms]]
name = "rooma"
polygon = [[-4.0, 4.0], [0.0, 4.0], [0.0, 8.0], [-4.0, 8.0]]

[corridor]
polygon = [[0.0, 0.0], [2.2, 0.0], [2.2, 9.0], [0.0, 9.0]]

[[obstacles]]
center = [0.5, 1.8]
radius = 0.15

[[starts]]
name = "default"
at = [0.75, 0.6]
heading_deg = 90
```

Everything is in the world frame, metres, x to the right and y up; headings in degrees
counter-clockwise from +x. Errors are :class:`ddp.errors.InputError` at ``FILE:LINE:COL``.
"""

from __future__ import annotations

import math
import re
from collections.abc import Sequence
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from typing import Any

from ddp.errors import InputError
from ddp.tomlfile import Locator, read_text, read_toml_text

_NAME = re.compile(r"^[a-z][a-z0-9_]*$")
Point = tuple[float, float]
MAX_COORD_M = 1e4  # |x|, |y| of any point: an office floor, not the solar system


def _is_coord(v: Any) -> bool:
    """A finite number of at most ``MAX_COORD_M`` in size (not a bool)."""
    return (
        isinstance(v, int | float)
        and not isinstance(v, bool)
        and math.isfinite(v)
        and abs(v) <= MAX_COORD_M
    )


@dataclass(frozen=True)
class Wall:
    start: Point
    end: Point
    thickness_m: float = 0.1


@dataclass(frozen=True)
class Door:
    """An opening between two jambs. ``room`` is the room it leads into."""

    name: str
    room: str
    jambs: tuple[Point, Point]
    closed: bool = False

    @property
    def center_world(self) -> Point:
        (x1, y1), (x2, y2) = self.jambs
        return ((x1 + x2) / 2, (y1 + y2) / 2)

    @property
    def width_m(self) -> float:
        (x1, y1), (x2, y2) = self.jambs
        return math.hypot(x2 - x1, y2 - y1)


@dataclass(frozen=True)
class Room:
    name: str
    polygon: tuple[Point, ...]

    def contains(self, x: float, y: float) -> bool:
        return point_in_polygon(x, y, self.polygon)


@dataclass(frozen=True)
class Obstacle:
    center: Point
    radius_m: float
    name: str = ""


@dataclass(frozen=True)
class Start:
    name: str
    x: float
    y: float
    heading_rad: float
    line: int = 1


@dataclass(frozen=True)
class Arena:
    name: str
    walls: tuple[Wall, ...]
    doors: tuple[Door, ...]
    rooms: tuple[Room, ...]
    corridor: tuple[Point, ...] | None
    obstacles: tuple[Obstacle, ...]
    starts: tuple[Start, ...]
    path: Path | None = None
    text: str = field(default="", repr=False)

    def region(self, x: float, y: float) -> str:
        """The room containing (x, y), else ``"corridor"`` (asked every tick for the
        ground truth: each room's bounding box is tried first)."""
        for (x0, y0, x1, y1), room in self._room_bounds:
            if x0 <= x <= x1 and y0 <= y <= y1 and point_in_polygon(x, y, room.polygon):
                return room.name
        return "corridor"

    @cached_property
    def _room_bounds(self) -> tuple[tuple[tuple[float, float, float, float], Room], ...]:
        return tuple(
            (
                (
                    min(p[0] for p in r.polygon),
                    min(p[1] for p in r.polygon),
                    max(p[0] for p in r.polygon),
                    max(p[1] for p in r.polygon),
                ),
                r,
            )
            for r in self.rooms
        )

    def start(self, name: str = "default") -> Start:
        for start in self.starts:
            if start.name == name:
                return start
        if name == "default" and self.starts:
            return self.starts[0]
        known = ", ".join(s.name for s in self.starts) or "none"
        raise InputError(self.path, f"no start pose named '{name}' (known: {known})")

    def door(self, name: str) -> Door:
        for door in self.doors:
            if door.name == name:
                return door
        raise KeyError(name)

    def bounds(self) -> tuple[float, float, float, float]:
        """(xmin, ymin, xmax, ymax) of every wall, room and obstacle."""
        xs: list[float] = []
        ys: list[float] = []
        for w in self.walls:
            xs += [w.start[0], w.end[0]]
            ys += [w.start[1], w.end[1]]
        for r in self.rooms:
            xs += [p[0] for p in r.polygon]
            ys += [p[1] for p in r.polygon]
        for o in self.obstacles:
            xs += [o.center[0] - o.radius_m, o.center[0] + o.radius_m]
            ys += [o.center[1] - o.radius_m, o.center[1] + o.radius_m]
        if not xs:
            return (-1.0, -1.0, 1.0, 1.0)
        return (min(xs), min(ys), max(xs), max(ys))


def point_in_polygon(x: float, y: float, polygon: Sequence[Point]) -> bool:
    """Even-odd rule point-in-polygon test."""
    inside = False
    n = len(polygon)
    j = n - 1
    for i in range(n):
        xi, yi = polygon[i]
        xj, yj = polygon[j]
        if (yi > y) != (yj > y) and x < (xj - xi) * (y - yi) / (yj - yi) + xi:
            inside = not inside
        j = i
    return inside


class _Parser:
    def __init__(self, path: Path | None, text: str) -> None:
        self.path = path
        self.loc = Locator(text)

    def fail(self, table: str, index: int | None, key: str | None, message: str) -> InputError:
        if key is None:
            return InputError(self.path, message, self.loc.table(table, index), 1)
        line, col = self.loc.key(table, index, key)
        return InputError(self.path, message, line, col)

    def point(self, table: str, index: int | None, entry: dict, key: str) -> Point:
        value = self.require(table, index, entry, key)
        if (
            not isinstance(value, list)
            or len(value) != 2
            or not all(isinstance(v, int | float) and not isinstance(v, bool) for v in value)
        ):
            raise self.fail(table, index, key, f"'{key}' must be a point [x, y] in metres")
        if not all(_is_coord(v) for v in value):
            raise self.fail(
                table, index, key, f"'{key}' must be finite, within ±{MAX_COORD_M:g} m: {value}"
            )
        return (float(value[0]), float(value[1]))

    def number(
        self, table: str, index: int | None, entry: dict, key: str, default: float | None = None
    ) -> float:
        if key not in entry:
            if default is None:
                raise self.fail(table, index, None, f"[{table}] entry lacks '{key}'")
            return default
        value = entry[key]
        if not isinstance(value, int | float) or isinstance(value, bool):
            raise self.fail(table, index, key, f"'{key}' must be a number")
        if not math.isfinite(value):
            raise self.fail(table, index, key, f"'{key}' must be a finite number, not {value}")
        return float(value)

    def name(self, table: str, index: int | None, entry: dict, key: str = "name") -> str:
        value = self.require(table, index, entry, key)
        if not isinstance(value, str) or not _NAME.match(value):
            raise self.fail(
                table, index, key, f"'{key}' must be a lowercase identifier like 'rooma'"
            )
        return value

    def require(self, table: str, index: int | None, entry: dict, key: str) -> Any:
        if key not in entry:
            raise self.fail(table, index, None, f"[{table}] entry lacks '{key}'")
        return entry[key]

    def polygon(self, table: str, index: int | None, entry: dict) -> tuple[Point, ...]:
        value = self.require(table, index, entry, "polygon")
        if not isinstance(value, list) or len(value) < 3:
            raise self.fail(table, index, "polygon", "'polygon' needs at least 3 points")
        points = []
        for p in value:
            if (
                not isinstance(p, list)
                or len(p) != 2
                or not all(isinstance(v, int | float) and not isinstance(v, bool) for v in p)
            ):
                raise self.fail(table, index, "polygon", "polygon points must be [x, y]")
            if not all(_is_coord(v) for v in p):
                raise self.fail(
                    table,
                    index,
                    "polygon",
                    f"polygon points must be finite, within ±{MAX_COORD_M:g} m: {p}",
                )
            points.append((float(p[0]), float(p[1])))
        return tuple(points)

    def entries(self, data: dict, table: str) -> list[dict]:
        value = data.get(table, [])
        if not isinstance(value, list) or not all(isinstance(v, dict) for v in value):
            raise self.fail(table, None, None, f"'{table}' must be an array of tables [[{table}]]")
        return value


_KNOWN = {
    "arena": {"name", "size"},
    "walls": {"from", "to", "thickness"},
    "doors": {"name", "room", "jambs", "closed", "width"},
    "rooms": {"name", "polygon"},
    "corridor": {"polygon"},
    "obstacles": {"center", "radius", "name"},
    "starts": {"name", "at", "heading_deg"},
}


def parse_arena(text: str, path: str | Path | None = None) -> Arena:
    """Parse arena TOML text; raise InputError at the offending line."""
    p = Path(path) if path is not None else None
    data = read_toml_text(text, p)
    ps = _Parser(p, text)
    for key in data:
        if key not in _KNOWN:
            raise ps.fail(key, None, None, f"unknown section '{key}' (known: {', '.join(_KNOWN)})")
    for table, keys in _KNOWN.items():
        value = data.get(table)
        items = value if isinstance(value, list) else [value] if isinstance(value, dict) else []
        for i, entry in enumerate(items):
            if not isinstance(entry, dict):
                continue
            for key in entry:
                if key not in keys:
                    raise ps.fail(
                        table,
                        i if isinstance(value, list) else None,
                        key,
                        f"unknown key '{key}' in [{table}] (known: {', '.join(sorted(keys))})",
                    )
    meta = data.get("arena", {})
    name = str(meta.get("name", p.stem if p else "arena"))

    walls = []
    for i, w in enumerate(ps.entries(data, "walls")):
        a, b = ps.point("walls", i, w, "from"), ps.point("walls", i, w, "to")
        thickness = ps.number("walls", i, w, "thickness", 0.1)
        if math.hypot(b[0] - a[0], b[1] - a[1]) < 0.01:
            raise ps.fail("walls", i, "to", "a wall needs end points at least 1 cm apart")
        if not 0.0 < thickness <= 2.0:
            raise ps.fail("walls", i, "thickness", "thickness must be in (0, 2] m")
        walls.append(Wall(a, b, thickness))

    rooms = []
    for i, r in enumerate(ps.entries(data, "rooms")):
        room_name = ps.name("rooms", i, r)
        if any(room.name == room_name for room in rooms):
            raise ps.fail("rooms", i, "name", f"duplicate room '{room_name}'")
        rooms.append(Room(room_name, ps.polygon("rooms", i, r)))
    room_names = {r.name for r in rooms}

    doors = []
    for i, d in enumerate(ps.entries(data, "doors")):
        door_name = ps.name("doors", i, d)
        room = ps.name("doors", i, d, "room")
        if room not in room_names:
            raise ps.fail("doors", i, "room", f"door '{door_name}' leads to unknown room '{room}'")
        jambs = ps.require("doors", i, d, "jambs")
        if not isinstance(jambs, list) or len(jambs) != 2:
            raise ps.fail("doors", i, "jambs", "'jambs' must be two points [[x1, y1], [x2, y2]]")
        j1 = ps.point("doors", i, {"jambs": jambs[0]}, "jambs")
        j2 = ps.point("doors", i, {"jambs": jambs[1]}, "jambs")
        closed = d.get("closed", False)
        if not isinstance(closed, bool):
            raise ps.fail("doors", i, "closed", "'closed' must be true or false")
        door = Door(door_name, room, (j1, j2), closed)
        if door.width_m <= 0.05:
            raise ps.fail("doors", i, "jambs", "door jambs must be apart")
        if "width" in d:
            width = ps.number("doors", i, d, "width")
            if abs(width - door.width_m) > 0.02:
                raise ps.fail(
                    "doors",
                    i,
                    "width",
                    f"width {width} m disagrees with the jambs ({door.width_m:.2f} m apart)",
                )
        if any(o.name == door_name for o in doors):
            raise ps.fail("doors", i, "name", f"duplicate door '{door_name}'")
        doors.append(door)

    corridor = None
    if "corridor" in data:
        if not isinstance(data["corridor"], dict):
            raise ps.fail("corridor", None, None, "[corridor] must be a table with 'polygon'")
        corridor = ps.polygon("corridor", None, data["corridor"])

    obstacles = []
    for i, o in enumerate(ps.entries(data, "obstacles")):
        center = ps.point("obstacles", i, o, "center")
        radius = ps.number("obstacles", i, o, "radius")
        if not 0.01 <= radius <= 5.0:
            raise ps.fail("obstacles", i, "radius", "radius must be in [0.01, 5] m")
        obstacles.append(Obstacle(center, radius, str(o.get("name", ""))))

    starts = []
    for i, s in enumerate(ps.entries(data, "starts")):
        start_name = str(s.get("name", "default"))
        x, y = ps.point("starts", i, s, "at")
        heading = ps.number("starts", i, s, "heading_deg", 0.0)
        if abs(heading) > 360.0:
            raise ps.fail("starts", i, "heading_deg", "'heading_deg' must be in [-360, 360]")
        starts.append(Start(start_name, x, y, math.radians(heading), ps.loc.table("starts", i)))
    if not walls:
        raise InputError(p, "an arena needs at least one [[walls]] entry", 1, 1)
    points = [p for w in walls for p in (w.start, w.end)]
    points += [p for r in rooms for p in r.polygon] + list(corridor or ())
    x0, x1 = min(p[0] for p in points), max(p[0] for p in points)
    y0, y1 = min(p[1] for p in points), max(p[1] for p in points)
    for i, start in enumerate(starts):
        if not (x0 <= start.x <= x1 and y0 <= start.y <= y1):
            raise ps.fail(
                "starts",
                i,
                "at",
                f"start '{start.name}' at [{start.x:g}, {start.y:g}] is outside the arena "
                f"(its walls, rooms and corridor span x {x0:g}..{x1:g}, y {y0:g}..{y1:g})",
            )
    return Arena(
        name,
        tuple(walls),
        tuple(doors),
        tuple(rooms),
        corridor,
        tuple(obstacles),
        tuple(starts),
        p,
        text,
    )


def load_arena(path: str | Path) -> Arena:
    """Read and parse an arena file."""
    p = Path(path)
    return parse_arena(read_text(p), p)


def check_file(path: str | Path) -> str:
    """``ddp check``: an arena file, with the robot clear of walls at every start pose."""
    from ddp.sim.world import World

    arena = load_arena(path)
    for start in arena.starts:
        World(arena, start=start)
    return (
        f"arena '{arena.name}': {len(arena.walls)} walls, {len(arena.doors)} doors, "
        f"{len(arena.rooms)} rooms, {len(arena.obstacles)} obstacles, {len(arena.starts)} starts"
    )
