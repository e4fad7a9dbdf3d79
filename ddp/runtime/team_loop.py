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
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, Protocol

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


class TeamLoop:
    """Runs the members' loops in one world (see the module docstring)."""

    MAX_CLEAR_S = 20.0  # a robot done stands still after this long, out of the way or not

    def __init__(self, world: World, members: Sequence[Member], link: TeamLink | None) -> None:
        if len(members) != len(world.robots):
            raise ValueError("one member per robot of the world")
        self.world = world
        self.members = list(members)
        self.link = link

    def run(self, seconds: float, progress: Callable[[int, int], None] | None = None) -> TeamResult:
        """Run for ``seconds`` of simulated time or until every robot has stopped.

        Ctrl-C ends the run cleanly (``RunStatus.INTERRUPTED``); any other error closes
        the world and propagates, after every robot's hooks and recorder are finished.
        """
        first = self.members[0].loop.state
        with graceful_interrupts(first):
            try:
                return self._run(seconds, progress, first)
            except BaseException:
                self.world.close()
                raise

    def _run(
        self, seconds: float, progress: Callable[[int, int], None] | None, first: LoopState
    ) -> TeamResult:
        world, members = self.world, self.members
        n = round(seconds / world.dt_s)
        status = RunStatus.COMPLETED
        tick = 0
        try:
            sides = [
                _Side(m, robot, self.link) for m, robot in zip(members, world.robots, strict=True)
            ]
            for side in sides:
                st = side.state
                st.truth = side.truth()
                side.read_link(0)
                side.record(0.0)
                for hook in side.member.loop.hooks:
                    start = getattr(hook, "on_start", None)
                    if start is not None:
                        start(st)
            for side in sides:
                side.on_ticks = [hook.on_tick for hook in side.member.loop.hooks]
            commands: list[Any] = [None] * len(sides)
            for tick in range(1, n + 1):
                for i, side in enumerate(sides):
                    m, st = side.member, side.state
                    view = side.read_link(tick)  # a robot that stands records it too
                    if m.finished:
                        commands[i] = None
                        continue
                    if side.on_received is not None:
                        side.on_received(view, st)
                    st.readings = readings = side.sense()
                    commands[i] = side.step(readings)
                world.step_all(commands)
                time_s = tick * world.dt_s
                for side in sides:
                    m, st = side.member, side.state
                    st.truth = side.truth()
                    if not m.finished:
                        st.tick, st.time_s = tick, time_s
                        for on_tick in side.on_ticks:
                            on_tick(tick, time_s, st)
                        if side.exports is not None:
                            m.exported = side.exports(st)
                    if side.publish is not None:  # a stopped robot's zeros too
                        side.sent = side.publish(m.name, tick, m.exported)
                    side.record(time_s)
                    if not m.finished and (st.stop_reason is not None or first.interrupted):
                        if m.result is None:  # done: when, and why
                            done = RunStatus.INTERRUPTED if st.interrupted else RunStatus.STOPPED
                            m.result = LoopResult(tick, time_s, done, st.stop_reason, {})
                        if first.interrupted or self._clear(m, st, tick):
                            self._stop(m)
                if progress is not None and tick % 40 == 0:
                    progress(tick, n)
                if first.interrupted:
                    status = RunStatus.INTERRUPTED
                    break
                if all(m.finished for m in members):
                    status = RunStatus.STOPPED
                    break
        except KeyboardInterrupt:  # a second Ctrl-C during a tick
            status = RunStatus.INTERRUPTED
            first.interrupted = True
        except BaseException:
            self._finish(raising=False)
            raise
        time_s = tick * world.dt_s
        for m in members:
            st = m.loop.state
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
        self._finish(raising=True)
        reasons = [f"{m.name}: {m.result.stop_reason}" for m in members if m.result.stop_reason]
        return TeamResult(
            tick,
            time_s,
            status,
            "; ".join(reasons) or None,
            {m.name: m.result for m in members},  # type: ignore[misc]
            world.robot_contacts,
        )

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

    def _finish(self, raising: bool) -> None:
        """Every robot's hooks, recorder and event log finished, each even if another
        failed; the first error raised after all (if ``raising``)."""
        first: BaseException | None = None
        for m in self.members:
            m.loop.state.finishing = True
            try:
                m.loop._finish(raising=True)
            except BaseException as exc:
                first = first or exc
        if first is not None and raising:
            raise first


class _Side:
    """One robot's parts of a tick, looked up once per run (the loop calls them at 40 Hz),
    and what it sent and received over the link this tick (its recorded team columns)."""

    __slots__ = (
        "member",
        "state",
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

    def __init__(self, m: Member, robot: Any, link: TeamLink | None) -> None:
        loop, team = m.loop, m.team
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
