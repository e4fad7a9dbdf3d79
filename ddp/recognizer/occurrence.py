"""What recognition returns: occurrences of chronicles, and the belief-base facts it reads."""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass(frozen=True)
class FactInterval:
    """``predicate(args)`` holds from ``start_tick`` to ``end_tick`` inclusive (None: still holds)."""

    predicate: str
    args: tuple[str, ...]
    start_tick: int
    end_tick: int | None = None


@dataclass(frozen=True)
class Occurrence:
    """One recognition of a chronicle: the first tick of a maximal run of recognition ticks.

    ``points`` is a witness assignment (the latest one with the recognition point at
    ``tick``); ``fact_tick`` is the largest value the fact point takes over all assignments
    with the recognition point at ``tick``.
    """

    chronicle: str
    tick: int
    time: float
    points: dict[str, int] = field(compare=False)
    fact: str
    fact_args: tuple[str, ...]
    fact_tick: int
    fact_time: float
    reported_tick: int | None = None
    # the values of its variables (``?x`` -> constant), for ``ends F(?x)`` (extension)
    binding: dict[str, str] = field(default_factory=dict, compare=False, repr=False)

    def fact_atom(self) -> str:
        """``InRoom`` or ``InRoom(roomb)``."""
        return f"{self.fact}({', '.join(self.fact_args)})" if self.fact_args else self.fact

    def to_json(self, online: bool = False) -> dict:
        """The ``ddp replay --json`` object of this occurrence."""
        fact: dict = {"name": self.fact, "tick": self.fact_tick, "time": self.fact_time}
        if self.fact_args:
            fact["args"] = list(self.fact_args)
        out: dict = {
            "chronicle": self.chronicle,
            "tick": self.tick,
            "time": self.time,
            "points": dict(self.points),
            "fact": fact,
        }
        if online:
            out["reported_tick"] = self.reported_tick
        return out
