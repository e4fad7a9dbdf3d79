"""The belief-base shell's core: one line in, the answer text out.

Usable live (``Shell(belief_base, plan_provider)`` inside a running system) and by
``ddp shell RUN_DIR``. Malformed lines and unknown facts give an ``error: ...`` answer
and count in ``errors``; nothing raises.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, Protocol

from ddp.beliefbase.atoms import AtomError
from ddp.beliefbase.base import BeliefBase
from ddp.beliefbase.query import QueryError, match_query, parse_line
from ddp.beliefbase.records import Event, Source

HELP = """\
Commands (a final '.' is optional; variables start with a capital letter, objects do not):
  ?- InRoom(X).                  facts now; conjunctions: ?- At(D), DoorOf(D, R).
  at 24.0 ?- InRoom(X).          what was believed at 24.0 s
  why InRoom(rooma)              status, source (chronicle and witness points, ...)
  at 24.0 why InRoom(rooma)      ... at a past time
  assert InCorridor.             an external fact, at the shell's current time
  retract InRoom(rooma).         stop believing an external or recognized fact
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
    ) -> None:
        """``clock`` gives the current time (default: the belief base's latest change); a
        live shell in a running loop passes the simulation clock, and ``on_change`` so that
        the loop learns of the facts asserted or retracted here."""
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
        text = line.strip()
        if not text or text.startswith("%"):
            return ""
        try:
            return self._run(parse_line(text))
        except QueryError as exc:
            self.last_error = exc
        except AtomError as exc:  # e.g. an object name that is no identifier
            self.last_error = QueryError(str(exc))
        self.errors += 1
        return f"error: {self.last_error}"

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
        commands = ["why", "assert", "retract", "facts", "events", "goals", "plan", "help"]
        return sorted(names) + commands + ["now", "quit", "at", "?-"]


def _answers(answers: list[dict[str, str]]) -> str:
    if not answers:
        return "false."
    if answers == [{}]:
        return "true."
    return "\n".join(", ".join(f"{k} = {v}" for k, v in a.items()) for a in answers)


def _events(events: list[Any]) -> str:
    lines = []
    for event in events:
        text = f"{event.time:9.3f}  {event.event:<10} {event.fact}"
        if event.reason:
            text += f"  ({event.reason})"
        lines.append(text)
    return "\n".join(lines)
