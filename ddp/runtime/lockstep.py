"""Processes that run in lockstep: each round, every process hands in a payload and gets
everyone's (an all-to-all exchange over shared memory).

The team loop runs its robots in several processes this way (``TeamLoop(processes=2)``):
each process owns some robots and steps a copy of the same world, and twice a tick they
swap what the others need (the commands before the physics step, the team variables
after the hooks). A round costs about a microsecond when every process has a core of its
own, where a pipe's round trip (waking the other process) costs tens of microseconds:
a waiting process spins on the others' round counters, and after some tens of
microseconds gives its core away between looks (the one it waits for may have none: the
machine is busy). That needs
stores to become visible in program order (x86-64's memory model), hence
:func:`available`.

Each process has a slot: its round counter (``-1``: it failed), a failure message, and
two areas used in turn for its payloads, each with its length (a process may write round
r + 1 while another still reads its round r; it cannot get to r + 2 before every other
has handed in r + 1, i.e. read r). A process writes the payload, then its length, then
the round; the others read them in the opposite order.
"""

from __future__ import annotations

import mmap
import os
import pickle
import platform
import struct
import time
from collections.abc import Callable

__all__ = ["Lockstep", "LockstepError", "available", "cpus", "idle_cpus", "load_sample"]

_INT = struct.Struct("<q")  # a slot's round (at 0), a payload's length (before it)
_HEAD = 16  # a slot's round (at 0), then whether its process failed (at 8)
_MESSAGE = 1 << 16  # a failure's message and exception, after the head
_FAILED = 1
_LOOK_S = 0.05  # a long wait checks this often that the process it waits for lives


class LockstepError(RuntimeError):
    """Another process of the lockstep failed or ended."""


def _raised(text: str, blob: bytes) -> BaseException:
    """What a failed process said: its exception itself if it crossed (an OSError stays
    one, a KeyboardInterrupt one, with a note of where), else a LockstepError."""
    try:
        exc = pickle.loads(blob) if blob else None
    except Exception:  # noqa: BLE001 - an exception that does not unpickle: the text says it
        exc = None
    if not isinstance(exc, BaseException):
        return LockstepError(text)
    exc.add_note(text)
    return exc


def cpus() -> int:
    """The CPUs this process may run on."""
    if hasattr(os, "sched_getaffinity"):
        return len(os.sched_getaffinity(0))
    return os.cpu_count() or 1


def load_sample() -> tuple[float, float, float] | None:
    """The busy CPU seconds so far of the CPUs this process may run on (``/proc/stat``),
    this process's own (with its children's) and the clock: the start of a look at how
    busy the rest of the machine keeps them (None where it cannot be read)."""
    mine = os.sched_getaffinity(0) if hasattr(os, "sched_getaffinity") else None
    busy = 0.0
    try:
        with open("/proc/stat") as f:
            for line in f:
                name, *fields = line.split()
                if not name.startswith("cpu") or name == "cpu":
                    continue
                if not name[3:].isdigit():
                    break
                if mine is None or int(name[3:]) in mine:
                    ticks = [int(v) for v in fields[:8]]
                    busy += sum(ticks) - ticks[3] - ticks[4]  # all but idle and iowait
        busy /= os.sysconf("SC_CLK_TCK")
    except (OSError, ValueError, IndexError):
        return None
    t = os.times()  # this process's CPU seconds, and its children's that ended
    return busy, t.user + t.system + t.children_user + t.children_system, time.perf_counter()


def idle_cpus(since: tuple[float, float, float] | None = None) -> float:
    """How many CPUs the rest of the machine left idle since ``since`` (a
    :func:`load_sample`; without one, over a look of 50 ms): the cores this process and
    its children would get. The CPU count where it cannot be read."""
    if since is None or time.perf_counter() - since[2] < 0.05:
        since = load_sample()
        time.sleep(0.05)
    now = load_sample()
    if since is None or now is None or now[2] <= since[2]:
        return float(cpus())
    others = (now[0] - since[0]) - (now[1] - since[1])  # CPU seconds not this process's
    return max(0.0, cpus() - others / (now[2] - since[2]))


def available() -> bool:
    """Whether this machine runs lockstep processes: x86-64 (stores seen in program
    order), fork, and at least two CPUs for this process."""
    return (
        platform.machine().lower() in ("x86_64", "amd64")
        and hasattr(os, "fork")
        and hasattr(os, "sched_yield")
        and cpus() >= 2
    )


