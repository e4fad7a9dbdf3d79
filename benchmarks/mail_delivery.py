"""The mail-delivery mission over several seeds: wall time, simulated time, plan latency.

    python benchmarks/mail_delivery.py [SCENARIO] [--seeds 5] [--fault door_closed ...]

Prints one row per seed (goal status, simulated seconds to the goal, wall seconds of the
whole run, speed-up over real time, planner calls and their logged wall time) and a
summary. Planning is synchronous: its wall time is part of the run's wall time, while
simulation time stands still.
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

MISSION = Path(__file__).resolve().parents[1] / "examples" / "mail_delivery"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scenario", nargs="?", default=str(MISSION), help="folder or .toml")
    parser.add_argument("--seeds", type=int, default=5)
    parser.add_argument("--fault", action="append", default=[], help="NAME[=VALUE]")
    args = parser.parse_args()

    from ddp.domains.office.faults import parse_cli_fault
    from ddp.scenario import run_scenario

    faults = dict(parse_cli_fault(f) for f in args.fault)
    walls, latencies = [], []
    print(
        f"{'seed':>4} {'goal':>12} {'sim s':>7} {'wall s':>7} {'x real':>7} {'plans':>5} "
        f"{'plan s (each)':<24}"
    )
    with tempfile.TemporaryDirectory() as tmp:
        for seed in range(args.seeds):
            start = time.perf_counter()
            run = run_scenario(args.scenario, seed=seed, out=Path(tmp) / f"s{seed}", faults=faults)
            wall = time.perf_counter() - start
            plans = [e["seconds"] for e in run.plan_events if e["event"] == "plan"]
            walls.append(wall)
            latencies += plans
            each = ", ".join(f"{s:.3f}" for s in plans)
            print(
                f"{seed:>4} {run.summary.get('goal_status', '-'):>12} {run.seconds:>7.1f} "
                f"{wall:>7.2f} {run.seconds / wall:>7.0f} {len(plans):>5} {each:<24}"
            )
    print(f"\nwall time per run: median {statistics.median(walls):.2f} s, max {max(walls):.2f} s")
    print(
        f"plan latency (Fast Downward via unified-planning, incl. validation): median "
        f"{statistics.median(latencies):.3f} s, max {max(latencies):.3f} s over "
        f"{len(latencies)} calls"
    )
    print()
    phase_costs(args.scenario)


def phase_costs(scenario: str, seed: int = 1) -> None:
    """Per-tick cost of each loop phase, with and without the deliberative hook."""
    from ddp.scenario import build, load_scenario

    sc = load_scenario(scenario)
    cases = (("behaviors + recognition", ("deliberation", "faults")), ("with deliberation", ()))
    with tempfile.TemporaryDirectory() as tmp:
        for k, (label, skip) in enumerate(cases):
            parts = build(
                sc, seed, Path(tmp) / f"p{k}", clock=time.perf_counter, skip_sections=skip
            )
            result = parts.loop.run(27.0)
            per_tick = {name: 1e6 * v / result.ticks for name, v in result.timings_s.items()}
            text = ", ".join(f"{name} {v:.0f}" for name, v in per_tick.items())
            print(f"{label:<24} µs/tick: {text} (total {sum(per_tick.values()):.0f})")


if __name__ == "__main__":
    main()
