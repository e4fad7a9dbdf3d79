"""The belief-base shell's core: one line in, the answer text out.

Usable live (``Shell(belief_base, plan_provider)`` inside a running system) and by
``ddp shell RUN_DIR``. Malformed lines give an ``error: ...`` answer and count in
``errors``; nothing raises. So do a predicate the belief base does not know (``Inroom``,
with a suggestion), a wrong number of arguments, a time after now and a query too large
to answer (:data:`~ddp.beliefbase.query.MAX_STEPS`).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable
from typing import Any, Protocol

from ddp.beliefbase.atoms import AtomError
from ddp.beliefbase.base import BeliefBase
from ddp.beliefbase.query import Command, Literal, QueryError, match_query, parse_line
from ddp.beliefbase.records import Belief, Event, Source
from ddp.beliefbase.signature import arity_text

HELP = """\
Commands (a final '.' is optional; variables start with a capital letter, objects do not):
  ?- InRoom(X).                  facts now; conjunctions: ?- At(D), DoorOf(D, R).
  at 24.0 ?- InRoom(X).          what was believed at 24.0 s
  why InRoom(rooma)              status, source (chronicle and witness points, ...)
  at 24.0 why InRoom(rooma)      ... at a past time
  assert InCorridor.             an external fact, at the shell's current time
  retract InRoom(rooma).         stop believing an external or recognized fact
  spans InRoom(X)   [spans]      when each matching fact was believed: start .. end
  facts   [at T facts]           everything believed
  events  [at T events]          the belief events so far
  goals / plan                   the mission's goals and current plan
  now                            the shell's current time
  help / quit"""


class PlanProvider(Protocol):
    """What the shell needs to answer ``goals`` and ``plan``."""

    def goals(self) -> list[str]: ...

    def plan(self) -> list[str]: ...


class Shell:
    """Answers queries about a belief base; ``execute(line) -> str``."""

    def __init__(
        self,
        belief_base: BeliefBase,
        plan_provider: PlanProvider | None = None,
        clock: Callable[[], float] | None = None,
        on_change: Callable[[list[Event]], Any] | None = None,
        end_s: float | None = None,
    ) -> None:
        """``clock`` gives the current time (default: the belief base's latest change); a
        live shell in a running loop passes the simulation clock, and ``on_change`` so that
        the loop learns of the facts asserted or retracted here. ``end_s`` is the end of a
        recorded run: ``at T`` may ask up to it (default: up to now)."""
        self.end_s = end_s
        self.belief_base = belief_base
        self.plan_provider = plan_provider
        self.clock = clock
        self.on_change = on_change
        self.errors = 0
        self.last_error: QueryError | None = None  # of the last line, None if it was fine
        self.done = False

    @property
    def time_s(self) -> float:
        return self.clock() if self.clock is not None else self.belief_base.time_s

    def _changed(self, events: list[Event]) -> list[Event]:
        if events and self.on_change is not None:
            self.on_change(events)
        return events

    def execute(self, line: str) -> str:
        """Run one line; the answer (``error: ...`` for a bad line, ``""`` for nothing)."""
        self.last_error = None
        text = line.rstrip()
        if not text.strip() or text.lstrip().startswith("%"):
            return ""
        try:
            command = parse_line(text)
            self._check(command)
            return self._run(command)
        except QueryError as exc:
            self.last_error = exc
        except AtomError as exc:  # e.g. an object name that is no identifier
            self.last_error = QueryError(str(exc))
        self.errors += 1
        return f"error: {self.last_error}"

    def _check(self, command: Command) -> None:
        """Refuse what would answer silently wrong: unknown predicates, wrong arities, the future."""
        if command.at is not None:
            now = max(self.time_s, self.end_s or -math.inf)
            if not math.isfinite(command.at):
                raise QueryError(f"'at {command.at}' is no time", command.at_col)
            if command.at > now + 1e-6 * max(1.0, abs(now)):
                raise QueryError(
                    f"'at {command.at:g}' is after now ({now:g} s): the belief base knows "
                    "the past and the present only",
                    command.at_col,
                )
        self.check_literals(command.literals)

    def check_literals(self, literals: Iterable[Literal]) -> None:
        """A :class:`QueryError` at the first literal whose predicate or arity is unknown."""
        signature = self.belief_base.signature
        for literal in literals:
            arities = signature.arities(literal.predicate)
            if arities is None:
                if not literal.terms and (
                    len(literal.predicate) == 1 or literal.predicate.isupper()
                ):
                    raise QueryError(
                        f"'{literal.predicate}' is a variable, not a fact: ask about "
                        "facts such as InRoom(X)",
                        literal.col,
                    )
                message = signature.unknown(literal.predicate) or ""
                raise QueryError(message, literal.col)
            if len(literal.terms) not in arities:
                raise QueryError(
                    f"{literal}: {arity_text(literal.predicate, arities)}, "
                    f"not {len(literal.terms)}",
                    literal.col,
                )

    def _run(self, command: Any) -> str:
        bb, at = self.belief_base, command.at
        kind = command.kind
        if kind == "query":
            answers = match_query(command.literals, bb.atoms(at))
            return _answers(answers)
        if kind == "why":
            return bb.why(command.literals[0].ground(), at).describe()
        if at is not None and kind not in ("facts", "events"):
            raise QueryError(f"'at' does not go with {kind}")
        if kind == "assert":
            events = self._changed(
                bb.assert_external(
                    command.literals[0].ground(), self.time_s, Source.external("shell")
                )
            )
            return _events(events) or f"{command.literals[0]} was already believed"
        if kind == "retract":
            atom = command.literals[0].ground()
            if atom in bb.derived():
                premises = ", ".join(map(str, bb.derived()[atom]))
                return f"no: {atom} is derived from {premises}; retract a premise"
            events = self._changed(bb.retract(atom, self.time_s, "retracted in the shell"))
            if not events:
                return f"no: {atom} is not believed"
            return _events(events)
        if kind == "spans":
            pattern = str(command.literals[0]) if command.literals else None
            return _spans(bb.spans(pattern)) or "no spans"
        if kind == "facts":
            atoms = bb.atoms(at)
            return "\n".join(map(str, atoms)) if atoms else "no facts"
        if kind == "events":
            events = bb.history.events if at is None else bb.history.events_until(at)
            return _events(events) or "no events"
        if kind in ("goals", "plan"):
            if self.plan_provider is None:
                return f"no {kind} (no plan in this run)"
            items = self.plan_provider.goals() if kind == "goals" else self.plan_provider.plan()
            return "\n".join(items) if items else f"no {kind}"
        if kind == "now":
            return f"{self.time_s:g} s"
        if kind == "help":
            return HELP
        if kind in ("quit", "exit"):
            self.done = True
            return ""
        raise QueryError(f"unknown command {kind!r}")

    def words(self) -> list[str]:
        """Predicate and object names and commands, for completion."""
        names: set[str] = set()
        for atom in self.belief_base.history.atoms:
            names.add(atom.predicate)
            names.update(atom.args)
        commands = ["why", "assert", "retract", "spans", "facts", "events", "goals", "plan", "help"]
        return sorted(names) + commands + ["now", "quit", "at", "?-"]


def _answers(answers: list[dict[str, str]]) -> str:
    if not answers:
        return "false."
    if answers == [{}]:
        return "true."
    return "\n".join(", ".join(f"{k} = {v}" for k, v in a.items()) for a in answers)


def _spans(periods: list[Belief]) -> str:
    """``InRoom(rooma)  28 s .. 61 s  (ended by LeftRoom; holds 24 s .. 60 s)``, one a line."""
    lines = []
    for p in periods:
        until = "now" if p.until is None else f"{p.until:g} s"
        text = f"{p.atom}  {p.since:g} s .. {until}"
        notes = [p.end_reason] if p.end_reason else []
        if p.valid_from is not None or p.valid_until is not None:
            start = "?" if p.valid_from is None else f"{p.valid_from:g} s"
            end = "" if p.valid_until is None else f"{p.valid_until:g} s"
            if p.valid_until is None and p.until is not None:
                end = "?"
            notes.append(f"holds {start} .. {end or 'now'}")
        lines.append(text + (f"  ({'; '.join(notes)})" if notes else ""))
    return "\n".join(lines)


def _events(events: list[Any]) -> str:
    lines = []
    for event in events:
        text = f"{event.time:9.3f}  {event.event:<10} {event.fact}"
        if event.reason:
            text += f"  ({event.reason})"
        lines.append(text)
    return "\n".join(lines)
