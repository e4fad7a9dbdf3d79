"""Plain data of the belief base: where a fact came from, the events, the history."""

from __future__ import annotations

import bisect
from collections.abc import Mapping
from dataclasses import dataclass, field
from enum import StrEnum
from typing import Any

from ddp.beliefbase.atoms import Atom


class BeliefEvent(StrEnum):
    """The kinds of belief events written to ``facts.jsonl``."""

    RECOGNIZED = "recognized"
    """A chronicle occurrence: evidence for a fact, decided next (accepted or rejected)."""
    ACCEPTED = "accepted"
    """A hypothesis became a belief (the rules allow it; newer evidence wins)."""
    REJECTED = "rejected"
    """A hypothesis or assertion the rules do not allow; nothing changed (with a reason)."""
    RETRACTED = "retracted"
    """A belief ended (retracted, superseded, or no longer derivable)."""
    ASSERTED = "asserted"
    """A fact from a trusted source (localization, the executor, the domain, the user)."""
    ENDED = "ended"
    """A durative fact's span ended: a chronicle's ``ends`` (the source: that chronicle,
    ``valid_until`` the time its ending point gives)."""


RECOGNIZED, ACCEPTED, REJECTED, RETRACTED, ASSERTED, ENDED = (
    BeliefEvent.RECOGNIZED,
    BeliefEvent.ACCEPTED,
    BeliefEvent.REJECTED,
    BeliefEvent.RETRACTED,
    BeliefEvent.ASSERTED,
    BeliefEvent.ENDED,
)
EVENTS = tuple(BeliefEvent)


@dataclass(frozen=True)
class Source:
    """Where a belief came from: ``kind`` plus kind-specific details.

    Kinds: ``chronicle`` (name, witness points, gestalts), ``localization`` (door,
    distance, pose), ``external`` (who asserted it), ``domain`` (the problem's static
    facts), ``rule`` (derived; the premises).
    """

    kind: str
    detail: Mapping[str, Any] = field(default_factory=dict)

    def to_json(self) -> dict[str, Any]:
        return {"kind": self.kind, **dict(self.detail)}

    @classmethod
    def from_json(cls, data: Mapping[str, Any] | str | None) -> Source:
        if data is None:
            return cls("external")
        if isinstance(data, str):
            return cls(data)
        rest = {k: v for k, v in data.items() if k != "kind"}
        return cls(str(data.get("kind", "external")), rest)

    @classmethod
    def chronicle(
        cls,
        name: str,
        points: Mapping[str, float] | None = None,
        gestalts: list[str] | None = None,
        **extra: Any,
    ) -> Source:
        """A recognized chronicle; ``points`` maps point names to times (s)."""
        detail: dict[str, Any] = {"chronicle": name, "points": dict(points or {})}
        if gestalts:
            detail["gestalts"] = list(gestalts)
        detail.update(extra)
        return cls("chronicle", detail)

    @classmethod
    def from_occurrence(
        cls, occurrence: Any, gestalts: list[str] | None = None, chronicles: Any = None
    ) -> Source:
        """The source of a recognizer ``Occurrence`` (points in ticks and in seconds).

        The gestalts' text comes from ``gestalts`` or, given the ``ChronicleSet``, from the
        chronicle's definition, e.g. ``[t3, t4] rise(GoThruDoor), hi(CloseToDoor)``.
        """
        if gestalts is None and chronicles is not None:
            for chronicle in getattr(chronicles, "chronicles", chronicles):
                if getattr(chronicle, "name", None) == occurrence.chronicle:
                    gestalts = gestalt_texts(chronicle)
        points = dict(occurrence.points)
        return cls.chronicle(
            occurrence.chronicle,
            points_in_seconds(points, occurrence.tick, occurrence.time),
            gestalts,
            point_ticks=points,
            tick=occurrence.tick,
            fact_time=occurrence.fact_time,
        )

    @classmethod
    def external(cls, who: str = "user") -> Source:
        return cls("external", {"by": who})

    @classmethod
    def rule(cls, premises: list[Atom]) -> Source:
        return cls("rule", {"premises": [str(p) for p in premises]})

    def describe(self) -> str:
        """One line for ``why``; times in seconds."""
        d = self.detail
        if self.kind == "chronicle":
            points = ", ".join(f"{k}={_seconds(v)}" for k, v in d.get("points", {}).items())
            text = f"chronicle {d.get('chronicle', '?')}"
            text += f" with witness points {points}" if points else ""
            if d.get("gestalts"):
                text += "; gestalts: " + "; ".join(d["gestalts"])
            return text
        if self.kind == "localization":  # the domain's details, whatever they are
            where = _details({k: v for k, v in d.items() if k != "pose"})
            return "localization" + (f": {where}" if where else "")
        if self.kind == "rule":
            return "derived by a rule from " + ", ".join(d.get("premises", []))
        if self.kind == "external":
            return f"external input (by {d.get('by', 'unknown')})"
        if self.kind == "domain":
            return "the planning problem's initial state"
        if self.kind == "executor":
            text = f"the executor (operator {d.get('operator', '?')})"
            if d.get("why"):
                text += f": {d['why']}"
            rest = _details({k: v for k, v in d.items() if k not in ("operator", "why")})
            return text + (f"; {rest}" if rest else "")
        rest = _details(d)
        return self.kind + (f": {rest}" if rest else "")


