"""Errands on any floor: the planning problem made from the floor plan and the letters,
and a check of every delivery against ground truth.

```toml
[errand]
deliver = ["letter1=roomb", "letter2=mailroom->roome"]   # carried, or picked up first
```

``ddp run examples/office --arena FLOOR.toml --deliver letter1=roomb`` sets the same from
the command line. The problem's objects are the floor's rooms (those with a door) and
doors; the robot starts in the corridor or in the room of its start pose (the floor plan
says which); the goal is every letter delivered. :class:`DeliveryCheck` records, when the
belief base first holds ``Delivered(letter)``, where the robot really was: a delivery
claimed outside its destination room is a false claim, and the run fails.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from ddp.beliefbase.atoms import Atom
from ddp.domains.office.problems import OfficeProblem
from ddp.executive.deliberation import Deliberation
from ddp.tomlfile import Table, load_dataclass

_DELIVERY = re.compile(
    r"^\s*([a-z][a-z0-9_]*)\s*=\s*(?:([a-z][a-z0-9_]*)\s*->\s*)?([a-z][a-z0-9_]*)\s*$"
)


@dataclass(frozen=True)
class Delivery:
    letter: str
    origin: str | None  # the room it lies in, None: the robot carries it from the start
    destination: str

    @classmethod
    def parse(cls, text: str) -> Delivery:
        """``letter1=roomb`` or ``letter1=mailroom->roomb``.

        >>> Delivery.parse("letter2=mailroom->roome")
        Delivery(letter='letter2', origin='mailroom', destination='roome')
        """
        m = _DELIVERY.match(text)
        if m is None:
            raise ValueError(f"bad delivery {text!r}: write LETTER=ROOM or LETTER=FROM->ROOM")
        return cls(m.group(1), m.group(2), m.group(3))


@dataclass
class ErrandSection:
    deliver: list[str]


def deliveries(table: Table) -> list[Delivery]:
    """The ``[errand]`` section's deliveries, checked (located errors)."""
    section = load_dataclass(ErrandSection, table)
    out: list[Delivery] = []
    for text in section.deliver:
        try:
            out.append(Delivery.parse(text))
        except ValueError as exc:
            raise table.error("deliver", str(exc)) from None
    if not out:
        raise table.error("deliver", "an errand needs at least one delivery")
    seen: set[str] = set()
    for d in out:
        if d.letter in seen:
            raise table.error(
                "deliver", f"letter '{d.letter}' is delivered twice: each letter at most once"
            )
        seen.add(d.letter)
    return out


def _floor(arena: Any) -> str:
    return f"floor {arena.path}" if getattr(arena, "path", None) is not None else "this floor"


def floor_problem(
    arena: Any,
    errand: list[Delivery],
    table: Table,
    domain_names: Mapping[str, str] | None = None,
) -> OfficeProblem:
    """The office problem of a floor plan and an errand. A letter is an object of the
    problem beside the rooms and doors, so its name must be none of theirs, nor one of
    ``domain_names`` (the planning domain's types, predicates and operators: name ->
    what it is)."""
    doors = [d for d in arena.doors if any(r.name == d.room for r in arena.rooms)]
    rooms = [d.room for d in doors]
    taken = {
        **{
            n.lower(): f"a name of the planning domain ({what})"
            for n, what in (domain_names or {}).items()
        },
        **{r.name: f"a room of {_floor(arena)}" for r in arena.rooms},
        **{d.name: f"a door of {_floor(arena)}" for d in arena.doors},
    }
    for d in errand:
        if d.letter in taken:
            raise table.error(
                "deliver",
                f"letter name '{d.letter}' is already {taken[d.letter]}; name the letter "
                "otherwise (e.g. letter1)",
            )
        for room in (d.origin, d.destination):
            if room is not None and room not in rooms:
                known = ", ".join(rooms)
                raise table.error(
                    "deliver", f"no room '{room}' with a door on {_floor(arena)} ({known})"
                )
    start = arena.starts[0] if arena.starts else None
    region = arena.region(start.x, start.y) if start is not None else "corridor"
    return OfficeProblem(
        name="errand",
        rooms=tuple(rooms),
        doors=tuple(d.name for d in doors),
        letters={d.letter: (d.origin, d.destination) for d in errand},
        start=region if region in rooms else "corridor",
    )


