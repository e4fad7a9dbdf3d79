"""The online chronicle recognizer as a closed-loop hook: the robot's own activations in,
``recognized`` events out (to ``facts.jsonl``)."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from ddp.beliefbase.records import BeliefEvent


def occurrence_event(occ: Any) -> dict:
    """A facts.jsonl line for an occurrence (contract: time, event, fact, chronicle, points)."""
    data = occ.to_json(online=True) if hasattr(occ, "to_json") else {}
    event = {
        "time": round(float(occ.time), 9),  # as the other events: 157.7, not 157.70000000000002
        "event": BeliefEvent.RECOGNIZED,
        "fact": occ.fact_atom() if hasattr(occ, "fact_atom") else occ.fact,
        "chronicle": occ.chronicle,
        "points": dict(occ.points),
        "tick": int(occ.tick),
        "fact_time": round(float(occ.fact_time), 9),
        "source": "chronicle",
    }
    if occ.reported_tick is not None:
        event["reported_tick"] = int(occ.reported_tick)
    for key, value in data.items():
        event.setdefault(key, value)
    return event


class RecognitionHook:
    """Feeds the engine's activations to an OnlineRecognizer every tick."""

    def __init__(
        self, chronicle_paths: Sequence[Path], signals: Sequence[str], dt_s: float
    ) -> None:
        from ddp.recognizer import OnlineRecognizer, load_chronicles

        self.chronicles = load_chronicles([Path(p) for p in chronicle_paths])
        self.signals = list(signals)
        self.recognizer = OnlineRecognizer(self.chronicles, signals=self.signals, dt_s=dt_s)
        self.dt_s = dt_s
        self._index: np.ndarray | None = None
        self.occurrences: list[Any] = []
        # callables(occurrence, state), e.g. the belief base taking it as a hypothesis
        self.listeners: list[Any] = []

    def on_start(self, state: Any) -> None:
        names = state.behavior_names
        self._index = np.array([names.index(s) for s in self.signals])
        self.recognizer.read_from(self._index, len(names))  # the engine's rows, as they are
        # tick 0: the initial activations
        self._emit(self.recognizer.push(state.activations), state)

    def on_tick(self, tick: int, time_s: float, state: Any) -> None:
        occurrences = self.recognizer.push(state.engine.activations)
        if occurrences:
            self._emit(occurrences, state)

    def on_finish(self, state: Any) -> None:
        self._emit(self.recognizer.finish(), state)

    def ends(self, occurrence: Any) -> list[Any]:
        """The durative facts the occurrence ends (``FactEnd``s; none for most chronicles)."""
        from ddp.recognizer.spans import occurrence_ends

        chronicle = self.chronicles[occurrence.chronicle]
        return occurrence_ends(occurrence, chronicle) if chronicle.ends else []

    def _emit(self, occurrences: list[Any], state: Any) -> None:
        for occ in occurrences:
            self.occurrences.append(occ)
            event = occurrence_event(occ)
            if occ.reported_tick is not None:
                event["time"] = occ.reported_tick * self.dt_s
            ends = self.ends(occ)
            if ends:  # only chronicles with ``ends``: what the occurrence ends, for replays
                event["ends"] = [e.to_json(self.dt_s) for e in ends]
            state.emit(event)
            for listen in self.listeners:
                listen(occ, state)
