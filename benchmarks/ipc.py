"""``ddp plan`` against plain Fast Downward on the IPC corpus: solved, cost, wall time.

For each problem of ``tests/data/ipc`` (and the four of ``tests/planning/data``), runs
both as fresh processes of this interpreter, with the same time limit: Fast Downward's
own driver as up-fast-downward ships it (``fast-downward.py --alias lama-first DOMAIN
PROBLEM``) and ``python -m ddp.cli plan DOMAIN PROBLEM --json`` (start-up, reading,
translation, search and validation included). Prints one row per problem, the median
ratio of wall times and the largest difference. Targets: ``ddp plan`` solves
everything Fast Downward solves, at most 1 s slower on every problem.

    python benchmarks/ipc.py [--repeat N] [--timeout S] [NAME ...]
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import re
import statistics
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CORPORA = (ROOT / "tests" / "data" / "ipc", ROOT / "tests" / "planning" / "data")
FD = (
    Path(importlib.util.find_spec("up_fast_downward").origin).parent
    / "downward"
    / "fast-downward.py"
)


@dataclass
class Run:
    solved: bool
    cost: int | None
    wall_s: float


def problems(names: list[str]) -> list[tuple[str, Path, Path]]:
    found = []
    for corpus in CORPORA:
        for folder in sorted(p for p in corpus.iterdir() if p.is_dir()):
            for problem in sorted(folder.glob("*.pddl")):
                if problem.name == "domain.pddl" or problem.stem == "unsolvable":
                    continue
                if not names or folder.name in names:
                    found.append((folder.name, folder / "domain.pddl", problem))
    return found


def timed(
    command: list[str], timeout_s: float, cwd: str
) -> tuple[subprocess.CompletedProcess | None, float]:
    start = time.perf_counter()
    try:
        proc = subprocess.run(command, capture_output=True, text=True, timeout=timeout_s, cwd=cwd)
    except subprocess.TimeoutExpired:
        return None, time.perf_counter() - start
    return proc, time.perf_counter() - start


def plain_fd(domain: Path, problem: Path, timeout_s: float) -> Run:
    with tempfile.TemporaryDirectory() as tmp:  # the driver writes output.sas, sas_plan here
        command = [sys.executable, str(FD), "--alias", "lama-first", str(domain), str(problem)]
        proc, wall_s = timed(command, timeout_s, tmp)
    if proc is None or proc.returncode != 0:
        return Run(False, None, wall_s)
    match = re.search(r"Plan cost: (\d+)", proc.stdout)
    return Run(True, int(match.group(1)) if match else None, wall_s)


def ddp_plan(domain: Path, problem: Path, timeout_s: float) -> Run:
    with tempfile.TemporaryDirectory() as tmp:
        command = [sys.executable, "-m", "ddp.cli", "plan", str(domain), str(problem), "--json"]
        proc, wall_s = timed(command, timeout_s, tmp)
    if proc is None or proc.returncode != 0:
        return Run(False, None, wall_s)
    return Run(True, json.loads(proc.stdout).get("cost"), wall_s)


def best(runs: list[Run]) -> Run:
    """The median wall time; solved and cost of the first run (both are deterministic)."""
    return Run(runs[0].solved, runs[0].cost, statistics.median(r.wall_s for r in runs))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("names", nargs="*", help="domain folders (default: all)")
    parser.add_argument("--repeat", type=int, default=3, help="runs per planner (median)")
    parser.add_argument("--timeout", type=float, default=300.0, help="time limit of a run, s")
    args = parser.parse_args()
    print(
        f"{'problem':<34} {'FD':>6} {'cost':>5} {'FD s':>7}   {'ddp':>6} {'cost':>5} {'ddp s':>7}"
        f" {'ratio':>6} {'diff s':>7}"
    )
    ratios, diffs, fd_solved, ddp_solved = [], [], 0, 0
    for name, domain, problem in problems(args.names):
        fd = best([plain_fd(domain, problem, args.timeout) for _ in range(args.repeat)])
        ours = best([ddp_plan(domain, problem, args.timeout) for _ in range(args.repeat)])
        fd_solved += fd.solved
        ddp_solved += ours.solved and fd.solved
        ratio, diff = ours.wall_s / fd.wall_s, ours.wall_s - fd.wall_s
        ratios.append(ratio)
        diffs.append(diff)
        label = f"{name}/{problem.name}"
        print(
            f"{label[:34]:<34} {'solved' if fd.solved else '-':>6} {fd.cost or '':>5} "
            f"{fd.wall_s:>7.2f}   {'solved' if ours.solved else '-':>6} {ours.cost or '':>5} "
            f"{ours.wall_s:>7.2f} {ratio:>6.2f} {diff:>+7.2f}"
            + ("" if ours.cost == fd.cost else "  (cost differs)"),
            flush=True,
        )
    print(
        f"\n{ddp_solved}/{fd_solved} of the problems Fast Downward solves; median ratio "
        f"{statistics.median(ratios):.2f}; largest difference {max(diffs):+.2f} s "
        f"({sum(d <= 1.0 for d in diffs)}/{len(diffs)} within 1 s)"
    )


if __name__ == "__main__":
    main()