def apply_errands(scenario: Any, texts: list[str]) -> None:
    """``--deliver letter1=roomb ...``: replaces the scenario's ``[errand] deliver``."""
    scenario.override("errand", "deliver", texts, source="--deliver")


def generate_problem(scenario: Any, arena: Any, start: str) -> str:
    """PDDL text for the scenario's ``[errand]`` on ``arena`` (the robot at ``start``)."""
    table = scenario.table("errand")
    problem = floor_problem(arena, deliveries(table), table, _domain_names(scenario))
    pose = next((s for s in arena.starts if s.name == start), None)
    if pose is not None:
        region = arena.region(pose.x, pose.y)
        problem = OfficeProblem(
            problem.name,
            problem.rooms,
            problem.doors,
            problem.letters,
            region if region in problem.rooms else "corridor",
        )
    return problem.to_pddl()


def _domain_names(scenario: Any) -> dict[str, str]:
    """The names the scenario's planning domain declares (types, predicates, operators),
    each with what it is; none if ``[deliberation] domain`` is not a file (that is
    reported where the section is read)."""
    from ddp.planning import read_domain

    value = scenario.table("deliberation").data.get("domain")
    if not isinstance(value, str) or not (scenario.folder / value).is_file():
        return {}
    domain = read_domain(scenario.folder / value)
    return {
        **{t.name: "a type" for t in domain.user_types},
        **{f.name: "a predicate" for f in domain.fluents},
        **{a.name: "an operator" for a in domain.actions},
    }


class DeliveryCheck:
    """A hook after the deliberation: when ``Delivered(letter)`` becomes believed, where
    was the robot by ground truth? The run's summary says, per letter, whether it was
    delivered, where and when, and why not."""

    def __init__(self, deliberation: Deliberation, errand: list[Delivery]) -> None:
        self.deliberation = deliberation
        self.errand = errand
        self.claims: dict[str, tuple[float, str]] = {}  # letter -> (time, region by truth)
        self._seen = 0

    def on_tick(self, tick: int, time_s: float, state: Any) -> None:
        events = self.deliberation.belief_base.events
        if len(events) == self._seen:
            return
        self._seen = len(events)
        for d in self.errand:
            if d.letter not in self.claims and self.deliberation.belief_base.holds(
                Atom("Delivered", (d.letter,))
            ):
                self.claims[d.letter] = (time_s, state.truth.region)

    def summary(self, state: Any) -> dict[str, Any]:
        letters: dict[str, Any] = {}
        delib = self.deliberation.summary(state)
        for d in self.errand:
            entry: dict[str, Any] = {"to": d.destination, "delivered": d.letter in self.claims}
            if d.letter in self.claims:
                t, region = self.claims[d.letter]
                entry |= {"time_s": round(t, 3), "room_by_truth": region}
                if region != d.destination:
                    entry["why"] = f"claimed in {d.destination} while the robot was in {region}"
            else:
                entry["why"] = f"goal {delib['goal_status']}: {delib['goal_reason']}"
            letters[d.letter] = entry
        false = [k for k, v in letters.items() if v["delivered"] and v["room_by_truth"] != v["to"]]
        return {
            "letters": letters,
            "delivered": [k for k, v in letters.items() if v["delivered"] and k not in false],
            "false_claims": false,
        }


def hooks_from_scenario(scenario: Any, loop: Any) -> list[Any]:
    deliberation = next((h for h in loop.hooks if isinstance(h, Deliberation)), None)
    if deliberation is None:
        return []
    return [DeliveryCheck(deliberation, deliveries(scenario.table("errand")))]
