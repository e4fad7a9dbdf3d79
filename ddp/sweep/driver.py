"""A sweep driven: cases handed to an engine, records written as they arrive.

The sweep directory holds ``sweep.json`` (what was asked), a run directory per case,
``records.jsonl`` (one :class:`~ddp.sweep.task.RunRecord` a line, appended and flushed
as each run finishes: a crash keeps what finished), ``summary.parquet`` (rewritten
atomically as records arrive, at most once a second, and at the end) and
``.attempts/`` (one line per attempt at a case).
"""

from __future__ import annotations

import json
import os
import time
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

from ddp.sweep.cases import Case
from ddp.sweep.engines import Done, Engine, Lost
from ddp.sweep.summary import summary_frame
from ddp.sweep.task import Outcome, RunRecord, failed_record, run_case

SUMMARY_EVERY_S = 1.0


@dataclass
class SweepResult:
    """What a sweep yielded: a record per case, in the cases' order."""

    out: Path
    records: list[RunRecord]
    wall_s: float
    engine: str
    workers: int
    retried: list[RunRecord] = field(default_factory=list)  # a worker died, then it ran

    @property
    def failed(self) -> list[RunRecord]:
        """The runs that could not complete."""
        return [r for r in self.records if r.outcome is Outcome.FAILED]

    def frame(self) -> Any:
        return summary_frame(self.records)


def write_plan(out: Path, cases: Sequence[Case], engine: str, workers: int, **asked: Any) -> None:
    """``sweep.json``: what was asked, and the cases (written once, at the start)."""
    data = {
        **asked,
        "engine": engine,
        "workers": workers,
        "cases": [asdict(c) for c in cases],
    }
    _write_atomic(out / "sweep.json", (json.dumps(data, indent=2) + "\n").encode())


def _write_atomic(path: Path, data: bytes) -> None:
    tmp = path.with_name(f".{path.name}.tmp")
    tmp.write_bytes(data)
    os.replace(tmp, path)


def write_summary(out: Path, records: Sequence[RunRecord]) -> None:
    """``summary.parquet``, replaced atomically."""
    tmp = out / ".summary.parquet.tmp"
    summary_frame(records).write_parquet(tmp)
    os.replace(tmp, out / "summary.parquet")


def run_sweep(
    cases: Sequence[Case],
    out: Path,
    engine: Engine,
    workers: int,
    on_record: Callable[[RunRecord], None] | None = None,
    task: Callable[[Case], RunRecord] = run_case,
) -> SweepResult:
    """Run every case on ``engine`` (``task`` is the function it maps: :func:`run_case`,
    or a wrapper of it for fault injection), writing each record as it arrives; a case
    the engine lost is a failed record that says why."""
    t0 = time.perf_counter()
    records: dict[int, RunRecord] = {}
    last_summary = time.monotonic()
    try:
        with open(out / "records.jsonl", "a", encoding="utf-8") as log:
            for result in engine.map(task, cases):
                case = cases[result.index]
                if isinstance(result, Done):
                    record = result.value
                else:
                    assert isinstance(result, Lost)
                    record = failed_record(case, result.reason, result.attempts)
                records[case.index] = record
                log.write(json.dumps(record.to_json()) + "\n")
                log.flush()
                if time.monotonic() - last_summary >= SUMMARY_EVERY_S:
                    write_summary(out, list(records.values()))
                    last_summary = time.monotonic()
                if on_record is not None:
                    on_record(record)
    finally:
        write_summary(out, list(records.values()))
    ordered = [records[c.index] for c in cases if c.index in records]
    return SweepResult(
        out,
        ordered,
        time.perf_counter() - t0,
        engine.name,
        workers,
        retried=[r for r in ordered if r.attempt > 1],
    )
