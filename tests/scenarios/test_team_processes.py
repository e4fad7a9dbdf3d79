"""A team run in several processes (``[team] processes``) is the run in one process, bit
for bit; a failure in either process, an interrupt and a world that goes apart end it
cleanly, with every robot's files."""

from __future__ import annotations

import errno
import hashlib
import json
import os
import signal
import threading
import time
from pathlib import Path

import pyarrow.parquet as pq
import pytest

from ddp.errors import OutputError
from ddp.runtime.lockstep import LockstepError
from ddp.runtime.loop import RunStatus
from ddp.scenario import prepare

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "two_robots"
# keys of how the run was run, not of what happened: a plan's time, the processes
WALL_CLOCK = ("plan_seconds", "seconds", "processes")


def _strip(value):
    if isinstance(value, dict):
        return {k: _strip(v) for k, v in value.items() if k not in WALL_CLOCK}
    if isinstance(value, list):
        return [_strip(v) for v in value]
    return value


def digest(run_dir: Path) -> dict[str, str]:
    """Every file of a run that says what happened (tables by content, logs by bytes)."""
    out = {}
    for path in sorted(run_dir.iterdir()):
        if path.suffix == ".parquet":
            data = repr(pq.read_table(path).to_pydict()).encode()
        elif path.name.startswith("plan-"):  # a plan's line says how long it took
            lines = [_strip(json.loads(line)) for line in path.read_text().splitlines()]
            data = json.dumps(lines, sort_keys=True).encode()
        elif path.suffix in (".jsonl", ".pddl"):
            data = path.read_bytes()
        elif path.name == "run.json":  # its "seconds" is simulated: kept
            meta = json.loads(path.read_text())
            data = json.dumps({**_strip(meta), "seconds": meta["seconds"]}).encode()
        else:
            continue
        out[path.name] = hashlib.sha256(data).hexdigest()
    return out


def team(out: Path, processes: int, hooks=(), **kwargs):
    """The example prepared into ``out`` for ``processes``, with ``(robot index, hook)``s."""
    parts = prepare(EXAMPLE, seed=0, out=out, **kwargs)
    parts.team_loop.processes = processes
    for robot, hook in hooks:
        parts.robots[robot].loop.add_hook(hook)
    return parts


def run(tmp_path: Path, processes: int, seconds: float, seed: int = 0, **kwargs):
    events: list[dict] = []
    parts = prepare(
        EXAMPLE, seed=seed, out=tmp_path / f"run-{processes}", on_event=events.append, **kwargs
    )
    parts.team_loop.processes = processes
    try:
        result, meta = parts.run(seconds)
    finally:
        parts.release()
    return parts, result, events


@pytest.mark.parametrize("seed", [0, 3])
def test_two_processes_run_the_one_process_run(tmp_path, seed):
    one, r1, events1 = run(tmp_path, 1, 100.0, seed)
    two, r2, events2 = run(tmp_path, 2, 100.0, seed)
    assert r2.remote.keys() == {"r2"} and r1.remote == {}
    assert (r1.processes, r2.processes) == (1, 2)
    assert digest(two.run_dir) == digest(one.run_dir)
    assert {"activations-r2.parquet", "truth-r2.parquet", "facts-r2.jsonl"} <= set(
        p.name for p in two.run_dir.iterdir()
    )
    # every robot's events reach the listener of the first process, in the order of
    # the one-process run
    assert [_strip(e) for e in events2] == [_strip(e) for e in events1]
    assert any(e["robot"] == "r2" for e in events2)
    assert r2.robots == r1.robots and r2.ticks == r1.ticks
    # what the pictures draw of r2 (its occurrences, its operators) is there too
    rec1, rec2 = one.robots[1].recognition, two.robots[1].recognition
    assert rec2.occurrences == rec1.occurrences
    assert rec2.occurrences or seed != 0  # seed 0: r2 is recognized in roomb at 83 s
    plans1, plans2 = one.robots[1].deliberation.plan_events, two.robots[1].deliberation.plan_events
    assert [_strip(e) for e in plans2] == [_strip(e) for e in plans1] and plans2


class Boom:
    """A hook that fails at a tick."""

    def __init__(self, tick: int) -> None:
        self.tick = tick

    def on_tick(self, tick, time_s, state):
        if tick == self.tick:
            raise ValueError(f"boom at tick {tick}")


@pytest.mark.parametrize("robot", [0, 1], ids=["in-the-first-process", "in-the-other"])
def test_a_failure_in_either_process_ends_the_run_with_every_robots_files(tmp_path, robot):
    parts = team(tmp_path / "run", 2, [(robot, Boom(200))])
    try:
        with pytest.raises((ValueError, LockstepError), match="boom at tick 200"):
            parts.run(30.0)
    finally:
        parts.release()
    meta = json.loads((parts.run_dir / "run.json").read_text())
    assert meta["status"] == "failed" and "boom at tick 200" in meta["summary"]["stop_reason"]
    for name in ("r1", "r2"):  # both robots' records kept, up to the failure
        rows = pq.read_table(parts.run_dir / f"truth-{name}.parquet").num_rows
        assert 190 <= rows <= 201


class Interrupt:
    """Ctrl-C at a tick, as the first process's signal handler would set it."""

    def __init__(self, tick: int) -> None:
        self.tick = tick

    def on_tick(self, tick, time_s, state):
        if tick == self.tick:
            state.interrupted = True
            state.stop_reason = state.stop_reason or "interrupted"


