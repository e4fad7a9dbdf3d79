"""Sweep throughput: simulated seconds per wall second with 1 and 2 workers, the process
pool against a local Ray, and the overhead per run.

    python benchmarks/sweep.py [--scenario example1] [--runs 16] [--seconds 40]
        [--engines pool ray] [--workers 1 2]

Each configuration sweeps ``--runs`` seeds into a temporary directory (no pictures).
Per configuration: wall time of the sweep (for the pool with its start-up: spawning
the workers, each importing DD&P once; Ray's ``ray.init`` is not in it), simulated
seconds per wall second (also "steady": the engine's start-up left out, the
speed-up is of that), the engine's start-up (the pool's, timed apart on a pool of
the same size; ``ray.init``) and the overhead per run:
``((wall − pool start-up) × workers − Σ task wall) / runs``, what the engine adds to
each run beyond the work in the task (dispatch, results back, the driver's writes, a
Ray worker's first imports). The task's own wall is split into assembly (``setup``) and
the closed loop. The machine's load average is printed: figures from a loaded machine
are lower bounds.
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _noop(_: int) -> int:
    return os.getpid()


def pool_start_s(workers: int) -> float:
    """Wall time to start a pool like the sweep's and have every worker ready (spawned,
    DD&P imported): what a pool sweep pays once, before its first run."""
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    from ddp.sweep import init_worker

    t0 = time.perf_counter()
    ctx = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(workers, mp_context=ctx, initializer=init_worker) as pool:
        list(pool.map(_noop, range(workers)))
    return time.perf_counter() - t0


def measure(scenario: Path, engine_name: str, workers: int, runs: int, seconds: float) -> dict:
    from ddp.sweep import PoolEngine, RayEngine, init_worker, make_cases, run_sweep
    from ddp.sweep.cases import claim_sweep_dir

    init_s = 0.0
    if engine_name == "ray":
        import ray

        t0 = time.perf_counter()
        ray.init(
            num_cpus=workers, include_dashboard=False, log_to_driver=False, configure_logging=False
        )
        init_s = time.perf_counter() - t0
        engine = RayEngine(workers=workers)
    else:
        engine = PoolEngine(workers=workers, initializer=init_worker)
        init_s = pool_start_s(workers)
    try:
        with tempfile.TemporaryDirectory(prefix="ddp-bench-sweep-") as tmp:
            out = claim_sweep_dir(Path(tmp) / "sweep", "bench")
            cases = make_cases(scenario, range(runs), seconds=seconds, sweep_dir=out)
            t0 = time.perf_counter()
            result = run_sweep(cases, out, engine, workers)
            wall = time.perf_counter() - t0
    finally:
        if engine_name == "ray":
            ray.shutdown()
    recs = result.records
    assert not result.failed, [r.error for r in result.failed]
    sim = sum(r.sim_s for r in recs)
    task = sum(r.wall_s for r in recs)
    setup = sum(r.setup_s for r in recs)
    return {
        "engine": engine_name,
        "workers": workers,
        "wall_s": wall,
        "init_s": init_s,
        "sim_per_wall": sim / wall,
        # start-up excluded (the pool's is in its wall, Ray's init is not)
        "steady": sim / (wall - (init_s if engine_name == "pool" else 0.0)),
        # the pool's start-up is in its wall, Ray's init is not: take the pool's out
        "overhead_s": ((wall - (init_s if engine_name == "pool" else 0.0)) * workers - task)
        / len(recs),
        "setup_s": setup / len(recs),
        "loop_s": (task - setup) / len(recs),
    }


def main() -> None:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("--scenario", default="example1")
    ap.add_argument("--runs", type=int, default=16)
    ap.add_argument("--seconds", type=float, default=40.0)
    ap.add_argument("--engines", nargs="+", default=["pool", "ray"], choices=["pool", "ray"])
    ap.add_argument("--workers", type=int, nargs="+", default=[1, 2])
    args = ap.parse_args()
    scenario = Path(args.scenario)
    if not scenario.exists():
        scenario = ROOT / "examples" / args.scenario
    load = os.getloadavg()
    print(
        f"sweep benchmark: {args.scenario}, {args.runs} runs of {args.seconds:g} s simulated, "
        f"{os.cpu_count()} cores, load average {load[0]:.1f} (1 min) at start"
    )
    rows = [
        measure(scenario, engine, workers, args.runs, args.seconds)
        for engine in args.engines
        for workers in args.workers
    ]
    base = {r["engine"]: r["steady"] for r in rows if r["workers"] == min(args.workers)}
    print(
        f"  {'engine':7s}{'workers':>8s}{'wall s':>9s}{'sim/wall':>10s}{'steady':>8s}{'speed-up':>10s}"
        f"{'overhead/run s':>16s}{'setup/run s':>13s}{'loop/run s':>12s}{'start-up s':>12s}"
    )
    for r in rows:
        print(
            f"  {r['engine']:7s}{r['workers']:8d}{r['wall_s']:9.2f}{r['sim_per_wall']:10.1f}"
            f"{r['steady']:8.1f}{r['steady'] / base[r['engine']]:10.2f}{r['overhead_s']:16.3f}"
            f"{r['setup_s']:13.3f}{r['loop_s']:12.3f}" + f"{r['init_s']:12.1f}"
        )
    by = {(r["engine"], r["workers"]): r for r in rows}
    for w in args.workers:
        if ("pool", w) in by and ("ray", w) in by:
            ratio = by[("ray", w)]["steady"] / by[("pool", w)]["steady"]
            print(f"  Ray / pool with {w} workers (steady): {ratio:.2f}")
    print(f"  load average at the end: {os.getloadavg()[0]:.1f}")


if __name__ == "__main__":
    main()
