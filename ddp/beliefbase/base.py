"""The belief base: facts with time and provenance, decided by ASP rules.

Policy (the rules say which facts are exclusive or in conflict; this says what happens):

- evidence (a recognized hypothesis, an external assertion, localization) for a fact
  that is *exclusive* with believed facts wins: the older facts are retracted
  ("superseded by ...");
- evidence that *conflicts* with a believed fact (or breaks an integrity constraint) is
  rejected, with the reason;
- derived facts (``infer`` rules, e.g. ``At(d) ⇒ CloseTo(r)``) come and go with their
  premises;
- nothing here raises on a conflict: every change returns its events (an atom with the
  wrong number of arguments, ``InRoom(rooma, roomb)``, is a ``rejected`` event too).

Every path in goes through the same checks: ``add_hypothesis`` and ``assert_external``
(the recognizer, localization, the executor, the shell) through the rules; ``seed``,
``declare`` and the replay of a log (``apply_event``) refuse what the policy would never
have let in, an atom of the wrong arity (:class:`AtomError`) or believed facts that
cannot hold together (:class:`BeliefConflict`).

Times are simulation seconds and never go backwards (an earlier time is taken as the
latest one seen). A fact is "believed at t" from the event that accepted it to the event
that retracted it; when the fact itself started to hold (e.g. a chronicle's ``InRoom[24]``
recognized at 28) is kept as ``valid_from``.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ddp.beliefbase.atoms import Atom, AtomError
from ddp.beliefbase.query import match_query, parse_query
from ddp.beliefbase.records import (
    ACCEPTED,
    ASSERTED,
    ENDED,
    RECOGNIZED,
    REJECTED,
    RETRACTED,
    Belief,
    BeliefEvent,
    Event,
    History,
    Source,
)
from ddp.beliefbase.signature import Signature
from ddp.beliefbase.solver import Decision, Limits, RuleSolver
from ddp.errors import DDPError

DERIVED_GONE = "its premises no longer hold"


class BeliefConflict(DDPError, ValueError):
    """Facts believed together that the rules make exclusive (a log or a seed that breaks
    the rules): bad input."""

    exit_code = 2


def clash_text(decision: Decision) -> str:
    """``InRoom(rooma) and InRoom(roomb) cannot hold together (group place)``."""
    if not decision.satisfiable:
        return "the believed facts violate an integrity constraint of the rules"
    groups: dict[str, list[Atom]] = {}
    pairs: set[tuple[Atom, Atom]] = set()
    for atom, other in decision.clashes:
        if isinstance(other, str):
            groups.setdefault(other, []).append(atom)
        else:
            pairs.add((min(atom, other), max(atom, other)))
    texts = [
        " and ".join(map(str, sorted(members))) + f" cannot hold together ({group})"
        for group, members in sorted(groups.items())
    ]
    texts += [f"{a} and {b} cannot hold together (exclusive)" for a, b in sorted(pairs)]
    return "; ".join(texts)


@dataclass
class Explanation:
    """The answer to ``why``: status, source and the story of one atom."""

    atom: Atom
    status: str  # believed | derived | rejected | retracted | unknown
    since: float | None = None
    source: Source | None = None
    reason: str | None = None
    valid_from: float | None = None
    events: list[Event] = field(default_factory=list)

    def describe(self) -> str:
        lines = [
            f"{self.atom}: {self.status}"
            + (f" since {self.since:g} s" if self.since is not None else "")
        ]
        if self.source is not None:
            lines.append(f"  source: {self.source.describe()}")
        if self.valid_from is not None:
            lines.append(f"  holds from {self.valid_from:g} s (as the source says)")
        if self.reason:
            lines.append(f"  reason: {self.reason}")
        return "\n".join(lines)


class BeliefBase:
    """Ground facts with their times, sources and statuses, kept consistent by clingo.

    ``rules`` are domain rules files (the generic policy file is always loaded first);
    ``atoms`` pre-declares the vocabulary so that no later change needs grounding;
    ``limits`` bound clingo's work (:class:`~ddp.beliefbase.solver.Limits`).
    """

    def __init__(
        self,
        rules: Iterable[str | Path] = (),
        atoms: Iterable[Atom | str] = (),
        limits: Limits | None = None,
    ) -> None:
        self._solver = RuleSolver(rules, limits)
        self.signature = Signature(self._solver.arities)
        self.history = History()
        self._believed: dict[Atom, Belief] = {}
        self._derived: dict[Atom, tuple[Atom, ...]] = {}
        self.time_s = 0.0
        self.declare(atoms)

    # -- set-up ------------------------------------------------------------------------
    @property
    def rule_paths(self) -> list[Path]:
        return list(self._solver.rule_paths)

    def problem(self, atom: Atom | str) -> str | None:
        """Why ``atom`` cannot be in this belief base (its arity), None if it can."""
        return self.signature.problem(Atom.parse(atom))

    def declare(self, atoms: Iterable[Atom | str]) -> None:
        """Add atoms to the vocabulary at once (one grounding for all of them); an atom of
        the wrong arity is an :class:`AtomError`."""
        parsed = []
        for item in atoms:
            atom = Atom.parse(item)
            problem = self.signature.problem(atom)
            if problem is not None:
                raise AtomError(problem)
            self.signature.add(atom)
            parsed.append(atom)
        self._solver.declare(parsed)

    def seed(self, atoms: Iterable[Atom | str], time_s: float, source: Source) -> list[Event]:
        """Assert many facts at once (e.g. the problem's static facts), one solve in all;
        facts that cannot hold together are a :class:`BeliefConflict` (nothing changes)."""
        atoms = list(dict.fromkeys(Atom.parse(a) for a in atoms))
        self.declare(atoms)
        new = [a for a in atoms if a not in self._believed]
        for atom in new:
            self._solver.set_believed(atom, True)
        decision = self._solver.decide(None)
        if decision.clashes or not decision.satisfiable:
            for atom in new:
                self._solver.set_believed(atom, False)
            raise BeliefConflict(f"cannot seed these facts: {clash_text(decision)}")
        time_s = self._advance(time_s)
        events = []
        for atom in new:
            self._believe(atom, time_s, source, None)
            events.append(Event(time_s, ASSERTED, str(atom), source))
        events += self._derive(decision.inferred, time_s)
        return self._log(events)

    # -- changes -----------------------------------------------------------------------
    def add_hypothesis(
        self, atom: Atom | str, time_s: float, source: Source, valid_from: float | None = None
    ) -> list[Event]:
        """Evidence for a fact (e.g. a recognized chronicle): recognized, then accepted or rejected."""
        atom = Atom.parse(atom)
        time_s = self._advance(time_s)
        events = [Event(time_s, RECOGNIZED, str(atom), source)]
        return self._log(events + self._decide(atom, time_s, source, ACCEPTED, valid_from))

    def assert_external(
        self, atom: Atom | str, time_s: float, source: Source | None = None
    ) -> list[Event]:
        """An external fact (user, other agents, localization): asserted, or rejected."""
        atom = Atom.parse(atom)
        time_s = self._advance(time_s)
        source = source or Source.external()
        return self._log(self._decide(atom, time_s, source, ASSERTED, None))

    def retract(self, atom: Atom | str, time_s: float, reason: str = "retracted") -> list[Event]:
        """Stop believing a fact; no events if it was not believed (derived facts cannot be)."""
        atom = Atom.parse(atom)
        time_s = self._advance(time_s)
        if atom not in self._believed:
            return []
        events = [self._unbelieve(atom, time_s, reason)]
        events += self._derive(self._solver.decide(None).inferred, time_s)
        return self._log(events)

    def end(
        self,
        fact: Atom | str,
        time_s: float,
        source: Source,
        valid_until: float | None = None,
        any_args: bool = False,
    ) -> list[Event]:
        """A durative fact's span ended (a chronicle's ``ends``): an ``ended`` event for each
        believed atom that is ``fact`` (with ``any_args``: any atom of its predicate).

        ``valid_until`` is when the fact stopped holding (the ending point's time); a
        belief that started to hold at or after it (``valid_from``, else ``since``) is not
        ended, as a span ends only at an end after its start. No events when nothing matches.
        """
        fact = Atom.parse(fact)
        time_s = self._advance(time_s)
        name = source.detail.get("chronicle") if source.kind == "chronicle" else None
        reason = f"ended by {name}" if name else "ended"
        events = []
        for atom in sorted(self._believed):
            if atom != fact and not (any_args and atom.predicate == fact.predicate):
                continue
            belief = self._believed[atom]
            start = belief.since if belief.valid_from is None else belief.valid_from
            if valid_until is not None and start >= valid_until:
                continue
            self._believed.pop(atom)
            self.history.close(atom, time_s, reason, valid_until)
            self._solver.set_believed(atom, False)
            detail = dict(source.detail)
            if valid_until is not None:
                detail["valid_until"] = valid_until
            events.append(Event(time_s, ENDED, str(atom), Source(source.kind, detail), reason))
        if events:
            events += self._derive(self._solver.decide(None).inferred, time_s)
        return self._log(events)

    def _decide(
        self, atom: Atom, time_s: float, source: Source, verb: BeliefEvent, valid_from: float | None
    ) -> list[Event]:
        if atom in self._believed:
            return []
        problem = self.signature.problem(atom)
        if problem is not None:
            return [Event(time_s, REJECTED, str(atom), source, problem)]
        self.declare([atom])
        decision = self._solver.decide(atom)
        if not decision.accepted:
            reasons = [
                f"conflicts with {g}: {r}" if g in self._believed else r
                for g, r in decision.reasons
            ]
            return [Event(time_s, REJECTED, str(atom), source, "; ".join(reasons) or "rejected")]
        events = [self._unbelieve(g, time_s, f"superseded by {atom}") for g in decision.displaced]
        self._believe(atom, time_s, source, valid_from)
        events.append(Event(time_s, verb, str(atom), source))
        return events + self._derive(decision.inferred, time_s)

    def _believe(self, atom: Atom, time_s: float, source: Source, valid_from: float | None) -> None:
        if atom in self._derived:  # now believed directly
            del self._derived[atom]
            self.history.close(atom, time_s, "believed directly")
        belief = Belief(atom, time_s, source, valid_from=valid_from)
        self._believed[atom] = belief
        self.history.open(belief)
        self._solver.set_believed(atom, True)

    def _unbelieve(self, atom: Atom, time_s: float, reason: str) -> Event:
        belief = self._believed.pop(atom)
        self.history.close(atom, time_s, reason)
        self._solver.set_believed(atom, False)
        return Event(time_s, RETRACTED, str(atom), belief.source, reason)

    def _derive(self, inferred: Mapping[Atom, tuple[Atom, ...]], time_s: float) -> list[Event]:
        """Events for derived facts that appeared or vanished."""
        now = {h: p for h, p in inferred.items() if h not in self._believed}
        events = []
        for atom in sorted(set(self._derived) - set(now)):
            source = Source.rule(list(self._derived.pop(atom)))
            self.history.close(atom, time_s, DERIVED_GONE)
            events.append(Event(time_s, RETRACTED, str(atom), source, DERIVED_GONE))
        for atom in sorted(set(now) - set(self._derived)):
            source = Source.rule(list(now[atom]))
            self.history.open(Belief(atom, time_s, source))
            events.append(Event(time_s, ACCEPTED, str(atom), source))
        self._derived.update(now)
        return events

    def _advance(self, time_s: float) -> float:
        self.time_s = max(self.time_s, float(time_s))
        return self.time_s

    def _log(self, events: list[Event]) -> list[Event]:
        for event in events:
            self.history.record(event)
        return events

    # -- replay ------------------------------------------------------------------------
    @classmethod
    def from_events(
        cls, events: Iterable[Mapping[str, Any] | Event], rules: Iterable[str | Path] = ()
    ) -> BeliefBase:
        """Rebuild a belief base from logged events (``facts.jsonl``), trusting their decisions."""
        parsed = [e if isinstance(e, Event) else Event.from_json(e) for e in events]
        base = cls(rules, dict.fromkeys(Atom.parse(e.fact) for e in parsed))
        for event in parsed:
            base.apply_event(event)
        return base

    def apply_event(self, event: Event) -> None:
        """Apply one logged event as it was decided; the rules only check that what it makes
        believed can hold together (else :class:`BeliefConflict`, nothing changed)."""
        atom = Atom.parse(event.fact)
        source = event.source or Source.external()
        if event.event == REJECTED and self.signature.problem(atom) is not None:
            # a run rejects an atom of the wrong arity: recorded, never declared
            time_s = self._advance(event.time)
            self.history.record(Event(time_s, event.event, str(atom), source, event.reason))
            return
        self.declare([atom])
        time_s = self._advance(event.time)
        derived = source.kind == "rule"
        if event.event in (ACCEPTED, ASSERTED):
            if derived and atom not in self._believed and atom not in self._derived:
                premises = tuple(Atom.parse(p) for p in source.detail.get("premises", []))
                self._derived[atom] = premises
                self.history.open(Belief(atom, time_s, source))
            elif not derived and atom not in self._believed:
                self._solver.set_believed(atom, True)
                decision = self._solver.decide(None)
                if decision.clashes or not decision.satisfiable:
                    self._solver.set_believed(atom, False)
                    raise BeliefConflict(
                        f"{event.event} {atom} breaks the rules: {clash_text(decision)} "
                        "(a run retracts the older fact first)"
                    )
                self._believe(atom, time_s, source, source.detail.get("fact_time"))
        elif event.event == ENDED:
            if atom in self._believed:
                self._believed.pop(atom)
                until = source.detail.get("valid_until")
                self.history.close(atom, time_s, event.reason or "ended", until)
                self._solver.set_believed(atom, False)
        elif event.event == RETRACTED:
            if atom in self._believed and not derived:
                self._unbelieve(atom, time_s, event.reason or "retracted")
            elif atom in self._derived and derived:
                del self._derived[atom]
                self.history.close(atom, time_s, event.reason or DERIVED_GONE)
        self.history.record(Event(time_s, event.event, str(atom), source, event.reason))

    # -- questions ---------------------------------------------------------------------
    def holds(self, atom: Atom | str, at: float | None = None) -> bool:
        """Is the fact believed (directly or derived), now or at time ``at``?"""
        atom = Atom.parse(atom)
        if at is None:
            return atom in self._believed or atom in self._derived
        return self.history.belief_at(atom, at) is not None

    def atoms(self, at: float | None = None) -> list[Atom]:
        """Everything believed (directly or derived), now or at time ``at``."""
        if at is None:
            return sorted({*self._believed, *self._derived})
        return self.history.believed_at(at)

    def spans(self, pattern: str | None = None) -> list[Belief]:
        """The periods believed of every atom matching ``pattern`` (``InRoom(X)``; None:
        every atom), ordered by atom and start: ``since`` .. ``until`` (None while
        believed), with ``valid_from`` / ``valid_until`` when the sources say."""
        atoms = self.history.atoms
        if pattern is not None:
            literals = parse_query(pattern)
            atoms = [a for a in atoms if match_query(literals, [a])]
        return [p for a in atoms for p in self.history.periods(a)]

    def derived(self) -> dict[Atom, tuple[Atom, ...]]:
        """The facts currently derived by rules, with their premises."""
        return dict(self._derived)

    def query(self, pattern: str, at: float | None = None) -> list[dict[str, str]]:
        """Answers to ``InRoom(X)`` or ``DoorOf(D, R), InRoom(R)``: one dict per binding."""
        return match_query(parse_query(pattern), self.atoms(at))

    def why(self, atom: Atom | str, at: float | None = None) -> Explanation:
        """Why the fact is (or is not) believed, now or at time ``at``."""
        atom = Atom.parse(atom)
        events = self.history.events_of(atom)
        if at is not None:
            events = [e for e in events if e.time <= at]
            belief = self.history.belief_at(atom, at)
        else:
            belief = self._believed.get(atom) or self.history.current(atom)
        if belief is not None:
            status = "derived" if belief.source.kind == "rule" else "believed"
            return Explanation(
                atom, status, belief.since, belief.source, None, belief.valid_from, events
            )
        if events:
            last = events[-1]
            status = last.event if last.event in (REJECTED, RETRACTED, ENDED) else "unknown"
            return Explanation(atom, status, last.time, last.source, last.reason, None, events)
        return Explanation(atom, "unknown", reason="never heard of")

    def status(self, atom: Atom | str) -> str:
        return self.why(atom).status

    @property
    def events(self) -> list[Event]:
        return self.history.events

    # -- planning ----------------------------------------------------------------------
    def to_pddl_init(self) -> list[str]:
        """The current beliefs as PDDL initial facts, ``(in-room roomb)``, sorted."""
        return sorted(a.to_pddl() for a in self.atoms())

    @property
    def groundings(self) -> int:
        """How many times the rules were grounded (grows only with the vocabulary)."""
        return self._solver.groundings
