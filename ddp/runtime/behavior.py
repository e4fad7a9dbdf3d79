"""Behaviors: what a designer writes. The engine owns dynamics, clipping, timescales, mixing.

A low-level behavior (LLB) gives an on-force, an off-force (eqs. 3-4) and a target
(eq. 1: the references for RobotDirection and RobotVelocity); a higher-level behavior
(HLB) gives only the forces. Forces read the percepts ``p`` (sensors and sensor filters)
and ``a``, a mapping from behavior name to the previous tick's activation. A behavior
must list the behaviors it reads in ``reads``; a behavior may be modulated only by
behaviors of the same or a higher level (an HLB reading an LLB is a definition error).
``inhibited_by`` names behaviors that switch it off while active, applied by the engine
to the forces the behavior returns.

```python
class Wander(LowLevelBehavior):
    reads = ("CloseToDoor", "FollowLeftWall", "AvoidColl")
    def on_force(self, p, a):
        return 2.0 * (1 - a["CloseToDoor"]) * (1 - a["FollowLeftWall"]) * (1 - a["AvoidColl"])
    def off_force(self, p, a):
        return 4.0 * a["AvoidColl"] + 3.0 * a["CloseToDoor"] + 4.0 * a["FollowLeftWall"]
    def target(self, p, a):
        return p.random_direction, 0.3
```
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, ClassVar

from ddp.errors import DDPError


class BehaviorDefinitionError(DDPError, ValueError):
    """A behavior inventory that breaks the DD rules (levels, reads, names)."""

    exit_code = 2


class Behavior:
    """Base of all behaviors. Subclass :class:`LowLevelBehavior` or :class:`HighLevelBehavior`."""

    level: ClassVar[int] = 0
    reads: ClassVar[tuple[str, ...]] = ()
    initial: ClassVar[float] = 0.0
    timescale: ClassVar[float | None] = None  # None: 1 for LLBs, Dynamics.hlb_timescale for HLBs
    # (name, k) pairs: while that behavior is active it switches this one off, whatever
    # its forces say: the engine multiplies the on-force by 1 - α_name and adds k · α_name
    # (1/s) to the off-force (an inhibition written once, not in every force)
    inhibited_by: ClassVar[tuple[tuple[str, float], ...]] = ()

    def __init__(self, name: str | None = None, **params: Any) -> None:
        self.name = name or type(self).__name__
        for key, value in params.items():
            if not hasattr(self, key):
                raise BehaviorDefinitionError(f"{self.name}: unknown parameter '{key}'")
            setattr(self, key, value)

    @property
    def is_llb(self) -> bool:
        return self.level == 0

    def on_force(self, p: Any, a: Mapping[str, float]) -> float:
        return 0.0

    def off_force(self, p: Any, a: Mapping[str, float]) -> float:
        return 0.0

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.name!r}, level={self.level})"


class LowLevelBehavior(Behavior):
    """Drives the actuators through its target (direction in rad relative to heading, m/s)."""

    level: ClassVar[int] = 0

    def target(self, p: Any, a: Mapping[str, float]) -> tuple[float, float]:
        return (0.0, 0.0)


class HighLevelBehavior(Behavior):
    """Only an activation: modulates behaviors of the same or a lower level."""

    level: ClassVar[int] = 1
