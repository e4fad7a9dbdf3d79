"""Start-up time of the ``ddp`` command (targets: ``ddp --help`` within 0.5 s; ``ddp replay``
of a short log within 0.15 s of Python's own start-up).

Runs each command line several times in a fresh interpreter and prints the median wall
time and its difference to ``python -c pass``; the replay case reads a 3-minute 40 Hz
Parquet log (``synthetic_log.py``, written to a temporary directory) with
``chronicles/inroom.chr``. For comparison it also times the imports a Parquet replay
cannot do without (polars, numpy, clingo, lark). ``--imports`` lists the slowest imports
of ``ddp --help`` and of the replay (python -X importtime).

    python benchmarks/cli_startup.py [--repeat N] [--imports]
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent

COMMANDS = [
    ["--help"],
    ["plan", "--help"],
    ["shell", "--help"],
]


def wall_s(args: list[str], repeat: int) -> float:
    return statistics.median(
        _timed([sys.executable, "-m", "ddp.cli", *args]) for _ in range(repeat)
    )


def slowest_imports(args: list[str], count: int = 8) -> list[tuple[int, str]]:
    proc = subprocess.run(
        [sys.executable, "-X", "importtime", "-m", "ddp.cli", *args],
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


def short_log(folder: Path) -> Path:
    """A 3-minute 40 Hz log of the nine Example 1 behaviors, as Parquet."""
    sys.path.insert(0, str(HERE))
    from synthetic_log import generate

    from ddp.logio import write_log

    path = folder / "short.parquet"
    write_log(generate(0.05, 0)[0], path)
    return path


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=7)
    parser.add_argument("--imports", action="store_true")
    args = parser.parse_args()
    baseline = statistics.median(_timed([sys.executable, "-c", "pass"]) for _ in range(args.repeat))
    print(f"python -c pass: {baseline:.3f} s (interpreter start-up)")
    with tempfile.TemporaryDirectory() as tmp:
        log = short_log(Path(tmp))
        replay = ["replay", str(log), "-c", str(ROOT / "chronicles" / "inroom.chr"), "--json"]
        commands = [*COMMANDS, replay]
        for command in commands:
            shown = "replay LOG -c inroom.chr --json" if command is replay else " ".join(command)
            wall = wall_s(command, args.repeat)
            print(f"ddp {shown:<32} {wall:.3f} s  (+{wall - baseline:.3f} s)")
        floor = statistics.median(
            _timed([sys.executable, "-c", "import polars, numpy, clingo, lark"])
            for _ in range(args.repeat)
        )
        print(
            f"{'import polars, numpy, clingo, lark':<36} {floor:.3f} s  (+{floor - baseline:.3f} s)"
        )
        if args.imports:
            for command in (["--help"], replay):
                print(f"slowest imports of ddp {command[0]} (cumulative µs):")
                for micros, name in slowest_imports(command):
                    print(f"  {micros:>9}  {name}")


def _timed(argv: list[str]) -> float:
    start = time.perf_counter()
    subprocess.run(argv, capture_output=True, check=True)
    return time.perf_counter() - start


if __name__ == "__main__":
    main()
