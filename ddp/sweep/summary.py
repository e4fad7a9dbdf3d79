"""A sweep's records as one polars table (``summary.parquet``), one row per run in the
sweep's order, and the pooled figures over all runs.

Columns: ``run, floor, seed, outcome, status, goal, why_not, succeeded, sim_s, ticks,
delivered, letters, false_claims, recognized``; per fact ``F`` (chronicle source)
``F_recall, F_precision, F_latency_s, F_visits, F_found, F_recs, F_correct`` and, with
deliberation, the same as ``F_believed_…`` (belief source); then ``pose_err_p50_m,
pose_err_p95_m, pose_err_max_m, wall_s, setup_s, attempt, error``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from ddp.sweep.judge import FactScore, Source
from ddp.sweep.task import RunRecord

HEAD = (
    "run",
    "floor",
    "seed",
    "outcome",
    "status",
    "goal",
    "why_not",
    "succeeded",
    "sim_s",
    "ticks",
    "delivered",
    "letters",
    "false_claims",
)
TAIL = ("pose_err_p50_m", "pose_err_p95_m", "pose_err_max_m", "wall_s", "setup_s", "attempt")
COSTS = ("wall_s", "setup_s", "attempt")  # what may differ between engines and machines
FACT_FIELDS = ("recall", "precision", "latency_s", "visits", "found", "recs", "correct")


def fact_prefix(fact: str, source: Source) -> str:
    return fact if source is Source.CHRONICLE else f"{fact}_believed"


def fact_keys(records: Sequence[RunRecord]) -> list[tuple[str, Source]]:
    """Every (fact, source) any record scores, facts sorted, the chronicle's first."""
    keys = {(f.fact, f.source) for r in records for f in r.facts}
    order = {Source.CHRONICLE: 0, Source.BELIEF: 1}
    return sorted(keys, key=lambda k: (k[0], order[k[1]]))


def _fact_values(score: FactScore | None) -> list[Any]:
    if score is None:
        return [None] * len(FACT_FIELDS)
    judged = score.judged
    return [
        score.recall,
        score.precision,
        score.latency_mean_s,
        score.visits if judged else None,
        score.found if judged else None,
        score.recs,
        score.correct if judged else None,
    ]


def summary_frame(records: Sequence[RunRecord]) -> Any:
    """The records as a polars DataFrame, in the sweep's order (by ``index``)."""
    import polars as pl

    records = sorted(records, key=lambda r: r.index)
    keys = fact_keys(records)
    columns: dict[str, list[Any]] = {name: [] for name in HEAD}
    columns["recognized"] = []
    for fact, source in keys:
        for f in FACT_FIELDS:
            columns[f"{fact_prefix(fact, source)}_{f}"] = []
    for name in (*TAIL, "error"):
        columns[name] = []
    for r in records:
        for name in HEAD:
            value = getattr(r, name)
            columns[name].append(str(value) if name == "outcome" else value)
        columns["recognized"].append(list(r.recognized))
        scores = {(f.fact, f.source): f for f in r.facts}
        for fact, source in keys:
            values = _fact_values(scores.get((fact, source)))
            for f, v in zip(FACT_FIELDS, values, strict=True):
                columns[f"{fact_prefix(fact, source)}_{f}"].append(v)
        for name in (*TAIL, "error"):
            columns[name].append(getattr(r, name))
    schema: dict[str, Any] = {
        "run": pl.String,
        "floor": pl.String,
        "seed": pl.Int64,
        "outcome": pl.String,
        "status": pl.String,
        "goal": pl.String,
        "why_not": pl.String,
        "succeeded": pl.Boolean,
        "sim_s": pl.Float64,
        "ticks": pl.Int64,
        "delivered": pl.Int64,
        "letters": pl.Int64,
        "false_claims": pl.Int64,
        "recognized": pl.List(pl.String),
    }
    for fact, source in keys:
        p = fact_prefix(fact, source)
        for f in FACT_FIELDS:
            schema[f"{p}_{f}"] = (
                pl.Float64 if f in ("recall", "precision", "latency_s") else pl.Int64
            )
    schema |= {
        "pose_err_p50_m": pl.Float64,
        "pose_err_p95_m": pl.Float64,
        "pose_err_max_m": pl.Float64,
        "wall_s": pl.Float64,
        "setup_s": pl.Float64,
        "attempt": pl.Int64,
        "error": pl.String,
    }
    return pl.DataFrame(columns, schema=schema)


@dataclass(frozen=True)
class Pooled:
    """A fact from one source over all completed runs: counts summed, then the rates."""

    fact: str
    source: Source
    visits: int
    found: int
    recs: int
    correct: int
    latency_mean_s: float | None
    latency_max_s: float | None

    @property
    def recall(self) -> float | None:
        return self.found / self.visits if self.visits else None

    @property
    def precision(self) -> float | None:
        return self.correct / self.recs if self.recs else None


def pooled(records: Sequence[RunRecord]) -> list[Pooled]:
    """Per (fact, source), the figures over every run (``benchmarks/office_floors.py``'s)."""
    out = []
    for fact, source in fact_keys(records):
        scores = [f for r in records for f in r.facts if (f.fact, f.source) == (fact, source)]
        if not all(s.judged for s in scores):
            continue
        lat = [x for s in scores for x in s.latencies_s]
        out.append(
            Pooled(
                fact,
                source,
                sum(s.visits for s in scores),
                sum(s.found for s in scores),
                sum(s.recs for s in scores),
                sum(s.correct for s in scores),
                sum(lat) / len(lat) if lat else None,
                max(lat) if lat else None,
            )
        )
    return out
