"""Several robots in one world: one closed loop per robot, stepped together, and the team
variables between them (paper Sec. 2).

Each tick, in order: every robot receives what has reached it of the others' team
variables (``member.receive``) → senses → steps its engine; the world steps all robots
at once (pymunk resolves their contacts with the walls and with each other); then per
robot: ground truth → its hooks (recognizer, localization, executor, ...) → its exports
(``member.exports``, published on the link) → its record (activations, own exports,
received values; truth). A robot whose hooks ask to stop (its errand done, or given up)
is done: its behaviors go on (without an operator; ``member.receive`` sees that the state
has a stop reason) until it is out of the others' way (``member.clear``: the office's
robots leave a doorway first; at most ``TeamLoop.MAX_CLEAR_S``), then it stands
still, still recorded; the run ends when every robot stands or the time is up.

With ``processes`` > 1 the robots' loops run in forked processes, each stepping its own
copy of the world in lockstep with the others (see :class:`TeamLoop`); the run is the
same, bit for bit.
"""

from __future__ import annotations

import contextlib
import gc
import math
import os
import pickle
import signal
import struct
import sys
import warnings
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, Protocol

from ddp.command import Command
from ddp.runtime import lockstep
from ddp.runtime.loop import (
    INTERRUPTED,
    ClosedLoop,
    LoopResult,
    LoopState,
    RunStatus,
    graceful_interrupts,
)
from ddp.runtime.team import TeamLink
from ddp.sim.world import World

__all__ = ["Member", "TeamLoop", "TeamMember", "TeamResult"]


class TeamMember(Protocol):
    """A robot's side of the team variables (a domain supplies it)."""

    def exports(self, state: LoopState) -> Mapping[str, float]:
        """This tick's values of the names the robot's behavior system exports."""
        ...

    def receive(self, values: Mapping[str, float], state: LoopState) -> None:
        """The others' values as they reached this robot (``<robot>_<name>``), before
        its engine steps: hand them to its behaviors (e.g. as percepts)."""
        ...

    def clear(self, state: LoopState) -> bool:
        """Whether the robot, done, is out of the others' way and may stand still
        (optional: without it a robot stands still at once)."""
        ...


@dataclass
class Member:
    """One robot of the team: its name, its closed loop (world view, engine, recorder,
    hooks, events) and its side of the team variables."""

    name: str
    loop: ClosedLoop
    team: TeamMember | None = None
    finished: bool = False
    result: LoopResult | None = None
    exported: Mapping[str, float] = field(default_factory=dict)


@dataclass(frozen=True)
class TeamResult:
    """How a team run ended: overall and per robot, and the robots' contacts."""

    ticks: int
    time_s: float
    status: RunStatus
    stop_reason: str | None
    robots: dict[str, LoopResult]
    robot_contacts: int  # ticks on which two robots touched (ground truth)
    # the robots another process ran: what run.json says of each (TeamLoop.describe), as
    # that process computed it; None if it did not report (a run cut by a second Ctrl-C)
    remote: dict[str, dict | None] = field(default_factory=dict)
    processes: int = 1  # the processes the robots ran in


