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
