"""Wide logs and bounded work: figures for the "linear, bounded" claims of the log readers.

- ``read_log`` (read + validate) of CSV logs 1,000 to 20,000 columns wide: the time
  should grow linearly with the width (the issue measured 93 s at 20,000);
- ``ddp plot`` of logs with 200 and 2,000 signals (at most ``MAX_PANELS`` lanes drawn);
- a 24-literal shell query over 50 doors (refused as too large instead of running out
  of memory).

    python benchmarks/wide_logs.py [--rows N] [--widths 1000,5000,20000]
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

import numpy as np
import polars as pl


def wide_csv(path: Path, width: int, rows: int) -> None:
    rng = np.random.default_rng(0)
    data = {"time": np.arange(rows) * 0.025}
    data.update({f"s{i}": rng.random(rows) for i in range(width)})
    pl.DataFrame(data).write_csv(path)


def seconds(action) -> float:
    start = time.perf_counter()
    action()
    return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rows", type=int, default=100)
    parser.add_argument("--widths", default="1000,5000,20000")
    args = parser.parse_args()

    from ddp.beliefbase import BeliefBase, Shell, Source
    from ddp.cli import main as ddp
    from ddp.cli.plot import MAX_PANELS
    from ddp.logio import read_log

    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        print(f"read_log of a CSV with {args.rows} rows:")
        for width in (int(w) for w in args.widths.split(",")):
            path = folder / f"w{width}.csv"
            wide_csv(path, width, args.rows)
            took = seconds(lambda p=path: read_log(p))
            print(f"  {width:>6} columns  {took:7.2f} s  ({took / width * 1e6:6.1f} µs a column)")
        print(f"ddp plot (at most {MAX_PANELS} panels):")
        for width in (200, 2000):
            path = folder / f"p{width}.parquet"
            frame = pl.DataFrame(
                {"time": np.arange(400) * 0.025, **{f"s{i}": np.zeros(400) for i in range(width)}}
            )
            frame.write_parquet(path)
            took = seconds(lambda p=path: ddp(["plot", str(p), "--out", str(folder / "p.png")]))
            print(f"  {width:>6} signals  {took:7.2f} s")
    doors = [f"DoorOf(door{i}, room{i})" for i in range(50)]
    base = BeliefBase()
    base.seed(doors, 0.0, Source("domain"))
    shell = Shell(base)
    query = "?- " + ", ".join(f"DoorOf(D{i}, R{i})" for i in range(24)) + "."
    answer: list[str] = []
    took = seconds(lambda: answer.append(shell.execute(query)))
    print(f"24-literal query over 50 facts: {took:.2f} s, {answer[0][:60]}...")


if __name__ == "__main__":
    main()
