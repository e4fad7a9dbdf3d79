"""Office floors of any shape for tests and benchmarks: a straight corridor with rooms on
both sides, as arena TOML text (the format of docs/simulator.md).

The corridor runs north (+y) from y = 0 to its length, x from 0 to its width. Rooms on
the left (west, x < 0) are named first from south to north, then the rooms on the right
(east): ``rooma``, ``roomb``, ... with doors ``doora``, ``doorb``, ... in the corridor
walls. Door widths, room depths and pillars (round obstacles along the walls, between
doors) are drawn from a seeded generator, so the parameters and the seed fix the floor.

``python -m ddp.domains.office.floors --left 4 --right 2 --corridor 2.4 --seed 3``
prints one.
"""

from __future__ import annotations

import argparse
from dataclasses import dataclass

import numpy as np

from ddp.domains.office.problems import suffix

ROOM_LENGTH_M = 4.5  # along the corridor
ROOM_DEPTH_M = 4.0  # away from it
END_M = 1.5  # corridor beyond the last room, at either end


@dataclass(frozen=True)
class FloorSpec:
    """What a floor is made of; ``door_m`` and ``pillars`` draw per door / per gap."""

    left: int = 3
    right: int = 3
    corridor_m: float = 2.2
    door_m: tuple[float, float] = (0.9, 1.2)  # door widths drawn from this range
    pillars: int = 0  # round obstacles by the walls, between doors
    stagger: bool = True  # right-hand rooms shifted by half a room (doors not face to face)
    seed: int = 0
    name: str = ""


@dataclass(frozen=True)
class Opening:
    room: str
    door: str
    side: str  # "left" or "right"
    y0: float  # jambs along the wall
    y1: float


def _fmt(v: float) -> str:
    """Metres with at most three decimals, no trailing zeros: 2.25, 3, -4."""
    text = f"{v:.3f}".rstrip("0").rstrip(".")
    return "0" if text == "-0" else text


def _pt(x: float, y: float) -> str:
    return f"[{_fmt(x)}, {_fmt(y)}]"


