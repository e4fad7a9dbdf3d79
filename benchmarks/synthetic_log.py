"""Seeded synthetic activation logs of the nine Example 1 behaviors, at 40 Hz.

The robot alternates corridor stretches (wall following, obstacle avoidance bursts, short
spikes and threshold chatter) with door episodes shaped like the paper's Fig. 3: a clean
entry, an entry spoiled by TimeOut, two kinds of near misses (turning to the door and then
away; pushing halfway through and backing out), and leaving a room.  Each signal is a
piecewise-linear curve through keyframes plus Gaussian noise, so the whole log is built with
``np.interp`` in one go.  The generator returns the frame and the counts of what it staged,
so a benchmark can compare recognitions with the ground truth.
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field

import numpy as np
import polars as pl

BEHAVIORS = (
    "InCorridor",
    "CloseToDoor",
    "TurnToDoor",
    "GoThruDoor",
    "TimeOut",
    "FollowLeftWall",
    "FollowRightWall",
    "AvoidColl",
    "Wander",
)
HI = 0.92
LO = 0.04


@dataclass
class _Curves:
    """Keyframes per signal; ``move`` ramps linearly from the current value, then holds."""

    rng: np.random.Generator
    keys: dict[str, list[tuple[float, float]]] = field(default_factory=dict)
    events: list[tuple[str, float]] = field(default_factory=list)  # (episode, end time)

    def __post_init__(self) -> None:
        start = {b: LO for b in BEHAVIORS}
        start["InCorridor"] = HI
        start["FollowLeftWall"] = HI
        self.keys = {b: [(0.0, v)] for b, v in start.items()}

    def value(self, sig: str) -> float:
        return self.keys[sig][-1][1]

    def move(self, sig: str, t0: float, t1: float, v: float) -> None:
        last_t = self.keys[sig][-1][0]
        t0 = max(t0, last_t)
        self.keys[sig].append((t0, self.value(sig)))
        self.keys[sig].append((max(t1, t0 + 1e-3), v))

    def j(self, lo: float, hi: float) -> float:
        return float(self.rng.uniform(lo, hi))

    # -- episodes --------------------------------------------------------------------------

    def corridor(self, t: float, dur: float) -> float:
        """Wall following with side switches, obstacle bursts, spikes and chatter."""
        end = t + dur
        wall = "FollowLeftWall" if self.value("FollowLeftWall") > 0.5 else "FollowRightWall"
        if self.value(wall) < 0.5:
            self.move(wall, t, t + self.j(0.5, 1.0), HI)
        cur = t + 1.0
        while cur < end - 2.0:
            r = self.rng.random()
            if r < 0.25:  # obstacle: avoid for a while, wall following pauses
                up, hold, down = self.j(0.3, 0.5), self.j(0.5, 1.5), self.j(0.3, 0.5)
                if cur + up + hold + down + 0.5 >= end:
                    break
                self.move("AvoidColl", cur, cur + up, HI)
                self.move(wall, cur, cur + up, 0.5)
                self.move("AvoidColl", cur + up + hold, cur + up + hold + down, LO)
                self.move(wall, cur + up + hold, cur + up + hold + down, HI)
                self.events.append(("obstacle", cur + up + hold + down))
                cur += up + hold + down + self.j(0.5, 2.0)
            elif r < 0.45:  # a spike shorter than the minimum duration
                sig = self.rng.choice(["AvoidColl", "Wander", "TurnToDoor"])
                w = self.j(0.05, 0.15)
                base = self.value(sig)
                self.move(sig, cur, cur + w, 0.9)
                self.move(sig, cur + w, cur + 2 * w, base)
                cur += 2 * w + self.j(0.5, 1.5)
            elif r < 0.6:  # chatter of InCorridor around hi
                w = self.j(0.05, 0.15)
                self.move("InCorridor", cur, cur + w, 0.76)
                self.move("InCorridor", cur + w, cur + 2 * w, HI)
                cur += 2 * w + self.j(0.5, 1.5)
            elif r < 0.7:  # switch walls
                other = "FollowRightWall" if wall == "FollowLeftWall" else "FollowLeftWall"
                self.move(wall, cur, cur + self.j(0.5, 1.0), LO)
                self.move(other, cur, cur + self.j(0.5, 1.0), HI)
                wall = other
                cur += self.j(1.5, 3.0)
            else:
                cur += self.j(1.0, 3.0)
        return end

    def _approach(self, t: float) -> float:
        """Corridor -> facing the door (Fig. 3, 12-16): InCorridor falls, Turn/Close rise."""
        a = self.j(1.5, 3.0)
        for wall in ("FollowLeftWall", "FollowRightWall"):
            if self.value(wall) > LO:
                self.move(wall, t, t + a * 0.6, LO)
        self.move("InCorridor", t, t + a, LO)
        self.move("TurnToDoor", t, t + a * self.j(0.8, 0.95), 0.9)
        self.move("CloseToDoor", t, t + a, HI)
        return t + a + self.j(1.5, 3.0)  # TurnToDoor hi, InCorridor lo

    def enter(self, t: float, timeout: bool = False) -> float:
        """A full entry (Fig. 3 shape); with ``timeout`` TimeOut rises during it."""
        t = self._approach(t)
        if timeout:
            self.move("TimeOut", t - 1.0, t - 0.5, 0.9)
        c = self.j(1.0, 2.0)
        self.move("GoThruDoor", t, t + c, HI)
        self.move("TurnToDoor", t, t + c * 0.8, 0.08)
        t += c + self.j(0.7, 1.5)
        e = self.j(1.0, 2.0)
        self.move("CloseToDoor", t - self.j(0.0, 0.3), t + e * 0.9, LO)
        self.move("GoThruDoor", t, t + e, LO)
        self.move("TurnToDoor", t, t + e, LO)
        t += e
        self.move("Wander", t, t + self.j(0.5, 1.0), HI)
        if timeout:
            self.move("TimeOut", t + 1.0, t + 1.5, LO)
        self.events.append(("entry_timeout" if timeout else "entry", t))
        return t + 1.0

    def near_miss_turn(self, t: float) -> float:
        """Turns to the door, then away: back to the corridor without GoThruDoor."""
        t = self._approach(t)
        d = self.j(1.0, 2.0)
        self.move("TurnToDoor", t, t + d, LO)
        self.move("CloseToDoor", t, t + d, LO)
        self.move("InCorridor", t, t + d, HI)
        self.move("FollowLeftWall", t + d, t + d + 0.8, HI)
        self.events.append(("near_miss_turn", t + d))
        return t + d + 1.0

    def near_miss_halfway(self, t: float) -> float:
        """Pushes halfway through (GoThruDoor never reaches hi) and backs out."""
        t = self._approach(t)
        c = self.j(1.0, 2.0)
        self.move("GoThruDoor", t, t + c, self.j(0.45, 0.7))
        self.move("TurnToDoor", t, t + c, 0.08)
        t += c
        d = self.j(1.0, 2.0)
        self.move("GoThruDoor", t, t + d, LO)
        self.move("CloseToDoor", t, t + d, LO)
        self.move("TurnToDoor", t, t + d, LO)
        self.move("InCorridor", t, t + d, HI)
        self.move("FollowRightWall", t + d, t + d + 0.8, HI)
        self.events.append(("near_miss_halfway", t + d))
        return t + d + 1.0

    def room(self, t: float, dur: float) -> float:
        """Wandering in a room, with an occasional collision avoidance burst."""
        if self.rng.random() < 0.4:
            m = t + dur / 2
            self.move("AvoidColl", m, m + 0.4, HI)
            self.move("AvoidColl", m + 1.2, m + 1.6, LO)
            self.events.append(("obstacle", m + 1.6))
        return t + dur

    def leave(self, t: float) -> float:
        """Room -> corridor: GoThruDoor rises and falls, InCorridor rises."""
        self.move("Wander", t, t + 0.8, LO)
        c = self.j(1.0, 2.0)
        self.move("GoThruDoor", t + 0.5, t + 0.5 + c, HI)
        t += 0.5 + c + self.j(0.7, 1.5)
        e = self.j(1.0, 2.0)
        self.move("GoThruDoor", t, t + e, LO)
        self.move("InCorridor", t, t + e * 1.2, HI)
        self.move("FollowLeftWall", t + e, t + e + 0.8, HI)
        self.events.append(("exit", t + e * 1.2))
        return t + e * 1.2 + 0.5


def generate(
    hours: float = 1.0, seed: int = 0, dt_s: float = 1 / 40
) -> tuple[pl.DataFrame, Counter]:
    """A log of ``hours`` at ``1/dt_s`` Hz and the counts of the staged episodes.

    Door episodes (entry, exit, near misses) start every 20-40 s of simulated time; the
    counts are of the episodes complete at least one second before the log ends.
    """
    rng = np.random.default_rng(seed)
    cv = _Curves(rng)
    total = hours * 3600.0
    t = 0.0
    in_room = False
    while True:
        gap = cv.j(20.0, 40.0)
        if in_room:
            # Episode durations are a few seconds; stay for the rest of the gap.
            t = cv.room(t, max(3.0, gap - 8.0))
            if t + 12.0 > total:
                break
            t = cv.leave(t)
            in_room = False
            continue
        t = cv.corridor(t, max(4.0, gap - 10.0))
        if t + 20.0 > total:
            break
        r = rng.random()
        if r < 0.55:
            t = cv.enter(t)
            in_room = True
        elif r < 0.65:
            t = cv.enter(t, timeout=True)
            in_room = True
        elif r < 0.85:
            t = cv.near_miss_turn(t)
        else:
            t = cv.near_miss_halfway(t)
    n = int(round(total / dt_s))
    time_s = np.arange(n) * dt_s
    cols: dict[str, np.ndarray] = {"time": time_s}
    for b in BEHAVIORS:
        kt, kv = zip(*cv.keys[b], strict=True)
        x = np.interp(time_s, np.array(kt), np.array(kv))
        x += rng.normal(0.0, 0.008, n)
        cols[b] = np.clip(x, 0.0, 1.0)
    # Count what is complete, with time to spare for the last minimum run, inside the log.
    staged = Counter(kind for kind, end in cv.events if end <= total - 1.0)
    return pl.DataFrame(cols), staged
