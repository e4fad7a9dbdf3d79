"""The DD engine: percepts → forces → activation dynamics → targets → mixer → command.

State lives in numpy arrays aligned with ``behavior_names``; a tick evaluates each
behavior's two forces (plain float arithmetic), integrates all activations and mixes the
LLB targets (eq. 5) on plain floats: for a handful of behaviors that is several times
cheaper than numpy's per-call overhead, and bit for bit the same as the array code of
:mod:`ddp.runtime.activation`.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any, Protocol

import numpy as np

from ddp.command import DT_S, Command
from ddp.runtime.activation import Dynamics, integrate, oct_pairs
from ddp.runtime.behavior import Behavior, BehaviorDefinitionError, LowLevelBehavior
from ddp.runtime.mixer import STOP_EPSILON, MotorController


class Perception(Protocol):
    """Sensor filters: turns one tick of readings into the percepts behaviors read."""

    def update(self, readings: Any) -> Any: ...


class _Guarded(dict):
    """Activations restricted to what a behavior declared in ``reads`` (first tick only)."""

    def __init__(self, owner: str, allowed: set[str], values: Mapping[str, float]) -> None:
        super().__init__(values)
        self.owner = owner
        self.allowed = allowed

    def __getitem__(self, key: str) -> float:
        if key not in self.allowed:
            raise BehaviorDefinitionError(
                f"{self.owner} reads the activation of {key} without listing it in 'reads'"
            )
        return super().__getitem__(key)


def check_inventory(behaviors: Sequence[Behavior]) -> None:
    """Names unique; every read names a behavior of the same or a higher level."""
    levels: dict[str, int] = {}
    for b in behaviors:
        if b.name in levels:
            raise BehaviorDefinitionError(f"duplicate behavior name '{b.name}'")
        if b.level < 0:
            raise BehaviorDefinitionError(f"{b.name}: level must be >= 0")
        if b.level == 0 and not isinstance(b, LowLevelBehavior):
            raise BehaviorDefinitionError(f"{b.name}: level 0 behaviors must be LLBs with a target")
        levels[b.name] = b.level
    for b in behaviors:
        for r, k in b.inhibited_by:
            if r not in levels:
                raise BehaviorDefinitionError(f"{b.name} is inhibited by unknown behavior '{r}'")
            if r == b.name:
                raise BehaviorDefinitionError(f"{b.name} cannot inhibit itself")
            if isinstance(k, bool) or not isinstance(k, int | float) or not 0.0 <= k < np.inf:
                raise BehaviorDefinitionError(
                    f"{b.name}: the inhibition by {r} needs a finite k >= 0, not {k!r}"
                )
        for r in (*b.reads, *(r for r, _ in b.inhibited_by)):
            if r not in levels:
                raise BehaviorDefinitionError(f"{b.name} reads unknown behavior '{r}'")
            if levels[r] < b.level:
                raise BehaviorDefinitionError(
                    f"{r} (level {levels[r]}) may not modulate {b.name} (level {b.level}): "
                    "a behavior modulates only behaviors of the same or a lower level"
                )


class Engine:
    """Runs a behavior inventory at a fixed step."""

    def __init__(
        self,
        behaviors: Sequence[Behavior],
        perception: Perception | None = None,
        dt_s: float = DT_S,
        dynamics: Dynamics | None = None,
        motor: MotorController | None = None,
        epsilon: float = STOP_EPSILON,
    ) -> None:
        check_inventory(behaviors)
        self.behaviors = list(behaviors)
        self.perception = perception
        self.dt_s = dt_s
        self.dynamics = dynamics or Dynamics()
        self.motor = motor or MotorController()
        self.epsilon = epsilon
        self.behavior_names = [b.name for b in self.behaviors]
        self.levels = np.array([b.level for b in self.behaviors])
        self.llb_mask = self.levels == 0
        self.llb_index = np.flatnonzero(self.llb_mask)
        self.llbs: list[LowLevelBehavior] = [self.behaviors[i] for i in self.llb_index]  # type: ignore[misc]
        self.timescale = np.array(
            [
                b.timescale
                if b.timescale is not None
                else (1.0 if b.level == 0 else self.dynamics.hlb_timescale)
                for b in self.behaviors
            ]
        )
        self.activations = np.array([b.initial for b in self.behaviors], dtype=float)
        self._on: list[float] = [0.0] * len(self.behaviors)
        self._off: list[float] = [0.0] * len(self.behaviors)
        # the last tick's LLB targets; None for an LLB at exactly 0 (not asked: no say)
        self.targets: list[tuple[float, float] | None] = [None] * len(self.llbs)
        self.reference = (0.0, 0.0)  # RobotDirection (rad), RobotVelocity (m/s), eq. 5
        self.influence: np.ndarray | None = None
        self.percepts: Any = None
        self._checked = False
        self._on_fns = [b.on_force for b in self.behaviors]
        self._off_fns = [b.off_force for b in self.behaviors]
        self._target_fns = [b.target for b in self.llbs]
        self._timescale = self.timescale.tolist()
        # (inhibited, inhibitor, k) by index, in inventory order (Behavior.inhibited_by)
        self._inhibitions = [
            (i, self.behavior_names.index(r), float(k))
            for i, b in enumerate(self.behaviors)
            for r, k in b.inhibited_by
        ]
        self._llb_list = self.llb_index.tolist()
        # the influence as (|I|, sign+) per behavior, and the array it was made from
        self._oct: list[tuple[float, float]] | None = None
        self._oct_of: np.ndarray | None = None

    def index(self, name: str) -> int:
        return self.behavior_names.index(name)

    def activation(self, name: str) -> float:
        return float(self.activations[self.behavior_names.index(name)])

    def set_influence(self, column: np.ndarray | None) -> None:
        """Operator influence I_b (1/s) aligned with ``behavior_names``; None = no operator.

        The column is copied: to change the influence, set a new one."""
        if column is None:
            self.influence = None
            return
        col = np.array(column, dtype=float)
        if col.shape != (len(self.behaviors),):
            raise ValueError(
                f"influence column has shape {col.shape}, expected ({len(self.behaviors)},)"
            )
        self.influence = None if not col.any() else col

    def step(self, readings: Any) -> Command:
        """One tick: update percepts and activations, mix targets, return the command."""
        p = self.perception.update(readings) if self.perception is not None else readings
        self.percepts = p
        alpha = self.activations.tolist()
        a = dict(zip(self.behavior_names, alpha, strict=True))
        if not self._checked:
            self._check_reads(p, a)
        # Python floats, whatever a force returns (a bool, an int, a numpy float32): the
        # activations integrate in double precision, as the array code would
        self._on = on = [float(f(p, a)) for f in self._on_fns]
        self._off = off = [float(f(p, a)) for f in self._off_fns]
        for i, j, k in self._inhibitions:
            inhibitor = alpha[j]
            on[i] *= 1.0 - inhibitor
            off[i] += k * inhibitor
        if self.influence is not self._oct_of:  # a new column (set_influence replaces it)
            self._oct, self._oct_of = oct_pairs(self.influence), self.influence
        new = integrate(alpha, on, off, self._timescale, self.dynamics, self.dt_s, self._oct)
        self.activations = np.array(new)
        # eq. 5 over the LLBs, as mixer.mix computes it (inline: it runs every tick). An
        # LLB at exactly 0 adds nothing to any sum: its target is not asked for (None)
        targets: list[tuple[float, float] | None] = []
        total = direction = velocity = 0
        for i, target in zip(self._llb_list, self._target_fns, strict=True):
            w = new[i]
            if w == 0.0:
                targets.append(None)
                continue
            t = target(p, a)
            targets.append(t)
            total += w
            direction += w * t[0]
            velocity += w * t[1]
        self.targets = targets
        total = float(total) + self.epsilon
        direction, velocity = float(direction / total), float(velocity / total)
        self.reference = (direction, velocity)
        return self.motor.command(direction, velocity)

    @property
    def on(self) -> np.ndarray:
        """The last tick's on-forces (floats, aligned with ``behavior_names``; a copy)."""
        return np.array(self._on, dtype=float)

    @property
    def off(self) -> np.ndarray:
        """The last tick's off-forces."""
        return np.array(self._off, dtype=float)

    def _check_reads(self, p: Any, a: dict[str, float]) -> None:
        for b in self.behaviors:
            guarded = _Guarded(b.name, {*b.reads, b.name}, a)
            b.on_force(p, guarded)
            b.off_force(p, guarded)
            if isinstance(b, LowLevelBehavior):
                b.target(p, guarded)
        self._checked = True
