"""Replay benchmark: offline and online recognition on synthetic 40 Hz activation logs.

    python benchmarks/replay.py [--hours 1] [--seed 0] [--quick] [--tracemalloc]

Generates a seeded log of the nine Example 1 behaviors (``synthetic_log.py``), writes it
as Parquet, and measures with the chronicles of ``benchmarks/chronicles/``:

(a) offline replay of the log (read the file, qualitative extraction, grounding, solving),
    after a warm-up run so imports and start-up are excluded — target <= 1.0 s per hour;
(b) the same on a log four times as long — target <= 4.4x (linear);
(c) online recognition, each ``push`` timed — mean <= 5 us, p99 <= 2 ms per tick;
(d) online memory sampled every simulated 30 minutes over the long log — flat.

It also compares the occurrences found with the episodes the generator staged, and the
online occurrences with the offline ones.  It prints figures; it asserts nothing.
"""

from __future__ import annotations

import argparse
import gc
import os
import sys
import tempfile
import time
import tracemalloc
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

from synthetic_log import generate  # noqa: E402

from ddp.logio import read_log, write_log  # noqa: E402
from ddp.recognizer import OnlineRecognizer, load_chronicles, recognize  # noqa: E402

CHRONICLES = sorted((HERE / "chronicles").glob("*.chr"))
# Which staged episodes each chronicle should find.
EXPECTED = {
    "InRoom": ("entry",),
    "PassedDoor": ("entry", "entry_timeout", "exit"),
    "AbortedEntry": ("near_miss_turn",),
    "LeftRoom": ("exit",),
    "AvoidedObstacle": ("obstacle",),
}
HALF_HOUR_TICKS = 30 * 60 * 40


def rss_mib() -> float:
    """Resident set size of this process (Linux), MiB."""
    with open("/proc/self/statm") as f:
        pages = int(f.read().split()[1])
    return pages * os.sysconf("SC_PAGE_SIZE") / 2**20


def offline_seconds(path: Path, repeats: int) -> tuple[list[float], list[float], list]:
    """Wall and CPU times of read + load + recognize, and the occurrences of the last run."""
    times, cpu, occs = [], [], []
    for _ in range(repeats):
        gc.collect()
        t0, c0 = time.perf_counter(), time.process_time()
        log = read_log(path)
        chrons = load_chronicles(CHRONICLES)
        occs = recognize(log, chrons)
        times.append(time.perf_counter() - t0)
        cpu.append(time.process_time() - c0)
    return times, cpu, occs


