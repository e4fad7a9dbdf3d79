"""Start-up time of the ``ddp`` command (target: ``ddp --help`` within 0.5 s).

Runs each command line several times in a fresh interpreter and prints the median wall
time; ``--imports`` also lists the slowest imports of ``ddp --help`` (python -X importtime).

    python benchmarks/cli_startup.py [--repeat N] [--imports]
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import time

COMMANDS = (
    ["--help"],
    ["plan", "--help"],
    ["shell", "--help"],
)


def wall_s(args: list[str], repeat: int) -> float:
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        subprocess.run([sys.executable, "-m", "ddp.cli", *args], capture_output=True, check=True)
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def slowest_imports(count: int = 8) -> list[tuple[int, str]]:
    proc = subprocess.run(
        [sys.executable, "-X", "importtime", "-m", "ddp.cli", "--help"],
        capture_output=True,
        text=True,
        check=True,
    )
    rows = []
    for line in proc.stderr.splitlines():
        parts = line.split("|")
        if len(parts) == 3 and parts[1].strip().isdigit():
            rows.append((int(parts[1]), parts[2].rstrip()))
    return sorted(rows, reverse=True)[:count]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=7)
    parser.add_argument("--imports", action="store_true")
    args = parser.parse_args()
    baseline = statistics.median(_timed([sys.executable, "-c", "pass"]) for _ in range(args.repeat))
    print(f"python -c pass: {baseline:.3f} s (interpreter start-up)")
    for command in COMMANDS:
        print(f"ddp {' '.join(command):<14} {wall_s(command, args.repeat):.3f} s")
    if args.imports:
        print("slowest imports of ddp --help (cumulative µs):")
        for micros, name in slowest_imports():
            print(f"  {micros:>9}  {name}")


def _timed(argv: list[str]) -> float:
    start = time.perf_counter()
    subprocess.run(argv, capture_output=True, check=True)
    return time.perf_counter() - start


if __name__ == "__main__":
    main()
