"""Run directories as transactions: each run claims a directory of its own and locks it.

- Without ``--out`` a run gets a new directory: ``runs/<scenario>-seed<N>``, or the first
  free of ``…-2``, ``…-3``, … (``os.mkdir`` decides, so two runs never share one).
- An explicit ``--out`` must not exist, or be empty; one that holds a run is refused
  unless ``overwrite``, and then only the files a run writes (:data:`RUN_FILES`, their
  temporary ``.NAME.tmp``/``.NAME.partial``) are removed, after the run's input was
  validated (:func:`ddp.scenario.prepare` does that). A directory is a run only if its
  ``run.json`` is a run's (JSON with a known ``status``), or it holds nothing but a lock
  file and run files (a run cut short); anything else in it (a user's ``notes.txt``, a
  folder) is refused, with or without ``overwrite``, naming it: ``--out ~ --overwrite``
  empties nothing.
- A lock (``fcntl.flock`` on ``.ddp-run.lock`` in the directory, released when the run
  ends or its process dies) keeps a second run out while one is writing.
- A claim whose run never started (bad input, Ctrl-C during assembly) is
  :meth:`RunDirectory.abandon`-ed: what it created is removed again.
"""

from __future__ import annotations

import contextlib
import fcntl
import json
import os
import re
import shutil
from dataclasses import dataclass, field
from pathlib import Path

from ddp.errors import InputError
from ddp.runfiles import single_name

LOCK_NAME = ".ddp-run.lock"
# the pictures of a run (ddp.scenario.pictures)
PICTURES = frozenset({"activations.png", "trajectory.png", "trajectory.gif"})
# what a run writes: the only files ``overwrite`` removes (a directory with only these
# and a lock file is a run cut short)
RUN_FILES = frozenset(
    {
        "run.json",
        "facts.jsonl",
        "plan.jsonl",
        "problem.pddl",
        "activations.arrows",
        "truth.arrows",
        "activations.parquet",
        "truth.parquet",
        *PICTURES,
    }
)
# the temporary files of an atomic write of a run file, left by a run that was killed:
# ``.run.json.tmp`` (results.write_json_atomic), ``.truth.parquet.partial`` (the recorder)
_TEMPORARY = re.compile(r"\.(?P<name>.+)\.(?:tmp|partial)\Z")
SHOWN = 5  # foreign entries named in a refusal
MAX_SUFFIX = 10_000  # runs/<name>-seed<N>-<k>: give up (an error) after this many


def _error(path: Path | str, message: str) -> InputError:
    return InputError(str(path) or "--out", f"run directory: {message}")


def _os_reason(exc: OSError) -> str:
    return exc.strerror or str(exc)


def is_run_file(path: Path) -> bool:
    """``path`` is a file a run writes (by its name, and a file, not a folder)."""
    m = _TEMPORARY.match(path.name)
    name = single_name(m.group("name") if m else path.name)  # a team's: facts-r2.jsonl
    return name in RUN_FILES and path.is_file() and not path.is_symlink()


def holds_run_json(path: Path) -> bool:
    """``path/run.json`` is a run's: a JSON object whose ``status`` is a run status."""
    from ddp.runtime.loop import RunStatus

    try:
        meta = json.loads((path / "run.json").read_bytes())
    except (OSError, ValueError):  # unreadable, not UTF-8, not JSON
        return False
    return isinstance(meta, dict) and meta.get("status") in set(RunStatus)


def _names(entries: list[str]) -> str:
    shown = ", ".join(entries[:SHOWN])
    return f"{shown}, …" if len(entries) > SHOWN else shown


@dataclass
class RunDirectory:
    """A claimed, locked run directory."""

    path: Path
    created: bool  # this claim made the directory (else it existed, empty or a run)
    holds_run: bool = False  # it held an earlier run: ``clear`` before writing
    made_parents: list[Path] = field(default_factory=list)  # deepest first
    _fd: int | None = field(default=None, repr=False)

    @property
    def locked(self) -> bool:
        return self._fd is not None

    def clear(self) -> None:
        """Remove the files a run writes (:data:`RUN_FILES` and their temporary files),
        nothing else; for ``overwrite`` (the claim refused a directory with more)."""
        for entry in os.scandir(self.path):
            if entry.name == LOCK_NAME or not is_run_file(Path(entry.path)):
                continue
            try:
                os.unlink(entry.path)
            except OSError as exc:
                raise _error(
                    self.path, f"cannot remove '{entry.name}': {_os_reason(exc)}"
                ) from None
        self.holds_run = False

    def release(self) -> None:
        """Give up the lock (the directory and its files stay)."""
        if self._fd is not None:
            fd, self._fd = self._fd, None
            with contextlib.suppress(OSError):
                fcntl.flock(fd, fcntl.LOCK_UN)
            os.close(fd)

    def abandon(self) -> None:
        """The run never started: remove what this claim created, then release."""
        try:
            if self.created:
                shutil.rmtree(self.path, ignore_errors=True)
            elif not self.holds_run:  # it was empty: empty it again
                with contextlib.suppress(OSError):
                    self.clear()
                with contextlib.suppress(OSError):
                    os.unlink(self.path / LOCK_NAME)
            for parent in self.made_parents:
                with contextlib.suppress(OSError):
                    parent.rmdir()  # only if still empty
        finally:
            self.release()

    def __del__(self) -> None:  # a claim dropped without release (e.g. a test's Parts)
        self.release()


