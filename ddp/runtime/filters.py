"""Sensor filters ("virtual sensors", paper Sec. 2): markovian and non-markovian, scalar, cheap.

Each filter keeps its own state and is updated once a tick with ``update(x)``; its
parameters are set when it is made (constants derived from them are computed then):

- :class:`Smooth` — exponential smoothing with time constant ``tau_s`` (markovian);
- :class:`SeenWithin` — true if the condition held at some tick of the last ``hold_s``;
- :class:`HeldFor` — true once the condition has held without a break for ``min_s``;
- :class:`Counter` — counts rising edges of a condition;
- :class:`Latch` — set by one condition, reset by another;
- :class:`Progress` — how far a position got over a time window, and the path it took
  (non-markovian: "no progress" tells a robot pressed into a corner or circling).
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, field


@dataclass
class Smooth:
    tau_s: float
    dt_s: float = 1.0 / 40.0
    value: float = 0.0

    def __post_init__(self) -> None:
        self._k = min(1.0, self.dt_s / self.tau_s) if self.tau_s > 0 else 1.0

    def update(self, x: float) -> float:
        self.value += self._k * (x - self.value)
        return self.value


@dataclass
class SeenWithin:
    hold_s: float
    dt_s: float = 1.0 / 40.0
    _left: int = field(default=0, repr=False)

    def __post_init__(self) -> None:
        self._hold = max(1, round(self.hold_s / self.dt_s))

    def update(self, x: bool) -> bool:
        if x:
            self._left = self._hold
        elif self._left > 0:
            self._left -= 1
        return self._left > 0

    @property
    def value(self) -> bool:
        return self._left > 0


@dataclass
class HeldFor:
    min_s: float
    dt_s: float = 1.0 / 40.0
    ticks: int = 0

    def update(self, x: bool) -> bool:
        self.ticks = self.ticks + 1 if x else 0
        return self.ticks * self.dt_s >= self.min_s - 1e-9

    @property
    def held_s(self) -> float:
        return self.ticks * self.dt_s


@dataclass
class Counter:
    count: int = 0
    _last: bool = False

    def update(self, x: bool) -> int:
        if x and not self._last:
            self.count += 1
        self._last = bool(x)
        return self.count


@dataclass
class Latch:
    value: bool = False

    def update(self, set_: bool, reset: bool) -> bool:
        if reset:
            self.value = False
        elif set_:
            self.value = True
        return self.value


class Progress:
    """Net displacement and path length of a 2-D position over the last ``window_s``,
    from samples every ``sample_s`` (cheap: one sample in a ring most ticks, none).

    >>> p = Progress(window_s=2.0, sample_s=0.5, dt_s=0.5)
    >>> for k in range(6):
    ...     full = p.update(0.2 * k, 0.0)
    >>> full, round(p.displacement_m, 2), round(p.path_m, 2)
    (True, 0.8, 0.8)
    """

    def __init__(self, window_s: float, sample_s: float = 0.5, dt_s: float = 1.0 / 40.0) -> None:
        self.every = max(1, round(sample_s / dt_s))
        self.samples: deque[tuple[float, float]] = deque(maxlen=round(window_s / sample_s) + 1)
        self.steps: deque[float] = deque(maxlen=round(window_s / sample_s))
        self.tick = 0
        self.displacement_m = 0.0
        self.path_m = 0.0
        self._full = False  # the window is full (changes only when a sample is taken)

    def update(self, x: float, y: float) -> bool:
        """Feed this tick's position; True once the window is full (the values mean it)."""
        tick = self.tick
        self.tick = tick + 1
        if tick % self.every == 0:
            samples = self.samples
            if samples:
                px, py = samples[-1]
                self.steps.append(math.hypot(x - px, y - py))
            samples.append((x, y))
            x0, y0 = samples[0]
            self.displacement_m = math.hypot(x - x0, y - y0)
            self.path_m = sum(self.steps)
            self._full = len(samples) == samples.maxlen
        return self._full
