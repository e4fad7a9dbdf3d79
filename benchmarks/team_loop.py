"""Closed-loop speed with 1, 2 and 4 robots on one floor, and what the runs achieved.

    python benchmarks/team_loop.py [--robots 1 2 4] [--speed-seconds 60] [--seeds 0 1]
        [--repeat 1] [--no-errands] [--processes N]

Every robot runs the whole stack of examples/two_robots (physics, sensing, DD engine with
the team inventory, recorder, online recognition, Monte Carlo localization, belief base,
executor; and the team variables between them) on the floor of examples/two_robots,
with two starts added for four robots. One robot is the plain single-robot loop on the
same floor. Speed: simulated seconds per wall second of the run (assembly excluded)
over the first ``--speed-seconds``, while every robot is still on its errand, best of
``--repeat``; and the same without the one-off costs inside it (each robot's first plan
in its hooks' start, and its recorder's closing Parquet writes), which do not grow with
the simulated time (with several processes, those of the first process's robots: the
others' run at the same time). Outcome: the whole run (up to 600 s,
until every robot is done), the errands done and the robot-robot contacts by ground
truth. Target: the two-robot loop at least 100x real time. It prints figures; it asserts
nothing.
"""

from __future__ import annotations

import argparse
import json
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from ddp.scenario import prepare
from ddp.scenario.results import succeeded

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "two_robots"
# (name, start, errand) per robot; starts beyond the floor's two are added below
ROBOTS = [
    ("r1", "default", ["letter1=roome", "letter2=roomc"]),
    ("r2", "north", ["letter3=roomb", "letter4=roomf"]),
    ("r3", "south2", ["letter5=roomd"]),
    ("r4", "north2", ["letter6=rooma"]),
]
EXTRA_STARTS = """
[[starts]]
name = "south2"
at = [1.65, 0.6]
heading_deg = 90

[[starts]]
name = "north2"
at = [0.75, 18.15]
heading_deg = -90
"""


def scenario_text(n: int) -> str:
    """examples/two_robots with ``n`` robots (one: a single robot, no [[robots]])."""
    text = (EXAMPLE / "scenario.toml").read_text()
    head, _, rest = text.partition("[[robots]]")
    rest = rest[rest.index("[team]") :]
    if n == 1:
        name, start, errand = ROBOTS[0]
        rest = rest[rest.index("[robot]") :]  # no [team] for one robot
        return (
            head.replace('file = "floor.toml"', f'file = "floor.toml"\nstart = "{start}"')
            + rest
            + f"\n[errand]\ndeliver = {json.dumps(errand)}\n"
        )
    robots = "".join(
        f'[[robots]]\nname = "{name}"\nstart = "{start}"\nerrand = {{ deliver = {json.dumps(errand)} }}\n\n'
        for name, start, errand in ROBOTS[:n]
    )
    return head + robots + rest


def _time_one_offs(loops: list) -> dict[str, float]:
    """Wall clocks around every robot's hooks' ``on_start`` and recorder ``close``."""
    once = {"s": 0.0}

    def timed(fn: Callable[..., Any]) -> Callable[..., Any]:
        def call(*args: Any, **kwargs: Any) -> Any:
            t0 = time.perf_counter()
            try:
                return fn(*args, **kwargs)
            finally:
                once["s"] += time.perf_counter() - t0

        return call

    for loop in loops:
        for hook in loop.hooks:
            if getattr(hook, "on_start", None) is not None:
                hook.on_start = timed(hook.on_start)
        if loop.recorder is not None:
            loop.recorder.close = timed(loop.recorder.close)
    return once


def measure(n: int, seed: int, seconds: float, folder: Path, processes: int | None) -> dict:
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "floor.toml").write_text((EXAMPLE / "floor.toml").read_text() + EXTRA_STARTS)
    text = scenario_text(n).replace("../../", str(EXAMPLE.parents[1]) + "/")
    (folder / "scenario.toml").write_text(text)
    parts = prepare(folder, seed=seed, out=folder / f"run-{seed}", overwrite=True)
    if n > 1 and processes is not None:
        parts.team_loop.processes = processes
    once = _time_one_offs([r.loop for r in parts.robots] if n > 1 else [parts.loop])
    try:
        t0 = time.perf_counter()
        result, meta = parts.run(seconds)
        wall = time.perf_counter() - t0
    finally:
        parts.release()
    summary = meta["summary"]
    per_robot = summary.get("robots", {"r1": summary})
    return {
        "wall": wall,
        "loop_wall": wall - once["s"],
        "sim": result.time_s,
        "ticks": result.ticks,
        "done": sum(1 for s in per_robot.values() if s.get("goal_status") == "reached"),
        "robots": len(per_robot),
        "contacts": summary.get("robot_contacts", 0),
        "ok": succeeded(summary),
    }


def main() -> None:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("--robots", type=int, nargs="+", default=[1, 2, 4], choices=[1, 2, 3, 4])
    ap.add_argument("--speed-seconds", type=float, default=60.0, help="simulated s timed")
    ap.add_argument("--no-errands", action="store_true", help="speed only, no whole runs")
    ap.add_argument("--seeds", type=int, nargs="+", default=[0, 1])
    ap.add_argument("--repeat", type=int, default=1, help="runs per seed; the fastest counts")
    ap.add_argument(
        "--processes",
        type=int,
        default=None,
        help="the team's processes (default: examples/two_robots' [team] processes)",
    )
    args = ap.parse_args()
    print(
        f"{'robots':>6} {'x real time':>12} {'us/robot-tick':>14} {'without one-offs':>17} "
        f"{'errands done':>13} {'contacts':>9}"
    )
    with tempfile.TemporaryDirectory(prefix="ddp-team-") as tmp:
        for n in args.robots:
            speeds, per_tick, loop_speeds, done, total, contacts = [], [], [], 0, 0, 0
            for seed in args.seeds:
                best = None
                for rep in range(args.repeat):
                    r = measure(
                        n, seed, args.speed_seconds, Path(tmp) / f"{n}-{seed}-{rep}", args.processes
                    )
                    if best is None or r["wall"] < best["wall"]:
                        best = r
                assert best is not None
                speeds.append(best["sim"] / best["wall"])
                loop_speeds.append(best["sim"] / best["loop_wall"])
                per_tick.append(best["wall"] / best["ticks"] / n * 1e6)
                if not args.no_errands:
                    whole = measure(n, seed, 600.0, Path(tmp) / f"{n}-{seed}-whole", args.processes)
                    done += whole["done"]
                    total += whole["robots"]
                    contacts += whole["contacts"]
            speed = min(speeds)
            print(
                f"{n:>6} {speed:>11.0f}x {max(per_tick):>14.0f} {min(loop_speeds):>16.0f}x "
                f"{done:>6}/{total:<6} {contacts:>9}"
                f"   (slowest of seeds {', '.join(map(str, args.seeds))})"
            )


if __name__ == "__main__":
    main()
