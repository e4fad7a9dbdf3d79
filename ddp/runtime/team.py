"""Team variables (paper Sec. 2): values a behavior system exports for other robots to read.

Only the exporting robot may change a variable; everyone else reads it.

```python
board = TeamVariables()
board.export("kurt1", "DoorBusy", 0.0)
board.set("kurt1", "DoorBusy", 1.0)   # the owner writes
board.get("DoorBusy")                 # anyone reads -> 1.0
board.set("kurt2", "DoorBusy", 0.0)   # PermissionError: owned by kurt1
```
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field


@dataclass
class TeamVariables:
    _values: dict[str, float] = field(default_factory=dict)
    _owners: dict[str, str] = field(default_factory=dict)

    def export(self, owner: str, name: str, value: float = 0.0) -> None:
        """Declare ``name`` as exported by ``owner`` (once)."""
        if name in self._owners and self._owners[name] != owner:
            raise PermissionError(
                f"team variable '{name}' is already exported by {self._owners[name]}"
            )
        self._owners[name] = owner
        self._values[name] = float(value)

    def set(self, robot: str, name: str, value: float) -> None:
        if name not in self._owners:
            raise KeyError(f"no team variable '{name}' (export it first)")
        if self._owners[name] != robot:
            raise PermissionError(
                f"team variable '{name}' is owned by {self._owners[name]}; {robot} may only read it"
            )
        self._values[name] = float(value)

    def get(self, name: str) -> float:
        if name not in self._values:
            raise KeyError(f"no team variable '{name}'")
        return self._values[name]

    def owner(self, name: str) -> str:
        return self._owners[name]

    def names(self) -> list[str]:
        return sorted(self._values)

    def snapshot(self) -> dict[str, float]:
        return dict(self._values)


@dataclass(frozen=True)
class LinkSettings:
    """The radio link between the robots: a message arrives ``delay_s`` after it was
    sent, or never (with probability ``loss``, each message to each robot drawn alone)."""

    delay_s: float = 0.1
    loss: float = 0.0


class TeamLink:
    """Team variables between robots over a lossy, delayed link.

    Each robot exports the names its behavior system declares; only it writes them (a
    :class:`TeamVariables` board holds the true values). Every tick a robot ``publish``es
    its values; another robot ``receive``s, as ``<robot>_<name>``, the latest values that
    have reached it (the last one that arrived stays when messages are lost; 0 until the
    first arrives). Seeded: a run is reproducible.

    >>> link = TeamLink({"r1": ("DoorClaim",), "r2": ("DoorClaim",)}, LinkSettings(0.05), 0.025)
    >>> link.publish("r1", 0, {"DoorClaim": 1.0})  # every name it exports: the values sent
    (1.0,)
    >>> link.receive("r2", 1)["r1_DoorClaim"], link.receive("r2", 2)["r1_DoorClaim"]
    (0.0, 1.0)
    """

    def __init__(
        self,
        exports: dict[str, tuple[str, ...]],
        settings: LinkSettings,
        dt_s: float,
        seed: int = 0,
    ) -> None:
        import collections

        import numpy as np

        if not 0.0 <= settings.loss <= 1.0:
            raise ValueError("loss must be a probability (0 to 1)")
        if settings.delay_s < 0:
            raise ValueError("delay_s must not be negative")
        self.exports = {robot: tuple(names) for robot, names in exports.items()}
        self.settings = settings
        self.delay_ticks = round(settings.delay_s / dt_s)
        self.board = TeamVariables()
        self._keys = {r: tuple(f"{r}_{n}" for n in names) for r, names in self.exports.items()}
        self._declared = {r: frozenset(names) for r, names in self.exports.items()}
        for robot, keys in self._keys.items():
            for key in keys:
                self.board.export(robot, key)
        self._lag = max(self.delay_ticks, 1)  # read at the earliest on the next tick
        self._rng = np.random.default_rng([seed, 0x7EA])
        self._draws: list[float] = []  # the loss draws of a block, as floats
        self._next = 0
        # per sender, its receivers' queues of (arrival tick, keys, values)
        self._outboxes: dict[str, list[collections.deque]] = {r: [] for r in self.exports}
        self._inboxes: dict[str, list[collections.deque]] = {r: [] for r in self.exports}
        for sender in self.exports:
            for receiver in self.exports:
                if sender != receiver:
                    queue: collections.deque = collections.deque()
                    self._outboxes[sender].append(queue)
                    self._inboxes[receiver].append(queue)
        # per sender: its names, their keys, its outboxes and its declared names (what
        # publish reads)
        self._senders = {
            r: (self.exports[r], self._keys[r], self._outboxes[r], self._declared[r])
            for r in self.exports
        }
        self._views = {
            receiver: {
                key: 0.0
                for sender, keys in self._keys.items()
                if sender != receiver
                for key in keys
            }
            for receiver in self.exports
        }
        self.sent = 0
        self.lost = 0

    def _lost(self) -> bool:
        """One draw of the loss (drawn in blocks: one message is one number)."""
        if self._next == len(self._draws):
            self._draws = self._rng.random(4096).tolist()
            self._next = 0
        self._next += 1
        return self._draws[self._next - 1] < self.settings.loss

    def received_names(self, robot: str) -> list[str]:
        """The names ``robot`` receives, in a fixed order (its recorded columns)."""
        return list(self._views[robot])

    def publish(self, robot: str, tick: int, values: Mapping[str, float]) -> tuple[float, ...]:
        """``robot``'s exports of ``tick`` (all its names); a name it does not export is a
        KeyError. Returns the values sent, in the order of its exports."""
        names, keys, outboxes, declared = self._senders[robot]
        if values.keys() != declared:
            self._refuse(robot, values)
        vals = tuple([float(values[n]) for n in names])
        self.board._values.update(zip(keys, vals, strict=True))  # declared: owned by robot
        message = (tick + self._lag, keys, vals)
        self.sent += len(outboxes)
        if self.settings.loss:
            for queue in outboxes:
                if self._lost():
                    self.lost += 1
                else:
                    queue.append(message)
        else:
            for queue in outboxes:
                queue.append(message)
        return vals

    def _refuse(self, robot: str, values: Mapping[str, float]) -> None:
        """The KeyError for values that are not exactly ``robot``'s exports."""
        unknown = sorted(set(values) - self._declared[robot])
        missing = sorted(self._declared[robot] - set(values))
        raise KeyError(
            f"no team variable '{unknown[0]}' of {robot}"
            if unknown
            else f"{robot} must publish all its team variables (missing {missing[0]})"
        )

    def receive(self, robot: str, tick: int) -> dict[str, float]:
        """What ``robot`` knows of the others' team variables at ``tick``."""
        view = self._views[robot]
        for queue in self._inboxes[robot]:
            while queue and queue[0][0] <= tick:
                _, keys, vals = queue.popleft()
                view.update(zip(keys, vals, strict=True))
        return view
