"""Sweeps and batch replay: many runs or logs at once, in a process pool or on Ray.

The data flow is the file list: ``cases`` (scenario × floors × seeds, validated before
any run) → ``task`` (one case run and judged in a worker: a :class:`RunRecord`) with
``judge`` (facts and pose against ground truth) → ``engines`` (a process pool or Ray map
the task; results as they finish) → ``driver`` (records written as they arrive) →
``summary`` (one polars table). ``replay`` recognizes chronicles on many logs.

```python
from ddp.sweep import sweep
result = sweep("examples/example1", seeds=range(8), seconds=30, workers=2)
result.frame()      # the summary table (also out/summary.parquet)
```
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ddp.sweep.cases import Case, claim_sweep_dir, make_cases, parse_seeds, validate
from ddp.sweep.driver import SweepResult, run_sweep, write_plan
from ddp.sweep.engines import Done, Engine, Lost, PoolEngine, RayEngine, SerialEngine
from ddp.sweep.judge import FactScore, Source, pose_errors_m, score_fact, score_facts
from ddp.sweep.replay import expand_logs, replay_many
from ddp.sweep.summary import Pooled, pooled, summary_frame
from ddp.sweep.task import Outcome, RunRecord, init_worker, run_case

__all__ = [
    "Case",
    "Done",
    "Engine",
    "FactScore",
    "Lost",
    "Outcome",
    "PoolEngine",
    "Pooled",
    "PreparedSweep",
    "RayEngine",
    "RunRecord",
    "SerialEngine",
    "Source",
    "SweepResult",
    "claim_sweep_dir",
    "engine",
    "expand_logs",
    "make_cases",
    "parse_seeds",
    "pooled",
    "pose_errors_m",
    "prepare_sweep",
    "replay_many",
    "run_case",
    "run_sweep",
    "score_fact",
    "score_facts",
    "summary_frame",
    "sweep",
    "validate",
]


def engine(workers: int = 2, ray: bool | str | None = None) -> Engine:
    """A process pool of ``workers`` (each imports DD&P once), or Ray (``ray``: True for
    a local Ray with ``num_cpus=workers``, or a cluster's address)."""
    from ddp.sweep.engines import check_address

    if ray is not None and ray is not False:
        address = None if ray is True or ray == "" else check_address(str(ray))
        return RayEngine(workers=workers, address=address)
    return PoolEngine(workers=workers, initializer=init_worker)


def sweep(
    scenario: str | Path,
    seeds: Iterable[int],
    arenas: Sequence[str | Path] = (),
    deliveries: Sequence[str] = (),
    seconds: float | None = None,
    workers: int = 2,
    ray: bool | str | None = None,
    out: str | Path | None = None,
    on_record: Callable[[RunRecord], None] | None = None,
    task: Callable[[Case], RunRecord] = run_case,
    engine_: Engine | None = None,
) -> SweepResult:
    """Validate, claim a new sweep directory (``out``, else ``sweeps/<scenario>-<n>``),
    run scenario × floors × seeds on the engine and return the records (also written to
    the sweep directory as they arrive). ``task`` replaces :func:`run_case` (a wrapper
    for fault injection); ``engine_`` the engine made from ``workers`` and ``ray``."""
    seeds = list(seeds)
    if not seeds:
        raise ValueError("no seeds")
    chosen = engine_ if engine_ is not None else engine(workers, ray)
    plan = prepare_sweep(scenario, seeds, arenas, deliveries, seconds, chosen, workers, out)
    return run_sweep(plan.cases, plan.directory, chosen, workers, on_record, task)


@dataclass(frozen=True)
class PreparedSweep:
    """A validated sweep, its directory claimed and ``sweep.json`` written."""

    name: str
    cases: list[Case]
    directory: Path


def prepare_sweep(
    scenario: str | Path,
    seeds: Sequence[int],
    arenas: Sequence[str | Path],
    deliveries: Sequence[str],
    seconds: float | None,
    chosen: Engine,
    workers: int,
    out: str | Path | None,
    **asked: Any,
) -> PreparedSweep:
    """Validate everything (before anything is written), claim the sweep directory and
    write ``sweep.json`` (what was asked, ``asked`` included, and the cases)."""
    name = validate(scenario, seeds[0], arenas, deliveries)
    directory = claim_sweep_dir(out, name)
    cases = make_cases(scenario, seeds, arenas, deliveries, seconds, directory)
    write_plan(
        directory,
        cases,
        chosen.name,
        workers,
        scenario=str(scenario),
        seeds=list(seeds),
        arenas=[str(a) for a in arenas],
        deliveries=list(deliveries),
        seconds=seconds,
        **asked,
    )
    return PreparedSweep(name, cases, directory)
