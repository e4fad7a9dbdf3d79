"""The outcome of one planner call, as plain data."""

from __future__ import annotations

import enum
from dataclasses import dataclass, field


class PlanStatus(enum.StrEnum):
    """How a planner call ended (``PlanResult.status``).

    A ``StrEnum``: each member equals its string value (``PlanStatus.SOLVED == "solved"``)
    and serializes to it in JSON, so ``ddp plan --json`` prints ``"status": "solved"``.
    """

    SOLVED = "solved"
    """The planner found a plan, and it passed validation against the original problem."""
    UNSOLVABLE = "unsolvable"
    """The planner found no plan: it proved there is none, or (an incomplete search) gave up."""
    TIMEOUT = "timeout"
    """The planner did not finish before the deadline (``timeout_s``)."""
    UNSUPPORTED = "unsupported"
    """The planner cannot handle the problem's features, even after unified-planning's
    compilations (``message`` lists the features)."""
    ERROR = "error"
    """The planner failed (crashed, ran out of memory, its translator rejected the task), or
    its plan did not validate; ``message`` says which."""


SOLVED_OUTCOMES = frozenset({PlanStatus.SOLVED})
"""The statuses that come with a validated plan (like unified-planning's ``POSITIVE_OUTCOMES``)."""

# The statuses by their old module-level names; they are the enum members.
SOLVED = PlanStatus.SOLVED
UNSOLVABLE = PlanStatus.UNSOLVABLE
TIMEOUT = PlanStatus.TIMEOUT
UNSUPPORTED = PlanStatus.UNSUPPORTED
ERROR = PlanStatus.ERROR


@dataclass(frozen=True)
class Timings:
    """Where a planner call's wall time went, in seconds (None: not measured on this path).

    ``startup_s`` is the process's start-up before planning began (the CLI fills it in);
    ``read_s`` reading and checking the PDDL; ``translate_s`` and ``search_s`` Fast
    Downward's two stages (for a planner run through unified-planning, ``search_s`` is the
    whole planner call); ``validate_s`` the validation of the plan.
    """

    read_s: float | None = None
    translate_s: float | None = None
    search_s: float | None = None
    validate_s: float | None = None
    startup_s: float | None = None

    def to_json(self) -> dict[str, float]:
        """The measured stages, rounded to microseconds."""
        stages = ("startup_s", "read_s", "translate_s", "search_s", "validate_s")
        return {k: round(v, 6) for k in stages if (v := getattr(self, k)) is not None}


@dataclass(frozen=True)
class PlanResult:
    """A validated plan or the reason there is none.

    ``status`` is a ``PlanStatus`` (a string given here is converted, and an unknown one is a
    ``ValueError``). ``actions`` are in PDDL syntax, e.g. ``(go-in-rm roomb doorb)``;
    ``seconds`` is the wall time of planning plus validation; ``message`` the reason when
    there is no plan; ``cost`` the validated plan's cost (its actions' costs under
    ``(:metric minimize (total-cost))``, else its length; None when there is no plan or it
    was not computed); ``timings`` the split of ``seconds``; ``note`` a remark for the
    user (e.g. that unified-planning could not read the files and Fast Downward got them
    directly).
    """

    status: PlanStatus
    planner: str
    actions: list[str] = field(default_factory=list)
    seconds: float = 0.0
    message: str = ""
    cost: int | None = None
    timings: Timings | None = None
    note: str = ""

    def __post_init__(self) -> None:
        object.__setattr__(self, "status", PlanStatus(self.status))

    @property
    def solved(self) -> bool:
        """Whether there is a validated plan (``status in SOLVED_OUTCOMES``)."""
        return self.status in SOLVED_OUTCOMES

    def to_json(self) -> dict:
        """The ``ddp plan --json`` object."""
        out = {
            "status": self.status.value,
            "planner": self.planner,
            "plan": list(self.actions),
            "seconds": round(self.seconds, 6),
        }
        if self.cost is not None:
            out["cost"] = self.cost
        if self.message:
            out["message"] = self.message
        if self.note:
            out["note"] = self.note
        if self.timings is not None:
            out["timings"] = self.timings.to_json()
        return out