def _make_parents(parent: Path) -> list[Path]:
    """Create ``parent`` and its missing ancestors; the ones created, deepest first."""
    missing = []
    p = parent
    while not p.exists() and p != p.parent:
        missing.append(p)
        p = p.parent
    for p in reversed(missing):
        try:
            p.mkdir()
        except FileExistsError:
            if not p.is_dir():
                raise _error(p, "exists and is not a directory") from None
        except NotADirectoryError:
            raise _error(p, "a part of the path is a file, not a directory") from None
        except OSError as exc:
            raise _error(p, f"cannot create: {_os_reason(exc)}") from None
    return missing


def _lock(path: Path) -> int | None:
    """An exclusive lock on ``path``'s lock file; None if another run holds it."""
    try:
        fd = os.open(path / LOCK_NAME, os.O_RDWR | os.O_CREAT | os.O_CLOEXEC, 0o644)
    except OSError as exc:
        raise _error(path, f"cannot write here: {_os_reason(exc)}") from None
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        os.close(fd)
        return None
    try:
        os.ftruncate(fd, 0)
        os.write(fd, f"{os.getpid()}\n".encode())
    except OSError as exc:
        os.close(fd)
        raise _error(path, f"cannot write here: {_os_reason(exc)}") from None
    return fd


def _holder(path: Path) -> str:
    try:
        pid = (path / LOCK_NAME).read_text().strip()
    except OSError:
        return ""
    return f" (pid {pid})" if pid.isdigit() else ""


def _entries(path: Path) -> list[str]:
    try:
        return sorted(name for name in os.listdir(path) if name != LOCK_NAME)
    except OSError as exc:
        raise _error(path, f"cannot read: {_os_reason(exc)}") from None


def claim_new(default: Path) -> RunDirectory:
    """A new directory ``default``, else the first free ``default-2``, ``default-3``, …"""
    made = _make_parents(default.parent)
    for k in range(1, MAX_SUFFIX + 1):
        candidate = default if k == 1 else default.with_name(f"{default.name}-{k}")
        try:
            candidate.mkdir()
        except FileExistsError:
            continue
        except OSError as exc:
            raise _error(candidate, f"cannot create: {_os_reason(exc)}") from None
        fd = _lock(candidate)
        if fd is None:  # another run took it over between mkdir and lock: next name
            continue
        return RunDirectory(candidate, created=True, made_parents=made, _fd=fd)
    raise _error(default, f"{MAX_SUFFIX} run directories of this name exist; pass --out")


def _not_a_run(path: Path, entries: list[str], foreign: list[str], had_lock: bool) -> str:
    """Why ``overwrite`` may not empty ``path``, naming what is in the way."""
    advice = "--overwrite removes only the files a run writes"
    if foreign and (holds_run_json(path) if "run.json" in entries else had_lock):
        return (
            f"holds a run and files no run writes ({_names(foreign)}); "
            f"{advice}: move them, or choose another --out"
        )
    why = "its run.json is not a run's" if "run.json" in entries else "no run.json"
    return (
        f"is not a run directory ({why}) and is not empty ({_names(foreign or entries)}); "
        f"{advice}: choose another --out"
    )


def claim_named(out: Path | str, overwrite: bool = False) -> RunDirectory:
    """``--out DIR``: new, empty, or (with ``overwrite``) a run directory to replace."""
    if str(out).strip() == "":
        raise _error("--out", "empty path; name a directory (or leave out --out)")
    path = Path(out)
    made: list[Path] = []
    created = False
    if path.exists() or path.is_symlink():
        if not path.is_dir():
            raise _error(path, "exists and is not a directory")
    else:
        made = _make_parents(path.parent)
        try:
            path.mkdir()
            created = True
        except FileExistsError:  # another run made it just now: claim it like any other
            pass
        except NotADirectoryError:
            raise _error(path, "a part of the path is a file, not a directory") from None
        except OSError as exc:
            raise _error(path, f"cannot create: {_os_reason(exc)}") from None
    had_lock = (path / LOCK_NAME).exists()  # a run wrote here before (maybe cut short)
    fd = _lock(path)
    if fd is None:
        raise _error(path, f"in use by another run{_holder(path)}; choose another --out")
    claim = RunDirectory(path, created=created, made_parents=made, _fd=fd)
    entries = _entries(path)
    if entries:
        foreign = [e for e in entries if not is_run_file(path / e)]
        # a run's run.json, else (a run cut short before it) the lock file of one
        is_run = not foreign and (holds_run_json(path) if "run.json" in entries else had_lock)
        if not overwrite or not is_run:
            if not had_lock:  # leave the directory as it was
                with contextlib.suppress(OSError):
                    os.unlink(path / LOCK_NAME)
            claim.release()
        if not is_run:
            raise _error(path, _not_a_run(path, entries, foreign, had_lock))
        if not overwrite:
            raise _error(
                path, "holds a run; pass --overwrite to replace it, or choose another --out"
            )
        claim.holds_run = True
    return claim


def claim(out: Path | str | None, default: Path, overwrite: bool = False) -> RunDirectory:
    """The run directory of a run: ``out`` if given (see :func:`claim_named`), else a new
    one named after ``default`` (see :func:`claim_new`)."""
    return claim_new(default) if out is None else claim_named(out, overwrite)
