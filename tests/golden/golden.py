"""Golden runs: what a scenario run decided, in a form that does not depend on wall time.

A golden file holds, for one scenario and seed, the run.json summary, every facts.jsonl
and plan.jsonl event and the last row of the activation and truth logs, with the fields
that measure wall time (a planner call's ``seconds``) or name local paths removed. The
files in ``tests/data/golden/`` were recorded from the release before the code was
restructured (``python tests/golden/golden.py record``); the test compares a fresh run
with them, so a move of code that changes any decision, event or trajectory shows. The
mail-delivery files were recorded again when Monte Carlo localization came to update
only after 0.2 m or 0.2 rad of motion (the same events and decisions in the same
order; the pose estimate differs by millimetres, events move by up to 0.15 s, and the
runs end within a tick of the earlier ones).
"""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[2]
GOLDEN = ROOT / "tests" / "data" / "golden"
CASES = [("example1", seed) for seed in (0, 1, 2)] + [("mail_delivery", seed) for seed in (0, 1, 2)]
WALL_TIME_KEYS = {"seconds", "plan_seconds"}


def _lines(path: Path) -> list[dict]:
    if not path.exists():
        return []
    return [json.loads(line) for line in path.read_text().splitlines() if line]


def _without_wall_time(event: dict) -> dict:
    if event.get("event") == "plan":
        return {k: v for k, v in event.items() if k != "seconds"}
    return event


def digest(run_dir: Path) -> dict[str, Any]:
    """The decision record of one run directory."""
    import polars as pl

    meta = json.loads((run_dir / "run.json").read_text())
    meta.pop("rules", None)  # paths relative to the run directory
    meta["summary"] = {k: v for k, v in meta["summary"].items() if k not in WALL_TIME_KEYS}
    act = pl.read_parquet(run_dir / "activations.parquet")
    truth = pl.read_parquet(run_dir / "truth.parquet")
    return {
        "run": meta,
        "facts": _lines(run_dir / "facts.jsonl"),
        "plan": [_without_wall_time(e) for e in _lines(run_dir / "plan.jsonl")],
        "ticks": act.height,
        "last_activations": {k: round(v, 9) for k, v in act.row(-1, named=True).items()},
        "last_truth": {
            k: (round(v, 9) if isinstance(v, float) else v)
            for k, v in truth.row(-1, named=True).items()
        },
    }


def run_case(name: str, seed: int, out: Path) -> dict[str, Any]:
    from ddp import run_scenario

    run_scenario(ROOT / "examples" / name, seed=seed, out=out)
    return digest(out)


def record() -> None:  # pragma: no cover - a maintainer's tool, not a test
    import tempfile

    GOLDEN.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp:
        for name, seed in CASES:
            data = run_case(name, seed, Path(tmp) / f"{name}-{seed}")
            (GOLDEN / f"{name}-seed{seed}.json").write_text(json.dumps(data, indent=1) + "\n")
            print(f"recorded {name} seed {seed}")


if __name__ == "__main__":  # pragma: no cover
    if sys.argv[1:] != ["record"]:
        sys.exit("usage: python tests/golden/golden.py record")
    record()