class Lockstep:
    """The shared memory of ``n`` processes (made before they fork); ``index`` says which
    one this is (set in each process after the fork)."""

    SPIN_S = 50e-6  # a wait spins this long before it gives the core away between looks

    def __init__(self, n: int, capacity: int = 1 << 20, names: list[str] | None = None) -> None:
        """``names``: what each process is, for the errors (``"the process of r2"``)."""
        if n < 1:
            raise ValueError("a lockstep needs at least one process")
        self.n = n
        self.names = names or [f"process {i} of the lockstep" for i in range(n)]
        self.capacity = capacity
        self._slot = _HEAD + _MESSAGE + 2 * (capacity + 8)
        self._mem = mmap.mmap(-1, n * self._slot)  # anonymous, shared with the children
        self.index = 0
        self._round = 0
        self.alive: Callable[[int], bool] = lambda i: True  # set by the owner of the processes

    def _base(self, i: int) -> int:
        return i * self._slot

    def exchange(self, payload: bytes) -> list[bytes]:
        """Hand in this round's payload; everyone's, in process order."""
        if len(payload) > self.capacity:
            raise LockstepError(
                f"a payload of {len(payload)} bytes (at most {self.capacity} a round)"
            )
        r = self._round = self._round + 1
        mem, me = self._mem, self._base(self.index)
        area = _HEAD + _MESSAGE + (r % 2) * (self.capacity + 8)  # its length, then itself
        mem[me + area + 8 : me + area + 8 + len(payload)] = payload
        _INT.pack_into(mem, me + area, len(payload))
        _INT.pack_into(mem, me, r)  # the round last: the payload and its length are there
        unpack = _INT.unpack_from
        out: list[bytes] = []
        for i in range(self.n):
            if i == self.index:
                out.append(payload)
                continue
            base = self._base(i)
            (seen,) = unpack(mem, base)
            if seen < r:
                self._wait(i, r)
            (length,) = unpack(mem, base + area)
            out.append(bytes(mem[base + area + 8 : base + area + 8 + length]))
        return out

    def exchange_large(self, payload: bytes) -> list[bytes]:
        """:meth:`exchange` for payloads of any size: in pieces of ``capacity``, over as
        many rounds as the largest needs (the number of pieces first)."""
        cap = self.capacity
        pieces = [payload[k : k + cap] for k in range(0, len(payload), cap)] or [b""]
        counts = [int(c) for c in self.exchange(str(len(pieces)).encode())]
        out = [bytearray() for _ in range(self.n)]
        for j in range(max(counts)):
            for k, got in enumerate(self.exchange(pieces[j] if j < len(pieces) else b"")):
                out[k] += got
        return [bytes(b) for b in out]

    def _wait(self, i: int, r: int) -> None:
        """Until process ``i`` has handed in round ``r``: spinning for ``SPIN_S`` (it is
        about to, as a rule), then giving the core away between looks (``sched_yield``:
        the machine may be busy with other work, and the process waited for without a
        core), checking now and then that it lives and that no process failed."""
        mem, base, unpack = self._mem, self._base(i), _INT.unpack_from
        clock = time.perf_counter
        start = clock()
        spins = 0
        give = os.sched_yield
        while True:
            (seen,) = unpack(mem, base)
            if seen >= r:
                return
            if unpack(mem, base + 8)[0] == _FAILED:  # after its last round, if any
                raise self._failure(i)
            spins += 1
            if spins % 64 == 0:
                waited = clock() - start
                if waited > self.SPIN_S:
                    give()
                    if waited > _LOOK_S:
                        self._check(i)
                        start = clock() - self.SPIN_S

    def _check(self, i: int) -> None:
        """A long wait for process ``i``: any process that failed (one may wait for
        another that died without a word, and the one that saw it said so), or ``i``
        ended."""
        for k in range(self.n):
            if k != self.index and _INT.unpack_from(self._mem, self._base(k) + 8)[0] == _FAILED:
                raise self._failure(k)
        if not self.alive(i):
            raise LockstepError(f"{self.names[i]} ended")

    def fail(self, message: str, exc: BaseException | None = None) -> None:
        """Tell the others this process failed: they raise ``exc`` (if it pickles, with
        ``message`` as a note) or a :class:`LockstepError` with ``message``, at their next
        round, or at once if they wait for this one."""
        text = message.encode("utf-8", "replace")[: _MESSAGE // 4]
        blob = b""
        if exc is not None:
            try:
                blob = pickle.dumps(exc, protocol=pickle.HIGHEST_PROTOCOL)
            except Exception:  # noqa: BLE001 - an exception that does not pickle: the text
                blob = b""
            if len(blob) > _MESSAGE - 16 - len(text):
                blob = b""
        me = self._base(self.index) + _HEAD
        mem = self._mem
        _INT.pack_into(mem, me, len(text))
        mem[me + 8 : me + 8 + len(text)] = text
        _INT.pack_into(mem, me + 8 + len(text), len(blob))
        mem[me + 16 + len(text) : me + 16 + len(text) + len(blob)] = blob
        _INT.pack_into(mem, self._base(self.index) + 8, _FAILED)  # the rounds it gave stay

    def _failure(self, i: int) -> BaseException:
        base = self._base(i) + _HEAD
        mem = self._mem
        (length,) = _INT.unpack_from(mem, base)
        text = bytes(mem[base + 8 : base + 8 + length]).decode("utf-8", "replace")
        (size,) = _INT.unpack_from(mem, base + 8 + length)
        blob = bytes(mem[base + 16 + length : base + 16 + length + size])
        return _raised(text or f"{self.names[i]} failed", blob)

    def close(self) -> None:
        self._mem.close()