class TeamLoop:
    """Runs the members' loops in one world (see the module docstring).

    With ``processes`` > 1 (and :func:`ddp.runtime.lockstep.available`), the robots run
    in that many processes (robot k in process k mod processes; the first robot in this
    one): each process steps its own copy of the world with every robot's command and
    runs the loops of its robots alone; twice a tick they swap the commands and the team
    variables (:class:`ddp.runtime.lockstep.Lockstep`). The run is the same, bit for bit,
    as in one process (but for an interrupt, which the other processes hear from the
    first at the next swap: a tick later); the robots' poses are compared every tick to
    make sure. Each process writes its robots' files; ``describe`` (if set) gives what
    run.json says of a robot, computed by the process that ran it. At most as many
    processes as CPUs.
    """

    MAX_CLEAR_S = 20.0  # a robot done stands still after this long, out of the way or not

    def __init__(
        self,
        world: World,
        members: Sequence[Member],
        link: TeamLink | None,
        processes: int | str = 1,
        describe: Callable[[Member], dict] | None = None,
        load: tuple[float, float, float] | None = None,
    ) -> None:
        """``load``: a :func:`ddp.runtime.lockstep.load_sample` from when the run began to
        be built (how busy the rest of the machine is since decides how many processes
        it gets; by default, from now)."""
        if len(members) != len(world.robots):
            raise ValueError("one member per robot of the world")
        if processes != "auto" and (not isinstance(processes, int) or processes < 1):
            raise ValueError('processes must be "auto" or at least 1')
        self.world = world
        self.members = list(members)
        self.link = link
        self.processes = processes
        self.describe = describe
        self._load = load or lockstep.load_sample()  # how busy the machine is, until the run

    def run(self, seconds: float, progress: Callable[[int, int], None] | None = None) -> TeamResult:
        """Run for ``seconds`` of simulated time or until every robot has stopped.

        Ctrl-C ends the run cleanly (``RunStatus.INTERRUPTED``); any other error closes
        the world and propagates, after every robot's hooks and recorder are finished.
        """
        first = self.members[0].loop.state
        with graceful_interrupts(first):
            try:
                n = self._processes()
                if n > 1:
                    return self._run_in_processes(n, seconds, progress, first)
                local = [True] * len(self.members)
                return self._run(seconds, progress, first, local, None)
            except BaseException:
                self.world.close()
                raise

    def _processes(self) -> int:
        """How many processes the run gets: ``processes`` (``"auto"``: one per robot, and
        no more than the cores the rest of the machine left idle while the team was
        built; processes in lockstep wait for each other, and on cores busy with other
        work they are slower than one), at most one per robot and per CPU, and 1 where
        :func:`ddp.runtime.lockstep.available` says no."""
        want = len(self.members) if self.processes == "auto" else int(self.processes)
        n = min(want, len(self.members), lockstep.cpus())
        if n <= 1 or not lockstep.available():
            return 1
        if self.processes == "auto":
            n = min(n, max(1, int(lockstep.idle_cpus(self._load) + 0.5)))
        return n

    def _run_in_processes(
        self,
        n: int,
        seconds: float,
        progress: Callable[[int, int], None] | None,
        first: LoopState,
    ) -> TeamResult:
        """Fork ``n - 1`` processes, each running its robots (robot k in process k mod n),
        this one the others; wait for them."""
        owner = [k % n for k in range(len(self.members))]
        names = [
            "the process of "
            + ", ".join(m.name for k, m in enumerate(self.members) if owner[k] == i)
            for i in range(n)
        ]
        step = lockstep.Lockstep(n, names=names)
        self._owner = owner
        sys.stdout.flush()
        sys.stderr.flush()
        pids: list[int] = []
        step.alive = lambda i: _alive(pids[i - 1])
        # what the process holds when it forks is left alone by the garbage collector
        # (in both processes, for the run): its passes would touch, and so copy, every
        # page the two share
        gc.freeze()
        try:
            for index in range(1, n):
                with warnings.catch_warnings():
                    # Python 3.12+ warns of fork() in a process with threads (a progress
                    # bar's refresh): the child runs its robots' loops, none of theirs
                    warnings.filterwarnings(
                        "ignore", message=".*fork.*", category=DeprecationWarning
                    )
                    pid = os.fork()
                if pid == 0:  # pragma: no cover - the child's coverage is not collected
                    self._child(step, index, owner, seconds, first)
                pids.append(pid)
        except BaseException as exc:  # a fork that failed: the children forked leave
            step.fail(f"the team's processes could not start: {exc}", exc)
            for pid in pids:
                _reap(pid)
            step.close()
            gc.unfreeze()
            self._finish(raising=False, local=[o == 0 for o in owner])
            raise
        try:
            return self._run(seconds, progress, first, [o == 0 for o in owner], step)
        finally:
            for pid in pids:
                _reap(pid)
            step.close()
            gc.unfreeze()

    def _child(
        self,
        step: lockstep.Lockstep,
        index: int,
        owner: list[int],
        seconds: float,
        first: LoopState,
    ) -> None:
        """A forked process: run its robots, then leave without running this process's
        clean-ups (they belong to the parent)."""
        code = 1
        try:
            # the terminal's Ctrl-C reaches every process: the first process decides
            # when the run ends (and says so), but a second Ctrl-C breaks a tick that
            # hangs here as it does there; SIGTERM is the first process's to hear
            signal.signal(signal.SIGINT, _second_interrupt(self.members, owner, index))
            signal.signal(signal.SIGTERM, signal.SIG_IGN)
            # output of its own, on the same descriptors: a thread of the parent (a progress
            # bar's) may have held the lock of sys.stdout's buffer when it forked
            for name, fd in (("stdout", 1), ("stderr", 2)):
                was = getattr(sys, f"__{name}__", None)
                encoding = getattr(was, "encoding", None) or "utf-8"
                setattr(
                    sys,
                    name,
                    open(  # noqa: SIM115 - this process's to its end
                        fd,
                        "w",
                        buffering=1,
                        closefd=False,
                        encoding=encoding,
                        errors="backslashreplace",
                    ),
                )
            parent = os.getppid()
            step.index = index
            step.alive = lambda i: os.getppid() == parent
            self._run(seconds, None, first, [o == index for o in owner], step)
            code = 0
        except BaseException:  # noqa: S110 - told to the others by _run (step.fail)
            pass
        finally:
            with contextlib.suppress(BaseException):
                sys.stdout.flush()
                sys.stderr.flush()
            os._exit(code)

    def _run(
        self,
        seconds: float,
        progress: Callable[[int, int], None] | None,
        first: LoopState,
        local: list[bool],
        step: lockstep.Lockstep | None,
    ) -> TeamResult:
        world, members = self.world, self.members
        n = round(seconds / world.dt_s)
        status = RunStatus.COMPLETED
        tick = 0
        interrupted = False  # with several processes: Ctrl-C, as the first process said
        processes = step.n if step is not None else 1
        remote: dict[str, dict | None] = {
            m.name: None for m, own in zip(members, local, strict=True) if not own
        }
        sides: list[_Side] = []
        try:
            sides = [
                _Side(m, robot, self.link, mine)
                for m, robot, mine in zip(members, world.robots, local, strict=True)
            ]
            own = [side for side in sides if side.local]
            if step is not None:
                self._wire = _Wire.of(self._owner, sides, self.link)
                for side in own:  # events go to the first process's listener, in robot order
                    side.forward()
            for side in sides:
                side.read_link(0)
            for side in own:
                st = side.state
                st.truth = side.truth()
                side.record(0.0)
                for hook in side.member.loop.hooks:
                    start = getattr(hook, "on_start", None)
                    if start is not None:
                        start(st)
            for side in own:
                side.on_ticks = [hook.on_tick for hook in side.member.loop.hooks]
            if step is not None:  # the start's events (the first plans), robot by robot
                held = {i: side.take_events() for i, side in enumerate(sides) if side.local}
                told: dict[int, list[dict]] = {}
                for raw in step.exchange_large(pickle.dumps(held, pickle.HIGHEST_PROTOCOL)):
                    told.update(pickle.loads(raw))
                if step.index == 0:
                    self._tell(sides, told)
            commands: list[Any] = [None] * len(sides)
            for tick in range(1, n + 1):
                for i, side in enumerate(sides):
                    view = side.read_link(tick)  # a robot that stands records it too
                    if not side.local:
                        continue  # (read all the same: the link is the same in every process)
                    m, st = side.member, side.state
                    if m.finished:
                        commands[i] = None
                        continue
                    if side.on_received is not None:
                        side.on_received(view, st)
                    st.readings = readings = side.sense()
                    commands[i] = side.step(readings)
                if step is not None:
                    self._swap_commands(step, sides, commands, tick)
                world.step_all(commands)
                time_s = tick * world.dt_s
                for side in own:
                    m, st = side.member, side.state
                    st.truth = side.truth()
                    if not m.finished:
                        st.tick, st.time_s = tick, time_s
                        for on_tick in side.on_ticks:
                            on_tick(tick, time_s, st)
                        if side.exports is not None:
                            m.exported = side.exports(st)
                stop_all = first.interrupted if step is None else interrupted
                ends = {
                    i: self._end(side.member, side.state, tick, time_s, stop_all)
                    for i, side in enumerate(sides)
                    if side.local
                }
                if step is not None:
                    interrupted = self._swap_ends(step, sides, ends, first)
                for i, side in enumerate(sides):
                    m = side.member
                    if side.publish is not None:  # a stopped robot's zeros too
                        side.sent = side.publish(m.name, tick, m.exported)
                    if side.local:
                        side.record(time_s)
                    if ends.get(i):
                        self._stop(m)
                if progress is not None and tick % 40 == 0:
                    progress(tick, n)
                if first.interrupted if step is None else interrupted:
                    status = RunStatus.INTERRUPTED
                    break
                if all(m.finished for m in members):
                    status = RunStatus.STOPPED
                    break
        except KeyboardInterrupt:  # a second Ctrl-C during a tick
            for m, mine in zip(members, local, strict=True):
                if mine:  # no further Ctrl-C out of what follows: the records get written
                    m.loop.state.finishing = True
            status = RunStatus.INTERRUPTED
            first.interrupted = True
            if step is not None:  # the other processes finish their robots, and leave
                step.fail("interrupted (Ctrl-C)", KeyboardInterrupt())
                self._tell_held(step, sides)
                step = None
        except BaseException as exc:
            if step is not None:
                step.fail(self._failure(exc, local), exc)
                self._tell_held(step, sides)
            self._finish(raising=False, local=local)
            raise
        time_s = tick * world.dt_s
        try:
            for m, mine in zip(members, local, strict=True):
                st = m.loop.state
                if not mine:
                    if m.result is None:  # a robot of another process that did not report
                        m.result = LoopResult(tick, time_s, RunStatus.INTERRUPTED, INTERRUPTED, {})
                    continue
                if first.interrupted:
                    st.interrupted = True
                    st.stop_reason = st.stop_reason or INTERRUPTED
                if m.result is None:
                    m.result = LoopResult(
                        tick,
                        time_s,
                        RunStatus.INTERRUPTED if first.interrupted else RunStatus.COMPLETED,
                        st.stop_reason,
                        {},
                    )
            self._finish(raising=True, local=local)
            if step is not None:
                self._swap_reports(step, sides, local, remote)
        except BaseException as exc:
            if step is not None:
                step.fail(self._failure(exc, local), exc)
            raise
        reasons = [f"{m.name}: {m.result.stop_reason}" for m in members if m.result.stop_reason]
        return TeamResult(
            tick,
            time_s,
            status,
            "; ".join(reasons) or None,
            {m.name: m.result for m in members},  # type: ignore[misc]
            world.robot_contacts,
            remote,
            processes,
        )

    # -- several processes --------------------------------------------------------------
    def _swap_commands(
        self, step: lockstep.Lockstep, sides: list[_Side], commands: list[Any], tick: int
    ) -> None:
        """Every process's commands of this tick, and a check that the worlds agree (the
        robots' poses, as each process's copy has them after the last step). Packed as
        doubles: the poses of every robot, then (given, v, omega) per robot of the sender."""
        wire = self._wire
        poses = [v for r in self.world.robots for v in r._pose]
        mine = []
        for i in wire.own[step.index]:
            c = commands[i]
            mine += (0.0, 0.0, 0.0) if c is None else (1.0, c.v_m_s, c.omega_rad_s)
        out = step.exchange(wire.commands[step.index].pack(*poses, *mine))
        n = len(poses)
        for k, raw in enumerate(out):
            if k == step.index:
                continue
            values = wire.commands[k].unpack(raw)
            if list(values[:n]) != poses:
                raise lockstep.LockstepError(
                    f"the processes' worlds went apart at tick {tick}: the robots' poses "
                    f"{values[:n]} (process {k}) != {tuple(poses)}"
                )
            for j, i in enumerate(wire.own[k]):
                given, v, w = values[n + 3 * j : n + 3 * j + 3]
                commands[i] = Command(v, w) if given else None

    def _swap_ends(
        self, step: lockstep.Lockstep, sides: list[_Side], ends: dict[int, bool], first: LoopState
    ) -> bool:
        """Every robot's exports of this tick, what its owner decided about its end
        (whether it stands still now, its result once), its events; and whether the run
        is interrupted (as the first process, which hears Ctrl-C, says). Packed as
        doubles (the flag, then per robot of the sender: its end, its exports in the
        link's order), then what is rare (results, events) pickled, if any."""
        wire = self._wire
        fixed = [1.0 if first.interrupted else 0.0]
        rare = {}
        for i in wire.own[step.index]:
            side = sides[i]
            m = side.member
            fixed.append(1.0 if ends[i] else 0.0)
            fixed += [m.exported.get(k, math.nan) for k in wire.exports[i]]
            result = None
            if m.result is not None and not side.result_sent:  # once, when it is decided
                result, side.result_sent = m.result, True
            events = side.take_events()
            if result is not None or events:
                rare[i] = (result, events)
        packed = wire.ends[step.index].pack(*fixed)
        if rare:
            packed += pickle.dumps(rare, protocol=pickle.HIGHEST_PROTOCOL)
        out = step.exchange(packed)
        interrupted = False
        told: dict[int, list[dict]] = {}
        for k, raw in enumerate(out):
            layout = wire.ends[k]
            values = layout.unpack_from(raw)
            if k == 0:
                interrupted = values[0] != 0.0
            if len(raw) > layout.size:
                for i, (result, events) in pickle.loads(raw[layout.size :]).items():
                    told[i] = events
                    if result is not None and k != step.index:
                        sides[i].member.result = result
            if k == step.index:
                continue
            at = 1
            for i in wire.own[k]:
                names = wire.exports[i]
                ends[i] = values[at] != 0.0
                m = sides[i].member
                if names:
                    m.exported = dict(zip(names, values[at + 1 : at + 1 + len(names)], strict=True))
                at += 1 + len(names)
        if step.index == 0:  # the first process tells the listener, robot by robot
            self._tell(sides, told)
        if interrupted and step.index != 0:
            first.interrupted = True  # this process's copy of the flag: as the first's
        return interrupted

    def _swap_reports(
        self,
        step: lockstep.Lockstep,
        sides: list[_Side],
        local: list[bool],
        remote: dict[str, dict | None],
    ) -> None:
        """At the end: every robot's result, what run.json says of it (``describe``, by
        the process that ran it) into ``remote`` for the robots of the others, and the
        events of its finish (e.g. what the recognizer's end made certain)."""
        mine = {}
        for k, (m, own) in enumerate(zip(self.members, local, strict=True)):
            if own:
                report = self.describe(m) if self.describe else None
                mine[k] = (m.result, report, sides[k].take_events())
        told: dict[int, list[dict]] = {}
        for raw in step.exchange_large(pickle.dumps(mine, protocol=pickle.HIGHEST_PROTOCOL)):
            for k, (result, report, events) in pickle.loads(raw).items():
                told[k] = events
                if not local[k]:
                    self.members[k].result = result
                    remote[self.members[k].name] = report
        if step.index == 0:
            self._tell(sides, told)

    def _tell_held(self, step: lockstep.Lockstep, sides: list[_Side]) -> None:
        """A run that ends with an error: the first process's own robots' events held
        for the swap that does not come, to the listener."""
        if step.index == 0:
            self._tell(sides, {i: s.take_events() for i, s in enumerate(sides) if s.local})

    @staticmethod
    def _tell(sides: list[_Side], told: dict[int, list[dict]]) -> None:
        """Every robot's events of a swap to its listener, in robot order (the order of
        one process)."""
        for i in sorted(told):
            for event in told[i]:
                sides[i].tell(event)

    def _failure(self, exc: BaseException, local: list[bool]) -> str:
        names = ", ".join(m.name for m, own in zip(self.members, local, strict=True) if own)
        return f"the process of {names} failed: {type(exc).__name__}: {exc}"

    # -- ends --------------------------------------------------------------------------
    def _end(self, m: Member, st: LoopState, tick: int, time_s: float, stop_all: bool) -> bool:
        """Whether robot ``m`` stands still from now on; its result once it is done."""
        if m.finished or not (st.stop_reason is not None or stop_all):
            return False
        if m.result is None:  # done: when, and why
            done = RunStatus.INTERRUPTED if st.interrupted else RunStatus.STOPPED
            m.result = LoopResult(tick, time_s, done, st.stop_reason, {})
        return stop_all or self._clear(m, st, tick)

    def _clear(self, m: Member, st: LoopState, tick: int) -> bool:
        """A robot that is done may stand still once it is out of the others' way (its
        side of the link says so, e.g. not in a doorway), or after ``MAX_CLEAR_S``; until
        then its behaviors go on (without an operator)."""
        clear = getattr(m.team, "clear", None)
        waited_s = (tick - m.result.ticks) * self.world.dt_s if m.result is not None else 0.0
        return clear is None or waited_s >= self.MAX_CLEAR_S or bool(clear(st))

    def _stop(self, m: Member) -> None:
        """A robot is done: it stands still from now on, its exports are zero (and still
        sent every tick, so that a lost message does not leave a claim standing)."""
        m.finished = True
        m.exported = dict.fromkeys(m.exported, 0.0)

    def _finish(self, raising: bool, local: list[bool] | None = None) -> None:
        """Every robot's hooks, recorder and event log finished (of the robots this
        process runs), each even if another failed; the first error raised after all
        (if ``raising``)."""
        first: BaseException | None = None
        for k, m in enumerate(self.members):
            if local is not None and not local[k]:
                continue
            m.loop.state.finishing = True
            try:
                m.loop._finish(raising=True)
            except BaseException as exc:
                first = first or exc
        if first is not None and raising:
            raise first