def floor_toml(spec: FloorSpec) -> str:
    """The arena TOML of ``spec`` (walls, doors, rooms, the corridor, pillars, and two
    starts: ``default`` at the south end facing north, ``north`` at the other end)."""
    if spec.left < 0 or spec.right < 0 or spec.left + spec.right == 0:
        raise ValueError("a floor needs at least one room")
    if not 1.6 <= spec.corridor_m <= 4.0:
        raise ValueError("corridor width must be in [1.6, 4.0] m")
    lo, hi = spec.door_m
    if not 0.7 <= lo <= hi <= 1.4:
        raise ValueError("door widths must lie in [0.7, 1.4] m")
    rng = np.random.default_rng([spec.seed, 11])
    w, rl, depth = spec.corridor_m, ROOM_LENGTH_M, ROOM_DEPTH_M
    shift = rl / 2 if spec.stagger and spec.left and spec.right else 0.0
    n_left, n_right = spec.left, spec.right
    length = 2 * END_M + max(n_left * rl, n_right * rl + shift)
    openings: list[Opening] = []
    k = 0
    for side, count, offset in (("left", n_left, 0.0), ("right", n_right, shift)):
        for i in range(count):
            width = float(rng.uniform(lo, hi))
            centre = END_M + offset + (i + 0.5) * rl + float(rng.uniform(-0.8, 0.8))
            name = suffix(k)
            openings.append(
                Opening(f"room{name}", f"door{name}", side, centre - width / 2, centre + width / 2)
            )
            k += 1
    out = [
        f"# A generated office floor: {n_left} rooms on the left, {n_right} on the right,",
        f"# corridor {_fmt(w)} m wide and {_fmt(length)} m long (seed {spec.seed}).",
        "[arena]",
        f'name = "{spec.name or f"floor-{n_left}l{n_right}r-s{spec.seed}"}"',
        "",
    ]

    def wall(a: tuple[float, float], b: tuple[float, float]) -> None:
        out.extend(["[[walls]]", f"from = {_pt(*a)}", f"to = {_pt(*b)}", ""])

    for side, x in (("left", 0.0), ("right", w)):
        gaps = sorted((o.y0, o.y1) for o in openings if o.side == side)
        y = 0.0
        for y0, y1 in gaps:
            wall((x, y), (x, y0))
            y = y1
        wall((x, y), (x, length))
    wall((0.0, 0.0), (w, 0.0))  # corridor ends
    wall((0.0, length), (w, length))
    for count, offset, x_wall, x_back in (
        (n_left, 0.0, 0.0, -depth),
        (n_right, shift, w, w + depth),
    ):
        if not count:
            continue
        y_start, y_end = END_M + offset, END_M + offset + count * rl
        wall((x_back, y_start), (x_back, y_end))
        for i in range(count + 1):  # partitions between rooms, and the end walls
            y = y_start + i * rl
            wall((x_back, y), (x_wall, y))
    for o in openings:
        x = 0.0 if o.side == "left" else w
        out += ["[[doors]]", f'name = "{o.door}"', f'room = "{o.room}"']
        out += [f"jambs = [{_pt(x, o.y0)}, {_pt(x, o.y1)}]", ""]
    for side, offset in (("left", 0.0), ("right", shift)):
        rooms = [o for o in openings if o.side == side]
        for i, o in enumerate(rooms):
            y0 = END_M + offset + i * rl
            xs = (-depth, 0.0) if side == "left" else (w, w + depth)
            poly = [(xs[0], y0), (xs[1], y0), (xs[1], y0 + rl), (xs[0], y0 + rl)]
            out += ["[[rooms]]", f'name = "{o.room}"']
            out += ["polygon = [" + ", ".join(_pt(*p) for p in poly) + "]", ""]
    out += ["[corridor]"]
    out += [f"polygon = [{_pt(0, 0)}, {_pt(w, 0)}, {_pt(w, length)}, {_pt(0, length)}]", ""]
    doors_y = {
        side: sorted((o.y0, o.y1) for o in openings if o.side == side) for side in ("left", "right")
    }
    for j in range(spec.pillars):
        side = "left" if j % 2 == 0 else "right"
        spans = doors_y.get(side, [])
        for _ in range(50):
            y = float(rng.uniform(END_M + 1.0, length - END_M - 1.0))
            if all(y < a - 1.2 or y > b + 1.2 for a, b in spans):
                break
        else:
            continue
        x = 0.2 if side == "left" else w - 0.2
        out += ["[[obstacles]]", f'name = "pillar{j + 1}"', f"center = {_pt(x, y)}"]
        out += ["radius = 0.12", ""]
    out += ["[[starts]]", 'name = "default"', f"at = {_pt(0.75, 0.6)}", "heading_deg = 90", ""]
    # the far end, facing back: a second robot's start
    out += ["[[starts]]", 'name = "north"', f"at = {_pt(w - 0.75, length - 0.6)}"]
    out += ["heading_deg = -90", ""]
    return "\n".join(out)


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(
        description="Print an office floor (arena TOML): a corridor with rooms on both sides."
    )
    ap.add_argument("--left", type=int, default=3)
    ap.add_argument("--right", type=int, default=3)
    ap.add_argument("--corridor", type=float, default=2.2, help="width in m")
    ap.add_argument("--door", type=float, nargs=2, default=(0.9, 1.2), metavar=("MIN", "MAX"))
    ap.add_argument("--pillars", type=int, default=0)
    ap.add_argument("--seed", type=int, default=0)
    a = ap.parse_args(argv)
    spec = FloorSpec(a.left, a.right, a.corridor, tuple(a.door), a.pillars, seed=a.seed)
    try:
        text = floor_toml(spec)
    except ValueError as exc:
        ap.error(str(exc))  # usage and the reason on stderr, exit 2
    print(text, end="")


if __name__ == "__main__":
    main()
