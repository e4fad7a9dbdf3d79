"""Closed-loop speed: simulated seconds per wall second, and the cost of each phase per tick.

    python benchmarks/sim_loop.py [--example example1|office|mail_delivery] [--seconds 60]
        [--seed 0] [--no-recognition]

Runs an example (default examples/example1: physics, laser/IR, DD engine, recorder, online
recognition; examples/office adds Monte Carlo localization and the executor) with a
wall clock around every phase, then measures the laser both ways (vectorized vs
one pymunk segment query per beam). Target: >= 200x real time (<= 125 us per tick).

The whole run's wall and CPU time (``time.process_time``, steadier on a shared machine)
are reported, and apart from them the one-off costs inside it: the hooks' start (the
office's first plan, tens of milliseconds) and the close (the Parquet files), which do
not grow with the simulated time, so that the per-tick figure of the loop shows too.
"""

from __future__ import annotations

import argparse
import math
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from ddp.scenario import build, load_scenario

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def laser_both_ways(world, n: int = 400) -> tuple[float, float]:
    import pymunk

    x, y, a = world.pose_world()
    caster = world.caster
    vis = caster.visible(x, y, world.spec.laser_range_m, margin_m=0.6)
    c, s = math.cos(a), math.sin(a)
    rot = np.array([[c, -s], [s, c]])
    origins = rot @ world._mounts + np.array([[x], [y]])
    dirs = rot @ world._dirs
    t0 = time.perf_counter()
    for _ in range(n):
        caster.cast(origins, dirs, world._ray_range, vis)
    vec = (time.perf_counter() - t0) / n
    space, filt = world.space, pymunk.ShapeFilter(mask=pymunk.ShapeFilter.ALL_MASKS() ^ 1)
    world.shape.filter = pymunk.ShapeFilter(categories=1)
    ends = (origins + dirs * world._ray_range).T.tolist()
    starts = origins.T.tolist()
    t0 = time.perf_counter()
    for _ in range(n // 4):
        for a_, b_ in zip(starts, ends, strict=True):
            space.segment_query_first(a_, b_, 0.0, filt)
    per_beam = (time.perf_counter() - t0) / (n // 4)
    return vec, per_beam


def _time_one_offs(parts: Any) -> dict[str, float]:
    """Wall clocks around the hooks' ``on_start`` and the recorder's ``close``, filled in
    during the run: costs that come once per run, whatever its simulated length."""
    once = {"start": 0.0, "close": 0.0}

    def timed(fn: Callable[..., Any], key: str) -> Callable[..., Any]:
        def call(*args: Any, **kwargs: Any) -> Any:
            t0 = time.perf_counter()
            try:
                return fn(*args, **kwargs)
            finally:
                once[key] += time.perf_counter() - t0

        return call

    for hook in parts.loop.hooks:
        if getattr(hook, "on_start", None) is not None:
            hook.on_start = timed(hook.on_start, "start")
    if parts.loop.recorder is not None:
        parts.loop.recorder.close = timed(parts.loop.recorder.close, "close")
    return once


def main() -> None:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("--example", default="example1", help="a directory of examples/")
    ap.add_argument("--seconds", type=float, default=60.0)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--no-recognition", action="store_true")
    ap.add_argument("--repeat", type=int, default=3, help="runs; the fastest is reported")
    args = ap.parse_args()
    scenario = load_scenario(EXAMPLES / args.example)
    best = None
    cpu_best = math.inf
    with tempfile.TemporaryDirectory() as tmp:
        for rep in range(args.repeat):
            parts = build(
                scenario,
                args.seed,
                Path(tmp) / str(rep),
                recognize=not args.no_recognition,
                clock=time.perf_counter,
            )
            once = _time_one_offs(parts)
            t0, c0 = time.perf_counter(), time.process_time()
            result = parts.loop.run(args.seconds)
            wall, cpu = time.perf_counter() - t0, time.process_time() - c0
            cpu_best = min(cpu_best, cpu)
            if best is None or wall < best[0]:
                best = (wall, result, parts, once)
        wall, result, parts, once = best
        ticks = result.ticks
        print(
            f"closed loop, examples/{args.example}, seed {args.seed}: {result.time_s:.1f} s simulated "
            f"in {wall:.2f} s wall = {result.time_s / wall:.0f}x real time "
            f"({wall / ticks * 1e6:.0f} us per tick, target <= 125; best of {args.repeat}); "
            f"CPU {cpu_best / ticks * 1e6:.0f} us per tick = {result.time_s / cpu_best:.0f}x"
        )
        loop_wall = wall - once["start"] - once["close"]
        print(
            f"  one-off: hooks' start {once['start'] * 1e3:.1f} ms (the office: its first plan), "
            f"close {once['close'] * 1e3:.1f} ms; without them {loop_wall / ticks * 1e6:.0f} us "
            f"per tick = {result.time_s / loop_wall:.0f}x real time"
        )
        names = {
            "laser": "sensing (laser + IR + bumpers)",
            "engine": "DD engine (percepts, forces, dynamics, mixer)",
            "physics": "physics (pymunk step, truth)",
            "recording": "recording (buffers, Arrow flushes)",
            "hooks": "hooks (online recognition)" if not args.no_recognition else "hooks",
        }
        accounted = 0.0
        for phase, label in names.items():
            us = result.timings_s[phase] / ticks * 1e6
            accounted += us
            print(f"  {label:<42} {us:7.1f} us/tick")
        print(
            f"  {'loop overhead and close (parquet)':<42} {wall / ticks * 1e6 - accounted:7.1f} us/tick"
        )
        vec, per_beam = laser_both_ways(parts.world)
        n = parts.world._n_rays
        print(
            f"ray casting {n} rays: vectorized {vec * 1e6:.1f} us, "
            f"pymunk segment_query_first per ray {per_beam * 1e6:.1f} us "
            f"({per_beam / vec:.1f}x slower)"
        )


if __name__ == "__main__":
    main()