@dataclass(frozen=True)
class _Wire:
    """How the processes pack a tick's swaps: which robots each process runs, each
    robot's exported names (in the link's order), the packing of each process's
    commands and ends."""

    own: list[list[int]]
    exports: list[tuple[str, ...]]
    commands: list[struct.Struct]
    ends: list[struct.Struct]

    @classmethod
    def of(cls, owner: list[int], sides: list[_Side], link: TeamLink | None) -> _Wire:
        n = max(owner) + 1
        own = [[i for i, o in enumerate(owner) if o == k] for k in range(n)]
        exports = [
            tuple(link.exports[s.member.name]) if link is not None and s.publish else ()
            for s in sides
        ]
        poses = 3 * len(sides)
        return cls(
            own,
            exports,
            [struct.Struct(f"<{poses + 3 * len(own[k])}d") for k in range(n)],
            [struct.Struct(f"<{1 + sum(1 + len(exports[i]) for i in own[k])}d") for k in range(n)],
        )


def _second_interrupt(
    members: list[Member], owner: list[int], index: int
) -> Callable[[int, Any], None]:
    """A forked process's SIGINT: the second breaks the tick (KeyboardInterrupt), unless
    its robots are finishing (their records are being written)."""
    heard = [0]
    states = [m.loop.state for k, m in enumerate(members) if owner[k] == index]

    def handler(signum: int, frame: Any) -> None:
        heard[0] += 1
        if heard[0] >= 2 and not any(st.finishing for st in states):
            raise KeyboardInterrupt

    return handler