def test_an_interrupt_ends_every_process_and_keeps_the_records(tmp_path):
    parts = team(tmp_path / "run", 2, [(0, Interrupt(120))])
    try:
        result, meta = parts.run(60.0)
    finally:
        parts.release()
    assert result.status == RunStatus.INTERRUPTED
    assert result.robots["r2"].status == RunStatus.INTERRUPTED
    assert meta["summary"]["robots"]["r2"]["stop_reason"] == "interrupted"
    rows = [pq.read_table(parts.run_dir / f"truth-{r}.parquet").num_rows for r in ("r1", "r2")]
    assert rows[0] == rows[1] and 120 <= rows[0] <= 123


class Kidnap:
    """Moves the other robot's body in this process's copy of the world only."""

    def __init__(self, tick: int, world) -> None:
        self.tick, self.world = tick, world

    def on_tick(self, tick, time_s, state):
        if tick == self.tick:
            other = self.world.robots[1]
            x, y, a = other._pose
            other.place(x + 0.5, y, a)


def test_worlds_that_go_apart_are_an_error_naming_the_tick(tmp_path):
    parts = team(tmp_path / "run", 2)
    parts.robots[0].loop.add_hook(Kidnap(80, parts.world))
    try:
        with pytest.raises(LockstepError, match="worlds went apart at tick 81"):
            parts.run(20.0)
    finally:
        parts.release()


class SaysGoodbye:
    """Emits an event as it finishes (as the recognizer does with what the end of the
    stream makes certain)."""

    def on_tick(self, tick, time_s, state):
        pass

    def on_finish(self, state):
        state.emit({"time": state.time_s, "event": "goodbye"})


def test_events_of_a_finish_in_the_other_process_reach_the_listener(tmp_path):
    events: list[dict] = []
    parts = team(tmp_path / "run", 2, [(1, SaysGoodbye())], on_event=events.append)
    try:
        parts.run(5.0)
    finally:
        parts.release()
    assert [e["robot"] for e in events if e["event"] == "goodbye"] == ["r2"]


class Full:
    """A disk that fills up under one robot's hook."""

    def on_tick(self, tick, time_s, state):
        if tick == 100:
            raise OSError(errno.ENOSPC, "No space left on device", str(state.run_dir))


def test_a_full_disk_in_the_other_process_is_an_output_error_as_in_one(tmp_path):
    for processes in (1, 2):
        parts = team(tmp_path / f"run{processes}", processes, [(1, Full())])
        try:
            with pytest.raises(OutputError, match="ENOSPC"):
                parts.run(10.0)
        finally:
            parts.release()


class Hangs:
    """A hook of r2 that never returns from tick 40 (it notes its process id)."""

    def __init__(self, note: Path) -> None:
        self.note = note

    def on_tick(self, tick, time_s, state):
        if tick == 40:
            self.note.write_text(str(os.getpid()))
            while True:
                time.sleep(0.005)


def test_a_second_ctrl_c_breaks_a_tick_that_hangs_in_the_other_process(tmp_path):
    note = tmp_path / "pid"
    parts = team(tmp_path / "run", 2, [(1, Hangs(note))])

    def ctrl_c_twice() -> None:  # as a terminal does: to every process of the run
        while not note.exists() or not note.read_text():
            time.sleep(0.01)
        time.sleep(0.2)
        for _ in range(2):
            for pid in (os.getpid(), int(note.read_text())):
                os.kill(pid, signal.SIGINT)
            time.sleep(0.2)

    threading.Thread(target=ctrl_c_twice, daemon=True).start()
    try:
        result, meta = parts.run(30.0)
    finally:
        parts.release()
    assert result.status == RunStatus.INTERRUPTED
    r2 = meta["summary"]["robots"]["r2"]  # its process ended before it reported
    assert r2["final_region"] and "recognized" in r2 and r2["status"] == "interrupted"
    for name in ("r1", "r2"):  # both robots' records, up to the hang
        assert 39 <= pq.read_table(parts.run_dir / f"truth-{name}.parquet").num_rows <= 42


def test_one_process_where_lockstep_is_not_available(tmp_path, monkeypatch):
    from ddp.runtime import lockstep

    monkeypatch.setattr(lockstep, "available", lambda: False)  # e.g. an ARM machine
    _, result, _ = run(tmp_path, 2, 2.0)
    assert result.processes == 1 and result.remote == {}


@pytest.mark.parametrize("value", ["0", "17", '"many"', "1.5"])
def test_processes_is_auto_or_a_count(tmp_path, capsys, value):
    from ddp.cli import main

    folder = tmp_path / "team"
    folder.mkdir()
    text = (EXAMPLE / "scenario.toml").read_text().replace("../../", f"{EXAMPLE.parents[1]}/")
    lines = [
        f"processes = {value}" if ln.startswith("processes") else ln for ln in text.split("\n")
    ]
    (folder / "scenario.toml").write_text("\n".join(lines))
    (folder / "floor.toml").write_text((EXAMPLE / "floor.toml").read_text())
    assert main(["check", str(folder)]) == 2
    line = next(k for k, ln in enumerate(lines, 1) if ln.startswith("processes"))
    assert f"scenario.toml:{line}:1: 'processes' must be " in capsys.readouterr().err