def online_run(path: Path, use_tracemalloc: bool, solver: str = "clingo") -> dict:
    """Push every tick of the log, timing each push; sample memory every 30 simulated min
    (every eighth of the log if it is shorter than four hours)."""
    log = read_log(path)
    chrons = load_chronicles(CHRONICLES)
    rows = np.column_stack([log.values(s) for s in log.signals])
    rec = OnlineRecognizer(chrons, signals=log.signals, dt_s=log.dt_s, solver=solver)
    n = len(rows)
    every = min(HALF_HOUR_TICKS, max(1, n // 8))
    cost = np.empty(n, dtype=np.int64)
    # Occurrences are kept as rows (chronicle, tick, fact tick, reported tick) of an array
    # allocated up front, so the traced heap shows the recognizer's memory, not ours.
    names = [c.name for c in chrons]
    found = np.empty((n // 20 + 64, 4), dtype=np.int64)
    k = 0
    memory = []

    def keep(occs) -> None:
        nonlocal k
        for o in occs:
            found[k] = (names.index(o.chronicle), o.tick, o.fact_tick, o.reported_tick)
            k += 1

    if use_tracemalloc:
        tracemalloc.start()
    perf = time.perf_counter_ns
    cpu0 = time.process_time()
    for i in range(n):
        row = rows[i]
        t0 = perf()
        new = rec.push(row)
        cost[i] = perf() - t0
        if new:
            keep(new)
        if i % every == every - 1:
            traced = tracemalloc.get_traced_memory()[0] / 2**20 if use_tracemalloc else None
            memory.append(((i + 1) / 40 / 60, rss_mib(), traced))
    cpu_per_tick = (time.process_time() - cpu0) / n
    t0 = perf()
    keep(rec.finish())
    finish_ns = perf() - t0
    if use_tracemalloc:
        tracemalloc.stop()
    bound = np.array([c.max_min_duration(log.dt_s) for c in chrons])
    rows_found = found[:k]
    delay = rows_found[:, 3] - rows_found[:, 1]
    late = int(np.count_nonzero((delay < 0) | (delay > bound[rows_found[:, 0]])))
    return {
        "cost_ns": cost,
        "found": [(names[c], t, f) for c, t, f, _ in rows_found.tolist()],
        "delays": delay.tolist(),
        "memory": memory,
        "finish_ns": finish_ns,
        "late": late,
        "cpu_per_tick": cpu_per_tick,
    }


def key(o) -> tuple:
    return (o.chronicle, o.tick, o.fact_tick)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--hours", type=float, default=1.0, help="length of the base log")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--quick", action="store_true", help="6-minute base log, one repeat")
    ap.add_argument("--tracemalloc", action="store_true", help="trace Python memory online")
    ap.add_argument(
        "--solver",
        choices=("clingo", "sweep"),
        default="clingo",
        help="who decides the online windows (OnlineRecognizer's solver)",
    )
    args = ap.parse_args(argv)
    hours = 0.1 if args.quick else args.hours
    repeats = 1 if args.quick else 3

    from rich.console import Console
    from rich.table import Table

    console = Console()
    with tempfile.TemporaryDirectory() as tmp:
        base, long_ = Path(tmp) / "base.parquet", Path(tmp) / "long.parquet"
        frame, staged = generate(hours, args.seed)
        write_log(frame, base)
        frame4, staged4 = generate(4 * hours, args.seed + 1)
        write_log(frame4, long_)
        warm = Path(tmp) / "warm.parquet"
        write_log(generate(0.05, args.seed + 2)[0], warm)
        offline_seconds(warm, 1)  # start-up: imports, clingo, caches

        t1, c1, occs = offline_seconds(base, repeats)
        t4, c4, occs4 = offline_seconds(long_, repeats)
        online = online_run(long_, args.tracemalloc, args.solver)

    ticks = len(frame)
    one, four = min(t1), min(t4)
    cost_us = online["cost_ns"] / 1000.0
    mean_us, p99_us, max_us = cost_us.mean(), np.percentile(cost_us, 99), cost_us.max()
    mem = online["memory"]
    rss = [m[1] for m in mem]
    growth = (rss[-1] - rss[0]) if len(rss) > 1 else 0.0
    target_1 = 1.0 * hours

    table = Table(title=f"replay benchmark: {hours:g} h base log, {ticks} ticks, seed {args.seed}")
    for col in ("figure", "measured", "target", ""):
        table.add_column(col)

    def row(name: str, value: str, target: str, ok: bool | None) -> None:
        verdict = "" if ok is None else ("PASS" if ok else "FAIL")
        table.add_row(name, value, target, verdict)

    row(
        "(a) offline, base log",
        f"{one:.3f} s (runs {', '.join(f'{t:.3f}' for t in t1)})",
        f"<= {target_1:.2f} s",
        one <= target_1,
    )
    row("    CPU time, base log", f"{min(c1):.3f} s", "", None)
    row(
        "(b) offline, 4x log",
        f"{four:.3f} s = {four / one:.2f}x",
        "<= 4.4x",
        four / one <= 4.4,
    )
    row("    CPU time, 4x log", f"{min(c4):.3f} s = {min(c4) / min(c1):.2f}x", "", None)
    row("(c) online mean / tick", f"{mean_us:.1f} us", "<= 5 us", mean_us <= 5)
    row("    CPU time / tick (loop)", f"{online['cpu_per_tick'] * 1e6:.1f} us", "", None)
    row("(c) online p99 / tick", f"{p99_us:.1f} us", "<= 2000 us", p99_us <= 2000)
    row("(c) online max / tick", f"{max_us / 1000:.1f} ms", "", None)
    row(
        "(d) online RSS, every 30 min"
        if len(frame4) >= 8 * HALF_HOUR_TICKS
        else "(d) online RSS, 8 samples",
        " ".join(f"{r:.1f}" for r in rss) + " MiB",
        "flat",
        growth <= max(5.0, 0.05 * rss[0]) if rss else None,
    )
    if args.tracemalloc:
        traced = [m[2] for m in mem]
        row("(d) traced Python heap", " ".join(f"{t:.2f}" for t in traced) + " MiB", "flat", None)

    offline4 = sorted(map(key, occs4))
    online4 = sorted(online["found"])
    row(
        "online == offline (4x log)",
        f"{len(online4)} vs {len(offline4)} occurrences",
        "equal",
        online4 == offline4,
    )
    delays = online["delays"]
    if delays:
        row(
            "online report delay",
            f"max {max(delays)} ticks, {online['late']} late",
            "<= chronicle's min duration",
            not online["late"],
        )
    row("online finish()", f"{online['finish_ns'] / 1e6:.1f} ms", "", None)
    console.print(table)

    counts = Table(title="occurrences found vs episodes staged")
    for col in ("chronicle", "base found", "base staged", "4x found", "4x staged"):
        counts.add_column(col)
    for name, episodes in EXPECTED.items():
        counts.add_row(
            name,
            str(sum(o.chronicle == name for o in occs)),
            str(sum(staged[e] for e in episodes)),
            str(sum(o.chronicle == name for o in occs4)),
            str(sum(staged4[e] for e in episodes)),
        )
    console.print(counts)
    console.print(f"staged (base): {dict(staged)}")
    load = os.getloadavg()
    console.print(
        f"load average at the end: {load[0]:.2f} {load[1]:.2f} {load[2]:.2f} on {os.cpu_count()} cores"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