def points_in_seconds(points: Mapping[str, Any], tick: Any, time_s: Any) -> dict[str, Any]:
    """Witness points in ticks as seconds, given the recognition point's ``tick`` and its
    time (the log's time starting at 0); as given if they are not numbers.

    >>> points_in_seconds({"t0": 4, "t1": 8}, 8, 0.2)
    {'t0': 0.1, 't1': 0.2}
    """
    if not all(_is_number(v) for v in points.values()) or not _is_number(tick):
        return dict(points)
    if not _is_number(time_s):
        return dict(points)
    if tick == 0:  # every point is the recognition point's tick
        return {k: round(float(time_s), 6) for k in points}
    dt_s = float(time_s) / float(tick)
    return {k: round(float(v) * dt_s, 6) for k, v in points.items()}


def _is_number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


def _seconds(value: Any) -> str:
    return f"{value:g} s" if _is_number(value) else str(value)


def _details(detail: Mapping[str, Any]) -> str:
    """``door doora, distance_m 0.58``: details as words, lists and objects flattened."""

    def shown(value: Any) -> str:
        if isinstance(value, Mapping):
            return ", ".join(f"{k} {shown(v)}" for k, v in value.items())
        if isinstance(value, list | tuple):
            return "[" + ", ".join(shown(v) for v in value) + "]"
        if isinstance(value, float):
            return f"{value:g}"
        return str(value)

    return ", ".join(f"{k} {shown(v)}" for k, v in detail.items())


def gestalt_texts(chronicle: Any) -> list[str]:
    """A recognizer chronicle's gestalts as text, ``[t4, t] fall(GoThruDoor)``, with its
    absences (``no rise(X)``) and alternatives (``[a, b] hi(X) or rise(Y)``)."""
    texts = []
    for gestalt in chronicle.gestalts:
        items = ", ".join(str(item) for item in gestalt.items)
        texts.append(f"[{gestalt.start}, {gestalt.end}] {items}")
    for choice in getattr(chronicle, "choices", ()):
        texts.append(f"[{choice.start}, {choice.end}] {choice}")
    return texts


@dataclass(frozen=True)
class Event:
    """One change of the belief base, a line of ``facts.jsonl``."""

    time: float
    event: BeliefEvent
    fact: str
    source: Source | None = None
    reason: str | None = None

    def to_json(self) -> dict[str, Any]:
        return {
            "time": round(self.time, 6),
            "event": self.event,
            "fact": self.fact,
            "source": self.source.to_json() if self.source else None,
            "reason": self.reason,
        }

    @classmethod
    def from_json(cls, data: Mapping[str, Any]) -> Event:
        """Read a facts.jsonl object; a source given as a kind name (``"chronicle"``) takes
        its details from the object's other keys (``chronicle``, ``points``, ...)."""
        return cls(
            float(data["time"]),
            BeliefEvent(str(data["event"])),
            str(data["fact"]),
            _source_of(data),
            data.get("reason"),
        )


_SOURCE_KEYS = ("chronicle", "points", "gestalts", "tick", "fact_time", "reported_tick", "ends")


def _source_of(row: Mapping[str, Any]) -> Source | None:
    raw = row.get("source")
    if isinstance(raw, Mapping):
        return Source.from_json(raw)
    extra = {k: row[k] for k in _SOURCE_KEYS if k in row}
    if raw is None and not extra:
        return None
    if isinstance(extra.get("points"), Mapping) and "tick" in row:
        # the recognizer's flat line: points in ticks, kept as point_ticks, shown in seconds
        ticks = dict(extra["points"])
        when = row.get("reported_tick") or row["tick"]
        extra["points"] = points_in_seconds(ticks, when, row.get("time"))
        if extra["points"] != ticks:
            extra["point_ticks"] = ticks
    return Source(str(raw or ("chronicle" if "chronicle" in row else "external")), extra)


@dataclass
class Belief:
    """One period during which an atom was believed: ``[since, until)``."""

    atom: Atom
    since: float
    source: Source
    until: float | None = None
    end_reason: str | None = None
    valid_from: float | None = None  # when the fact started to hold, if the source says
    valid_until: float | None = None  # when it stopped holding (a chronicle's ``ends``)

    def covers(self, time_s: float) -> bool:
        return self.since <= time_s and (self.until is None or time_s < self.until)


class History:
    """Every belief period and every event, for questions about past times."""

    def __init__(self) -> None:
        self.events: list[Event] = []
        self._periods: dict[Atom, list[Belief]] = {}
        self._times: list[float] = []  # event times, non-decreasing

    def record(self, event: Event) -> None:
        self.events.append(event)
        self._times.append(event.time)

    def open(self, belief: Belief) -> None:
        self._periods.setdefault(belief.atom, []).append(belief)

    def close(
        self, atom: Atom, time_s: float, reason: str | None, valid_until: float | None = None
    ) -> Belief | None:
        periods = self._periods.get(atom)
        if periods and periods[-1].until is None:
            periods[-1].until = time_s
            periods[-1].end_reason = reason
            periods[-1].valid_until = valid_until
            return periods[-1]
        return None

    def current(self, atom: Atom) -> Belief | None:
        periods = self._periods.get(atom)
        return periods[-1] if periods and periods[-1].until is None else None

    def periods(self, atom: Atom) -> list[Belief]:
        return list(self._periods.get(atom, ()))

    def believed_at(self, time_s: float) -> list[Atom]:
        """Atoms believed at ``time_s`` (a belief retracted at t no longer holds at t)."""
        return sorted(a for a, ps in self._periods.items() if any(p.covers(time_s) for p in ps))

    def belief_at(self, atom: Atom, time_s: float) -> Belief | None:
        for period in self._periods.get(atom, ()):
            if period.covers(time_s):
                return period
        return None

    def events_until(self, time_s: float) -> list[Event]:
        return self.events[: bisect.bisect_right(self._times, time_s)]

    def events_of(self, atom: Atom) -> list[Event]:
        text = str(atom)
        return [e for e in self.events if e.fact == text]

    @property
    def atoms(self) -> list[Atom]:
        return sorted(self._periods)