def _alive(pid: int) -> bool:
    """Whether the child ``pid`` still runs (not exited, not killed)."""
    try:
        done, _ = os.waitpid(pid, os.WNOHANG)
    except ChildProcessError:
        return False
    if done:
        _REAPED.add(pid)
    return done == 0


_REAPED: set[int] = set()


def _reap(pid: int) -> None:
    """Wait for the child ``pid`` to end (it finishes its robots' files first)."""
    if pid in _REAPED:
        _REAPED.discard(pid)
        return
    with contextlib.suppress(ChildProcessError):
        os.waitpid(pid, 0)


class _Side:
    """One robot's parts of a tick, looked up once per run (the loop calls them at 40 Hz),
    and what it sent and received over the link this tick (its recorded team columns)."""

    __slots__ = (
        "member",
        "state",
        "local",
        "result_sent",
        "_events",
        "_listener",
        "sense",
        "step",
        "truth",
        "on_ticks",
        "on_received",
        "exports",
        "publish",
        "sent",
        "view",
        "_link_receive",
        "_record",
        "_engine",
        "_odometry",
    )

    def __init__(self, m: Member, robot: Any, link: TeamLink | None, local: bool = True) -> None:
        loop, team = m.loop, m.team
        self.local = local  # run by this process (else another one's, see TeamLoop)
        self.result_sent = False  # told the other processes the robot's result
        self._events: list[dict] | None = None  # held for the first process, if forwarded
        self._listener = loop.state.on_event
        self.member, self.state, self._engine = m, loop.state, loop.engine
        self.sense, self.truth, self._odometry = robot.sense, robot.truth, robot.odometry
        self.step = loop.engine.step
        self.on_ticks: list[Callable[[int, float, LoopState], None]] = []  # set after on_start
        self.exports = team.exports if team is not None else None
        # the member's handler of what arrived (TeamMember.receive), the link's sending
        # and receiving ends
        self.on_received: Callable[[Mapping[str, float], LoopState], None] | None = None
        self.publish: Callable[[str, int, Mapping[str, float]], tuple[float, ...]] | None = None
        self._link_receive: Callable[[str, int], Mapping[str, float]] | None = None
        if link is not None and team is not None:
            self.on_received, self.publish = team.receive, link.publish
            self._link_receive = link.receive
        # recorded after the activations with a link: the exports, then what was received
        self.sent: tuple[float, ...] | None = None
        if link is not None:
            self.sent = tuple(m.exported.get(k, 0.0) for k in link.exports[m.name])
        self.view: Mapping[str, float] = {}
        self._record = loop.recorder.record if loop.recorder is not None else None

    def forward(self) -> None:
        """Hold the robot's events to be sent (the first process tells the listener)."""
        if self._listener is not None:
            self._events = []
            self.state.on_event = self._events.append

    def take_events(self) -> list[dict]:
        """The events held since the last call."""
        if not self._events:
            return []
        out, self._events[:] = list(self._events), []
        return out

    def tell(self, event: dict) -> None:
        """An event of this robot (run by another process) to its listener."""
        if self._listener is not None:
            self._listener(event)

    def read_link(self, tick: int) -> Mapping[str, float]:
        """What has reached the robot of the others' team variables by ``tick``."""
        if self._link_receive is not None:
            self.view = self._link_receive(self.member.name, tick)
        return self.view

    def record(self, time_s: float) -> None:
        """The tick's row of the robot's recorder (if it has one)."""
        if self._record is None:
            return
        st = self.state
        extra = None if self.sent is None else [*self.sent, *self.view.values()]
        self._record(
            time_s, self._engine.activations, st.truth, self._odometry(), st.pose_estimate, extra
        )
