"""Batch replay: the chronicles recognized offline on many logs, in parallel, with the
same results as one log at a time (:func:`ddp.recognizer.recognize` on each).

>>> expand_logs(["no/such/dir/*.parquet"])
Traceback (most recent call last):
...
ddp.errors.InputError: no/such/dir/*.parquet:1:1: no log matches this pattern
"""

from __future__ import annotations

import glob
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any

from ddp.errors import InputError
from ddp.sweep.engines import Done, Engine, PoolEngine, RayEngine, SerialEngine, check_address

GLOB_CHARS = frozenset("*?[")


def expand_logs(patterns: Sequence[str | Path]) -> list[Path]:
    """Paths and glob patterns (``runs/**/activations.parquet``, ``**`` recursive) as
    the logs they name, each once, in the order given (a pattern's matches sorted); a
    pattern that matches nothing is an error."""
    out: list[Path] = []
    seen: set[Path] = set()
    for pattern in patterns:
        text = str(pattern)
        if GLOB_CHARS & set(text):
            matches = sorted(Path(p) for p in glob.glob(text, recursive=True) if Path(p).is_file())
            if not matches:
                raise InputError(text, "no log matches this pattern")
        else:
            matches = [Path(text)]
        for p in matches:
            if p not in seen:
                seen.add(p)
                out.append(p)
    return out


@dataclass(frozen=True)
class _Replayed:
    """A log's occurrences as JSON objects, or why it could not be read."""

    log: str
    occurrences: tuple[dict, ...] = ()
    error: tuple[Any, ...] | None = None  # InputError's fields
    spans: tuple[dict, ...] = ()  # ``{"span": …}`` objects, when a chronicle has ``ends``


@lru_cache(maxsize=8)
def _chronicles(files: tuple[str, ...]) -> Any:
    from ddp.recognizer import load_chronicles

    return load_chronicles(files)


def replay_one(item: tuple[str, tuple[str, ...]]) -> _Replayed:
    """One log (``item``: the log and the chronicle files), as ``ddp replay LOG``."""
    from ddp.logio import read_log
    from ddp.recognizer.matching import recognize
    from ddp.recognizer.spans import fact_spans, has_ends

    log, files = item
    try:
        chronicles = _chronicles(files)
        activation_log = read_log(log)
        occurrences = recognize(activation_log, chronicles)
    except InputError as exc:
        return _Replayed(log, error=(exc.path, exc.message, exc.line, exc.col, exc.column))
    spans: tuple[dict, ...] = ()
    if has_ends(chronicles):
        time0 = float(activation_log.frame.get_column("time")[0])
        dt_s = activation_log.dt_s
        spans = tuple(s.to_json(dt_s, time0) for s in fact_spans(occurrences, chronicles))
    return _Replayed(log, tuple(o.to_json() for o in occurrences), spans=spans)


def engine_for(workers: int, ray: bool | str | None) -> Engine:
    """``ray``: None/False no Ray, True (or "") a local Ray, else a cluster's address."""
    if ray is not None and ray is not False:
        address = None if ray is True or ray == "" else check_address(str(ray))
        return RayEngine(workers=workers, address=address)
    return SerialEngine() if workers <= 1 else PoolEngine(workers=workers)


def replay_many(
    paths: Sequence[str | Path],
    chronicle_files: Sequence[str | Path],
    workers: int = 1,
    ray: bool | str | None = None,
) -> Iterator[dict]:
    """Recognize the chronicles offline on every log in ``paths``; one JSON-able dict per
    occurrence, ``{"log": PATH, **occurrence.to_json()}`` (``ddp replay --json``'s object
    with its log's path first), log by log in the order of ``paths``, each log's as
    :func:`ddp.recognizer.recognize` gives them, then (when a chronicle has ``ends``) one
    ``{"log": PATH, "span": …}`` per durative fact span, as ``ddp replay --json`` prints. ``workers`` processes (1: in this
    process), or Ray (``ray``: True for a local one, or a cluster's address). The
    chronicle files are checked before any log is read; a log that cannot be read (or
    lacks a chronicle's signal) raises its :class:`InputError` at its turn, after the
    earlier logs' occurrences."""
    if workers < 1:
        raise InputError("--workers", f"{workers}: must be at least 1")
    files = tuple(str(f) for f in chronicle_files)
    _chronicles(files)  # located errors before any work
    logs = [str(p) for p in paths]
    items = [(log, files) for log in logs]
    results: dict[int, _Replayed] = {}
    next_index = 0
    stream = engine_for(workers, ray).map(replay_one, items)
    try:
        for result in stream:
            if isinstance(result, Done):
                results[result.index] = result.value
            else:
                raise InputError(logs[result.index], f"replay could not complete: {result.reason}")
            while next_index in results:
                replayed = results.pop(next_index)
                next_index += 1
                if replayed.error is not None:
                    path, message, line, col, column = replayed.error
                    raise InputError(path, message, line, col, column)
                for occurrence in replayed.occurrences:
                    yield {"log": replayed.log, **occurrence}
                for span in replayed.spans:
                    yield {"log": replayed.log, **span}
    finally:
        stream.close()  # the pool or Ray is shut down, also when the caller stops early
