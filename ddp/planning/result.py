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
class PlanResult:
    """A validated plan or the reason there is none.

    ``status`` is a ``PlanStatus`` (a string given here is converted, and an unknown one is a
    ``ValueError``). ``actions`` are in PDDL syntax, e.g. ``(go-in-rm roomb doorb)``;
    ``seconds`` is the wall time of planning plus validation; ``message`` the reason when
    there is no plan.
    """

    status: PlanStatus
    planner: str
    actions: list[str] = field(default_factory=list)
    seconds: float = 0.0
    message: str = ""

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
        if self.message:
            out["message"] = self.message
        return out
