"""Events as they happen: ``facts.jsonl`` and ``plan.jsonl``, a JSON object a line.

Each line is written and flushed when the event happens, so a crash keeps every event
before it.
"""

from __future__ import annotations

import json
from pathlib import Path


class EventLog:
    """``facts.jsonl``: one JSON object a line, written and flushed as events happen."""

    def __init__(self, path: Path | None) -> None:
        self.path = path
        self._f = open(path, "w", encoding="utf-8") if path is not None else None  # noqa: SIM115
        self.events: list[dict] = []

    def write(self, event: dict) -> None:
        self.events.append(event)
        if self._f is not None:
            self._f.write(json.dumps(event, sort_keys=False) + "\n")
            self._f.flush()

    def close(self) -> None:
        if self._f is not None:
            self._f.close()
            self._f = None
