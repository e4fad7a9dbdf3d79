"""InRoom recognized online against the simulator's ground truth, over many seeds.

    python benchmarks/recognition_accuracy.py [--seeds 20] [--seconds 32]

For each seed, runs examples/example1 (real physics, the robot's own activations fed to
the online recognizer) and compares every ``recognized InRoom`` event with the true
region. A recognition is correct if the robot is in a room at that time and entered it
at most ``--window`` seconds before; recall counts runs that entered a room and got such
a recognition. Prints precision, recall and the latency from true entry to recognition.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

import numpy as np

from ddp.scenario import run_scenario

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "example1"


def evaluate(run, window_s: float) -> dict:
    rooms = [r for r in run.truth["region"].unique().to_list() if r != "corridor"]
    entries = {r: run.first_time_in(r) for r in rooms}
    entry = min((t for t in entries.values() if t is not None), default=None)
    recs = run.recognized("InRoom")
    correct, latencies = 0, []
    for rec in recs:
        region = run.region_at(rec["time"])
        if region != "corridor" and entry is not None and 0 <= rec["time"] - entry <= window_s:
            correct += 1
            latencies.append(rec["time"] - entry)
    return {
        "entered": entry is not None,
        "recs": len(recs),
        "correct": correct,
        "latencies": latencies,
        "fact_times": [r.get("fact_time") for r in recs],
    }


def main() -> None:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("--seeds", type=int, default=20)
    ap.add_argument("--seconds", type=float, default=32.0)
    ap.add_argument("--window", type=float, default=2.0)
    args = ap.parse_args()
    rows = []
    t0 = time.perf_counter()
    with tempfile.TemporaryDirectory() as tmp:
        for seed in range(args.seeds):
            run = run_scenario(EXAMPLE, seed=seed, seconds=args.seconds, out=Path(tmp) / str(seed))
            rows.append(evaluate(run, args.window))
    wall = time.perf_counter() - t0
    recs = sum(r["recs"] for r in rows)
    correct = sum(r["correct"] for r in rows)
    entered = sum(r["entered"] for r in rows)
    found = sum(1 for r in rows if r["entered"] and r["correct"] > 0)
    lat = np.array([x for r in rows for x in r["latencies"]])
    print(
        f"InRoom online recognition, examples/example1, {args.seeds} seeds x {args.seconds:g} s "
        f"({wall:.1f} s wall)"
    )
    print(f"  runs entering a room:  {entered}/{args.seeds}")
    print(f"  recognitions:          {recs} ({correct} correct)")
    print(f"  precision:             {correct / recs if recs else float('nan'):.3f}")
    print(
        f"  recall (within {args.window:g} s): {found / entered if entered else float('nan'):.3f}"
    )
    if len(lat):
        print(
            f"  latency entry->recognized: mean {lat.mean():.2f} s, "
            f"min {lat.min():.2f} s, max {lat.max():.2f} s"
        )


if __name__ == "__main__":
    main()
