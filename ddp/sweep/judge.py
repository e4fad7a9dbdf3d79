"""A run judged by its ground truth: facts against the true region, the pose estimate
against the true pose.

A fact with a rule here is scored against ``truth.parquet``'s ``region`` column:
``InRoom(room)`` holds while the robot is in ``room``, ``InRoom`` (no argument) while it
is in any room, ``InCorridor`` while it is in the corridor. The robot *visits* a place
when it enters it and stays at least ``MIN_VISIT_S`` (the place it starts in is no
entry: nothing to recognize). Per fact and source:

- **recall**: visits during which the fact was taken on for that place (from the entry
  to one tick after the exit), over all visits;
- **precision**: takings-on at a time the robot was, by ground truth, in that place, over
  all takings-on;
- **latency**: from the entry to the first taking-on during the visit.

The sources are ``chronicle`` (the chronicles' recognitions: ``recognized`` events in
``facts.jsonl``) and ``belief`` (what the belief base took on: ``accepted`` and
``asserted``, from a chronicle or from localization). A fact without a rule is counted
(``recs``) but not scored.

>>> import polars as pl
>>> truth = pl.DataFrame({"time": [0.0, 1.0, 2.0, 3.0, 4.0, 5.0],
...                       "region": ["corridor", "rooma", "rooma", "rooma", "corridor", "corridor"]})
>>> events = [{"event": "recognized", "fact": "InRoom(rooma)", "time": 2.0},
...           {"event": "recognized", "fact": "InRoom(rooma)", "time": 5.0}]
>>> s = score_fact(truth, events, "InRoom", Source.CHRONICLE, min_visit_s=1.5)
>>> s.visits, s.found, s.recs, s.correct, s.recall, s.precision, s.latency_mean_s
(1, 1, 2, 1, 1.0, 0.5, 1.0)
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from enum import StrEnum
from typing import Any

import numpy as np

MIN_VISIT_S = 1.5  # a shorter stay (a brush through a doorway) is no visit
CORRIDOR = "corridor"


class Source(StrEnum):
    """Where a fact came from, in ``facts.jsonl``."""

    CHRONICLE = "chronicle"
    """Recognized by a chronicle (``recognized`` events)."""
    BELIEF = "belief"
    """Taken on by the belief base (``accepted`` or ``asserted``: chronicle or localization)."""


EVENTS: dict[Source, frozenset[str]] = {
    Source.CHRONICLE: frozenset({"recognized"}),
    Source.BELIEF: frozenset({"accepted", "asserted"}),
}


def _in_room(region: str) -> str | None:
    return None if region == CORRIDOR else region


def _in_corridor(region: str) -> str | None:
    return region if region == CORRIDOR else None


# fact predicate -> the place a true region is for it (None: the fact does not hold there)
PLACES: dict[str, Callable[[str], str | None]] = {
    "InRoom": _in_room,
    "InCorridor": _in_corridor,
}


@dataclass(frozen=True)
class FactScore:
    """One fact from one source in one run, against ground truth (counts, then rates)."""

    fact: str
    source: Source
    judged: bool  # the fact has a ground-truth rule (else only ``recs`` counts)
    visits: int
    found: int
    recs: int
    correct: int
    latencies_s: tuple[float, ...] = ()

    @property
    def recall(self) -> float | None:
        return self.found / self.visits if self.judged and self.visits else None

    @property
    def precision(self) -> float | None:
        return self.correct / self.recs if self.judged and self.recs else None

    @property
    def latency_mean_s(self) -> float | None:
        return float(np.mean(self.latencies_s)) if self.latencies_s else None

    def to_json(self) -> dict[str, Any]:
        return {
            "fact": self.fact,
            "source": str(self.source),
            "judged": self.judged,
            "visits": self.visits,
            "found": self.found,
            "recs": self.recs,
            "correct": self.correct,
            "latencies_s": list(self.latencies_s),
        }

    @classmethod
    def from_json(cls, d: dict[str, Any]) -> FactScore:
        return cls(
            d["fact"],
            Source(d["source"]),
            d["judged"],
            d["visits"],
            d["found"],
            d["recs"],
            d["correct"],
            tuple(d["latencies_s"]),
        )


def predicate(atom: str) -> tuple[str, tuple[str, ...]]:
    """``"InRoom(roomb)"`` -> ``("InRoom", ("roomb",))``.

    >>> predicate("InRoom(roomb)"), predicate("InCorridor")
    (('InRoom', ('roomb',)), ('InCorridor', ()))
    """
    name, _, rest = atom.partition("(")
    args = tuple(a.strip() for a in rest.rstrip(")").split(",")) if rest else ()
    return name.strip(), args


def visits(
    times: np.ndarray, regions: np.ndarray, place_of: Callable[[str], str | None], min_s: float
) -> list[tuple[str, float, float]]:
    """Entries into a place and stays of at least ``min_s``: ``(place, first, last time)``."""
    if len(times) == 0:
        return []
    dt = float(times[1] - times[0]) if len(times) > 1 else 0.0
    places = np.array([place_of(str(r)) or "" for r in regions], dtype=object)
    change = np.flatnonzero(places[1:] != places[:-1]) + 1
    starts, ends = np.r_[0, change], np.r_[change, len(places)]
    return [
        (str(places[a]), float(times[a]), float(times[b - 1]))
        for a, b in zip(starts.tolist(), ends.tolist(), strict=True)
        if a > 0 and places[a] and (b - a) * dt >= min_s - 1e-9
    ]


def score_fact(
    truth: Any,
    events: Sequence[dict],
    fact: str,
    source: Source,
    min_visit_s: float = MIN_VISIT_S,
) -> FactScore:
    """``fact`` (a predicate name) from ``source`` against the truth's regions."""
    names = EVENTS[source]
    recs = [
        (predicate(str(e["fact"]))[1], float(e["time"]))
        for e in events
        if e.get("event") in names and predicate(str(e.get("fact", "")))[0] == fact
    ]
    place_of = PLACES.get(fact)
    if place_of is None:
        return FactScore(fact, source, False, 0, 0, len(recs), 0)
    times = truth["time"].to_numpy()
    regions = truth["region"].to_numpy()
    dt = float(times[1] - times[0]) if len(times) > 1 else 0.0
    time0 = float(times[0]) if len(times) else 0.0

    def place_at(t: float) -> str | None:
        i = min(max(int(round((t - time0) / dt)) if dt else 0, 0), len(regions) - 1)
        return place_of(str(regions[i]))

    def names_place(args: tuple[str, ...], place: str | None) -> bool:
        return place is not None and (not args or args[0] == place)

    correct = sum(1 for args, t in recs if names_place(args, place_at(t)))
    found, latencies = 0, []
    for place, t0, t1 in visits(times, regions, place_of, min_visit_s):
        hits = [t for args, t in recs if names_place(args, place) and t0 <= t <= t1 + dt]
        if hits:
            found += 1
            latencies.append(round(hits[0] - t0, 9))
    n_visits = len(visits(times, regions, place_of, min_visit_s))
    return FactScore(fact, source, True, n_visits, found, len(recs), correct, tuple(latencies))


def score_facts(
    truth: Any,
    events: Sequence[dict],
    facts: Iterable[str],
    sources: Iterable[Source] = (Source.CHRONICLE,),
) -> tuple[FactScore, ...]:
    """Every fact in ``facts`` and every fact recognized in ``events``, from each source
    (the belief source only for facts with a ground-truth rule), sorted by fact."""
    seen = {
        predicate(str(e.get("fact", "")))[0]
        for e in events
        if e.get("event") in EVENTS[Source.CHRONICLE]
    }
    out = []
    for fact in sorted(set(facts) | seen):
        for source in sources:
            if source is Source.BELIEF and fact not in PLACES:
                continue
            out.append(score_fact(truth, events, fact, source))
    return tuple(out)


def pose_errors_m(truth: Any) -> np.ndarray:
    """Per tick, the distance between the robot's pose estimate (``est_x, est_y``, else
    the odometry) and its true position."""
    est = ("est_x", "est_y") if "est_x" in truth.columns else ("odom_x", "odom_y")
    return np.hypot(
        (truth["x"] - truth[est[0]]).to_numpy(), (truth["y"] - truth[est[1]]).to_numpy()
    )
