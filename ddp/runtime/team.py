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
    >>> link.publish("r1", 0, {"DoorClaim": 1.0})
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
        for robot, names in self.exports.items():
            for name in names:
                self.board.export(robot, f"{robot}_{name}")
        self._rng = np.random.default_rng([seed, 0x7EA])
        self._queues = {
            (sender, receiver): collections.deque()
            for sender in self.exports
            for receiver in self.exports
            if sender != receiver
        }
        self._views = {
            receiver: {
                f"{sender}_{name}": 0.0
                for sender, names in self.exports.items()
                if sender != receiver
                for name in names
            }
            for receiver in self.exports
        }
        self.sent = 0
        self.lost = 0

    def received_names(self, robot: str) -> list[str]:
        """The names ``robot`` receives, in a fixed order (its recorded columns)."""
        return list(self._views[robot])

    def publish(self, robot: str, tick: int, values: dict[str, float]) -> None:
        """``robot``'s exports of ``tick``; a name it does not export is a PermissionError."""
        for name, value in values.items():
            self.board.set(robot, f"{robot}_{name}", value)
        message = {f"{robot}_{name}": float(v) for name, v in values.items()}
        arrive = tick + max(self.delay_ticks, 1)  # read at the earliest on the next tick
        loss = self.settings.loss
        for (sender, _receiver), queue in self._queues.items():
            if sender != robot:
                continue
            self.sent += 1
            if loss and self._rng.random() < loss:
                self.lost += 1
                continue
            queue.append((arrive, message))

    def receive(self, robot: str, tick: int) -> dict[str, float]:
        """What ``robot`` knows of the others' team variables at ``tick``."""
        view = self._views[robot]
        for (_sender, receiver), queue in self._queues.items():
            if receiver != robot:
                continue
            while queue and queue[0][0] <= tick:
                view.update(queue.popleft()[1])
        return view
