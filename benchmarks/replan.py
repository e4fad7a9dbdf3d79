"""Replanning latency: from the belief base's current state to a validated plan.

For office problems of 5, 20 and 50 rooms: a belief base over the problem's atoms, the
robot's situation changed (it is in a room, holding a letter), then the timed step the
executor repeats on every replan: ``problem_from_beliefs(belief_base, problem)`` + ``plan_problem``
(planner call and unified-planning's validation). The domain and problem are parsed once.

    python benchmarks/replan.py [--repeat N] [--planner NAME ...]
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

from ddp.beliefbase import Source
from ddp.domains.office.problems import office_problem
from ddp.planning import belief_base_for, plan_problem, problem_from_beliefs, read_problem

ROOT = Path(__file__).resolve().parents[1]
OFFICE = ROOT / "domains" / "pddl" / "office"


def measure(rooms: int, planner: str, repeat: int) -> dict[str, float]:
    problem = read_problem(OFFICE / "domain.pddl", OFFICE / "problems" / f"office-{rooms}.pddl")
    base = belief_base_for(problem, [OFFICE / "beliefs.lp"])
    letter, (here, _there) = next(iter(office_problem(rooms).letters.items()))
    base.add_hypothesis(f"InRoom({here})", 10.0, Source.chronicle("inroom"))
    base.assert_external(f"Carrying({letter})", 11.0)
    state_s, total_s, lengths = [], [], set()
    for _ in range(repeat):
        start = time.perf_counter()
        current = problem_from_beliefs(base, problem)
        built = time.perf_counter()
        result = plan_problem(current, planner)
        done = time.perf_counter()
        if not result.solved:
            raise SystemExit(f"{planner} on {rooms} rooms: {result.status} {result.message}")
        state_s.append(built - start)
        total_s.append(done - start)
        lengths.add(len(result.actions))
    return {
        "state_ms": statistics.median(state_s) * 1e3,
        "median_ms": statistics.median(total_s) * 1e3,
        "max_ms": max(total_s) * 1e3,
        "plan_length": max(lengths),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=10)
    parser.add_argument("--planner", nargs="*", default=["fast-downward", "pyperplan"])
    args = parser.parse_args()
    print(
        f"{'planner':<24} {'rooms':>5} {'state ms':>9} {'median ms':>10} {'max ms':>8} {'steps':>6}"
    )
    for planner in args.planner:
        sizes = (
            (5, 20) if planner.startswith("pyperplan") else (5, 20, 50)
        )  # pyperplan: seconds at 50
        for rooms in sizes:
            m = measure(rooms, planner, args.repeat)
            print(
                f"{planner:<24} {rooms:>5} {m['state_ms']:>9.2f} {m['median_ms']:>10.1f}"
                f" {m['max_ms']:>8.1f} {m['plan_length']:>6}"
            )


if __name__ == "__main__":
    main()
