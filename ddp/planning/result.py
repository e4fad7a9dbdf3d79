"""The outcome of one planner call, as plain data."""

from __future__ import annotations

from dataclasses import dataclass, field

SOLVED = "solved"
UNSOLVABLE = "unsolvable"
TIMEOUT = "timeout"
UNSUPPORTED = "unsupported"
ERROR = "error"


@dataclass(frozen=True)
class PlanResult:
    """A validated plan or the reason there is none.

    ``status`` is ``solved``, ``unsolvable``, ``timeout``, ``unsupported`` (the planner
    cannot handle the problem's features) or ``error`` (the planner failed, or its plan
    did not validate). ``actions`` are in PDDL syntax, e.g. ``(go-in-rm roomb doorb)``;
    ``seconds`` is the wall time of planning plus validation.
    """

    status: str
    planner: str
    actions: list[str] = field(default_factory=list)
    seconds: float = 0.0
    message: str = ""

    @property
    def solved(self) -> bool:
        return self.status == SOLVED

    def to_json(self) -> dict:
        """The ``ddp plan --json`` object."""
        out = {
            "status": self.status,
            "planner": self.planner,
            "plan": list(self.actions),
            "seconds": round(self.seconds, 6),
        }
        if self.message:
            out["message"] = self.message
        return out
