"""The closed loop: world, DD engine, recorder and hooks at 40 Hz.

Each tick, in order: sense → engine step (percepts, activations, mixer) → physics step →
ground truth → hooks (``hook.on_tick(tick, time_s, state)``, in registration order) →
record (the activations, the truth and the pose estimate a hook may have set). Hooks are the online recognizer, localization, the executor; they may set the
engine's influence (``state.engine.set_influence``), emit events to ``facts.jsonl``
(``state.emit``) and ask the loop to stop (``state.request_stop(reason)``).
"""

from __future__ import annotations

import signal
import threading
from collections.abc import Callable, Iterable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from enum import StrEnum
from pathlib import Path
from typing import Any, Protocol

import numpy as np

from ddp.runtime.engine import Engine
from ddp.runtime.events import EventLog
from ddp.runtime.recorder import Recorder
from ddp.sim.world import Pose, Readings, Truth, World

__all__ = ["ClosedLoop", "EventLog", "Hook", "LoopResult", "LoopState", "RunStatus"]


class Hook(Protocol):
    """Called every tick after the world and the engine have advanced.

    Optional methods: ``on_start(state)`` before the first tick and ``on_finish(state)``
    after the last (also after an interruption); ``summary(state) -> dict`` and
    ``run_meta(state) -> dict`` add keys to run.json's summary and top level.
    """

    def on_tick(self, tick: int, time_s: float, state: LoopState) -> None: ...


@dataclass
class LoopState:
    """What hooks see: the current tick's data and the running parts."""

    engine: Engine
    world: World
    events: EventLog
    run_dir: Path | None = None
    scenario: Any = None
    tick: int = 0
    time_s: float = 0.0
    truth: Truth | None = None
    readings: Readings | None = None
    stop_reason: str | None = None
    interrupted: bool = False  # Ctrl-C or SIGTERM (not a hook's request)
    # the run is finishing (hooks' on_finish, the recorder's close, run.json): a further
    # Ctrl-C no longer raises, so that what was recorded is written out
    finishing: bool = False
    on_event: Callable[[dict], None] | None = None
    # the robot's own pose estimate, if a hook keeps one (recorded beside the truth)
    pose_estimate: tuple[float, float, float] | None = None

    @property
    def activations(self) -> np.ndarray:
        return self.engine.activations

    @property
    def behavior_names(self) -> list[str]:
        return self.engine.behavior_names

    @property
    def odometry_pose(self) -> Pose:
        return self.world.odometry()

    def request_stop(self, reason: str) -> None:
        if self.stop_reason is None:
            self.stop_reason = reason

    def emit(self, event: dict) -> None:
        """Append an event (a JSON-able dict with at least "time" and "event") to facts.jsonl."""
        self.events.write(event)
        if self.on_event is not None:
            self.on_event(event)


class RunStatus(StrEnum):
    """How a run ended (``run.json``'s ``status``)."""

    COMPLETED = "completed"
    """It ran for the requested simulated time."""
    STOPPED = "stopped"
    """A hook asked to stop (e.g. the goal was reached or found unreachable)."""
    INTERRUPTED = "interrupted"
    """Ctrl-C or SIGTERM: ended cleanly after the current tick."""
    RUNNING = "running"
    """Not ended (yet): run.json says so from the start, so a run that is killed says it."""
    FAILED = "failed"
    """An error ended it (e.g. an output could not be written); what was recorded is kept."""


@dataclass(frozen=True)
class LoopResult:
    ticks: int
    time_s: float
    status: RunStatus
    stop_reason: str | None
    timings_s: dict[str, float]


PHASES = ("physics", "laser", "engine", "recording", "hooks")
INTERRUPTED = "interrupted"  # the stop reason of an interruption


_GUARDED: set[int] = set()  # ids of the states a graceful_interrupts block guards now


@contextmanager
def graceful_interrupts(state: LoopState) -> Iterator[None]:
    """Ctrl-C (SIGINT) and SIGTERM end the run after the current tick instead of raising
    in the middle of it (e.g. inside clingo); a second Ctrl-C during a tick raises
    KeyboardInterrupt (out of a tick that hangs), but not once the run is finishing
    (``state.finishing``: the hooks' on_finish, the recorder's close, run.json), so that
    the records and run.json are written however often Ctrl-C is pressed.

    Nested blocks for the same state are one block (the outermost restores the handlers).
    """
    if threading.current_thread() is not threading.main_thread() or id(state) in _GUARDED:
        yield
        return

    def stop(signum: int, frame: Any) -> None:
        again = state.interrupted
        state.interrupted = True
        state.stop_reason = state.stop_reason or INTERRUPTED
        if again and signum == signal.SIGINT and not state.finishing:
            raise KeyboardInterrupt

    old = {sig: signal.signal(sig, stop) for sig in (signal.SIGINT, signal.SIGTERM)}
    _GUARDED.add(id(state))
    try:
        yield
    finally:
        _GUARDED.discard(id(state))
        for sig, handler in old.items():
            signal.signal(sig, handler)


