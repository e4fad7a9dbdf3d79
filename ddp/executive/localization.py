"""What a domain's localization gives the deliberative layer: belief changes from a pose.

A domain turns the robot's pose *estimate* (never ground truth) into facts the plan
talks about (the office: ``At(door)``, ``InCorridor``). The deliberation hook calls
``update`` every tick and hands the changes to the belief base; facts whose predicate is
in ``mirrored`` also go to the online recognizer, so that chronicles can refer to them
(``holds At(?d) at t4``); ``static_facts`` (``DoorOf(door, room)``) are known from the
floor plan before the run starts.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from enum import StrEnum
from typing import Any, Protocol

from ddp.beliefbase.atoms import Atom
from ddp.beliefbase.base import BeliefBase
from ddp.beliefbase.records import Event, Source


class ChangeKind(StrEnum):
    """Whether a localization change starts or ends a belief."""

    ASSERT = "assert"
    """The fact now holds (e.g. the estimate came within a door's radius)."""
    RETRACT = "retract"
    """The fact no longer holds (e.g. the estimate left the door's exit radius)."""


@dataclass(frozen=True)
class BeliefChange:
    """One change: assert ``atom`` with ``source``, or retract it for ``reason``."""

    kind: ChangeKind
    atom: Atom
    source: Source | None = None
    reason: str = ""


@dataclass(frozen=True)
class Setting:
    """What a localization may know before the run: the floor plan it is given (the
    scenario's arena file, not the simulated world: a fault such as a closed door is not
    on it), the robot's sensor layout, where it starts, and the run's seed."""

    floor_plan: Any
    spec: Any
    start_pose: tuple[float, float, float]
    seed: int


class Localization(Protocol):
    """A domain's belief source from the pose estimate (see the module docstring).

    ``update`` gets the odometry pose and the tick's sensor readings; ``pose_estimate``
    is its current estimate of the pose (world frame), recorded with the ground truth.
    """

    mirrored: frozenset[str]
    pose_estimate: tuple[float, float, float] | None

    def static_facts(self) -> list[Atom]: ...

    def update(self, odometry_pose: Sequence[float], readings: Any) -> list[BeliefChange]: ...


class LocalizationHook:
    """A closed-loop hook without planning: each tick, the pose estimate updates a belief
    base through a domain's localization.

    The belief events go to the loop's ``state.emit`` (``facts.jsonl``) and are kept in
    ``events``; ``every`` ticks between updates. With ``seed_static`` the localization's
    static facts (the office: ``DoorOf``) are asserted at the start.
    """

    def __init__(
        self,
        belief_base: BeliefBase,
        localization: Localization,
        every: int = 1,
        seed_static: bool = False,
    ) -> None:
        self.belief_base = belief_base
        self.localization = localization
        self.every = max(1, every)
        self.seed_static = seed_static
        self.events: list[Event] = []

    def on_start(self, state: Any) -> None:
        if self.seed_static:
            facts = self.localization.static_facts()
            source = Source("domain", {"from": "floor plan"})
            self._publish(self.belief_base.seed(facts, 0.0, source), state)

    def on_tick(self, tick: int, time_s: float, state: Any) -> None:
        if tick % self.every:
            return
        self.apply(self.localization.update(state.odometry_pose, state.readings), time_s, state)
        state.pose_estimate = self.localization.pose_estimate

    def apply(self, changes: Sequence[BeliefChange], time_s: float, state: Any) -> list[Event]:
        """Turn localization changes into belief changes."""
        events: list[Event] = []
        for change in changes:
            if change.kind == ChangeKind.ASSERT:
                events += self.belief_base.assert_external(change.atom, time_s, change.source)
            else:
                events += self.belief_base.retract(change.atom, time_s, change.reason)
        self._publish(events, state)
        return events

    def _publish(self, events: list[Event], state: Any) -> None:
        self.events += events
        for event in events:
            state.emit(event.to_json())