class ClosedLoop:
    """Runs a world and an engine together; optional recorder and hooks."""

    def __init__(
        self,
        world: World,
        engine: Engine,
        recorder: Recorder | None = None,
        hooks: Iterable[Hook] = (),
        events: EventLog | None = None,
        run_dir: Path | None = None,
        scenario: Any = None,
        clock: Callable[[], float] | None = None,
    ) -> None:
        self.world = world
        self.engine = engine
        self.recorder = recorder
        self.hooks = list(hooks)
        self.state = LoopState(engine, world, events or EventLog(None), run_dir, scenario)
        self.clock = clock

    def add_hook(self, hook: Hook) -> None:
        self.hooks.append(hook)

    def run(self, seconds: float, progress: Callable[[int, int], None] | None = None) -> LoopResult:
        """Run for ``seconds`` of simulated time (or until a hook requests a stop).

        Ctrl-C ends the run cleanly (status ``RunStatus.INTERRUPTED``); any other error closes the
        world (see ``World.close``) and propagates, after hooks and recorder are finished.
        """
        with graceful_interrupts(self.state):
            try:
                return self._run(seconds, progress)
            except BaseException:
                self.world.close()
                raise

    def _run(self, seconds: float, progress: Callable[[int, int], None] | None) -> LoopResult:
        n = round(seconds / self.world.dt_s)
        st = self.state
        world, engine, rec = self.world, self.engine, self.recorder
        timings = dict.fromkeys(PHASES, 0.0)
        clock = self.clock
        status = RunStatus.COMPLETED
        tick = recorded = 0
        hooks = [h.on_tick for h in self.hooks]
        try:
            st.truth = world.truth()
            if rec is not None:
                rec.record(0.0, engine.activations, st.truth, world.odometry())
            for hook in self.hooks:
                start = getattr(hook, "on_start", None)
                if start is not None:
                    start(st)
            for tick in range(1, n + 1):
                if clock is None:
                    readings = world.sense()
                    command = engine.step(readings)
                    world.step(command)
                    truth = world.truth()
                    time_s = tick * world.dt_s
                    st.tick, st.time_s, st.truth, st.readings = tick, time_s, truth, readings
                    for on_tick in hooks:
                        on_tick(tick, time_s, st)
                    if rec is not None:
                        odom = world.odometry()
                        rec.record(time_s, engine.activations, truth, odom, st.pose_estimate)
                    recorded = tick
                else:
                    t0 = clock()
                    readings = world.sense()
                    t1 = clock()
                    command = engine.step(readings)
                    t2 = clock()
                    world.step(command)
                    truth = world.truth()
                    t3 = clock()
                    time_s = tick * world.dt_s
                    st.tick, st.time_s, st.truth, st.readings = tick, time_s, truth, readings
                    for on_tick in hooks:
                        on_tick(tick, time_s, st)
                    t4 = clock()
                    if rec is not None:
                        odom = world.odometry()
                        rec.record(time_s, engine.activations, truth, odom, st.pose_estimate)
                    recorded = tick
                    t5 = clock()
                    timings["laser"] += t1 - t0
                    timings["engine"] += t2 - t1
                    timings["physics"] += t3 - t2
                    timings["hooks"] += t4 - t3
                    timings["recording"] += t5 - t4
                if progress is not None and tick % 40 == 0:
                    progress(tick, n)
                if st.interrupted or st.stop_reason is not None:
                    st.finishing = True
                    status = RunStatus.INTERRUPTED if st.interrupted else RunStatus.STOPPED
                    break
            st.finishing = True
        except KeyboardInterrupt:  # a second Ctrl-C during a tick
            st.finishing = True
            if rec is not None and st.tick > recorded:  # the tick it cut: recorded as is
                rec.record(
                    st.time_s, engine.activations, st.truth, world.odometry(), st.pose_estimate
                )
            status = RunStatus.INTERRUPTED
            st.interrupted = True
            st.stop_reason = st.stop_reason or INTERRUPTED
        except BaseException:
            self._finish(raising=False)  # the error that ended the run is the one to see
            raise
        self._finish(raising=True)
        return LoopResult(st.tick, st.time_s, status, st.stop_reason, timings)

    def _finish(self, raising: bool) -> None:
        """Every hook's on_finish, the recorder's close and the event log's, each done even
        if one before it failed; the first error is raised after all (if ``raising``)."""
        st = self.state
        st.finishing = True
        steps = [getattr(h, "on_finish", None) for h in self.hooks]
        calls: list[Callable[[], Any]] = [
            (lambda f=f: f(st))
            for f in steps
            if f is not None  # type: ignore[misc]
        ]
        if self.recorder is not None:
            calls.append(lambda: self.recorder.close(to_parquet=True))  # type: ignore[union-attr]
        calls.append(st.events.close)
        first: BaseException | None = None
        for call in calls:
            try:
                call()
            except BaseException as exc:  # re-raised below
                first = first or exc
        if first is not None and raising:
            raise first
