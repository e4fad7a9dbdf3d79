"""Engines map one function over items in parallel and stream the results back as they
finish: :class:`PoolEngine` (a local process pool, the default) and :class:`RayEngine`
(a local Ray, or a Ray cluster). Neither schedules anything of its own beyond handing
items to workers.

A result is :class:`Done` (the function's return value) or :class:`Lost` (the worker
died on every attempt, or the function raised): an item is never silently dropped. A
worker that dies takes its item to one retry (``retries``). Ray does that itself
(``max_retries`` on the task); the pool, which cannot tell which of its workers died
with which item, retries every item that was in flight when it broke, one at a time, so
that an item that kills its worker again is named and the others complete.
"""

from __future__ import annotations

import multiprocessing
import re
from collections import deque
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass
from typing import Any, Protocol

from ddp.errors import InputError


@dataclass(frozen=True)
class Done:
    """Item ``index`` finished: the function's return value."""

    index: int
    value: Any


@dataclass(frozen=True)
class Lost:
    """Item ``index`` did not finish: why, and after how many attempts."""

    index: int
    reason: str
    attempts: int


Result = Done | Lost


class Engine(Protocol):
    """Maps ``fn`` over ``items``; yields each item's result once, as it finishes."""

    name: str

    def map(self, fn: Callable[[Any], Any], items: Sequence[Any]) -> Iterator[Result]: ...


def _first_line(exc: BaseException) -> str:
    text = str(exc).strip().splitlines()
    return f"{type(exc).__name__}: {text[0]}" if text else type(exc).__name__


@dataclass
class SerialEngine:
    """In this process, one item after the other (no worker to lose)."""

    name: str = "serial"

    def map(self, fn: Callable[[Any], Any], items: Sequence[Any]) -> Iterator[Result]:
        for i, item in enumerate(items):
            try:
                yield Done(i, fn(item))
            except Exception as exc:
                yield Lost(i, _first_line(exc), 1)


@dataclass
class PoolEngine:
    """A pool of ``workers`` processes (``spawn``: each imports DD&P once, then runs item
    after item). At most ``workers`` items are in flight, so the ones a broken pool took
    down are known."""

    workers: int = 2
    retries: int = 1
    initializer: Callable[[], None] | None = None
    name: str = "pool"

    def _pool(self, workers: int) -> ProcessPoolExecutor:
        return ProcessPoolExecutor(
            workers, mp_context=multiprocessing.get_context("spawn"), initializer=self.initializer
        )

    def map(self, fn: Callable[[Any], Any], items: Sequence[Any]) -> Iterator[Result]:
        todo = deque(range(len(items)))
        suspects: deque[int] = deque()  # in flight when the pool broke: retried alone
        attempts = [0] * len(items)
        pool = self._pool(min(self.workers, max(len(items), 1)))
        running: dict[Future, int] = {}

        def submit(queue: deque[int]) -> bool:
            """The next item of ``queue`` to the pool; False if the pool is broken."""
            i = queue.popleft()
            try:
                future = pool.submit(fn, items[i])
            except BrokenProcessPool:
                queue.appendleft(i)  # it never ran
                return False
            attempts[i] += 1
            running[future] = i
            return True

        try:
            while todo or suspects or running:
                broken = False
                if suspects:  # one at a time, nothing beside it
                    if not running:
                        broken = not submit(suspects)
                else:
                    while not broken and todo and len(running) < self.workers:
                        broken = not submit(todo)
                if not broken:
                    done, _ = wait(running, return_when=FIRST_COMPLETED)
                    for future in done:
                        i = running.pop(future)
                        exc = future.exception()
                        if exc is None:
                            yield Done(i, future.result())
                        elif isinstance(exc, BrokenProcessPool):
                            broken = True
                            yield from self._charge(i, attempts, suspects)
                        else:
                            yield Lost(i, _first_line(exc), attempts[i])
                if broken:  # every other item in flight went down with it
                    for future, i in list(running.items()):
                        if future.done() and future.exception() is None:
                            yield Done(i, future.result())
                        else:
                            yield from self._charge(i, attempts, suspects)
                    running.clear()
                    pool.shutdown(wait=True, cancel_futures=True)
                    pool = self._pool(min(self.workers, max(len(todo) + len(suspects), 1)))
        finally:
            pool.shutdown(wait=False, cancel_futures=True)

    def _charge(self, i: int, attempts: list[int], suspects: deque[int]) -> Iterator[Result]:
        if attempts[i] > self.retries:
            yield Lost(i, f"its worker process died (attempt {attempts[i]})", attempts[i])
        else:
            suspects.append(i)


_ADDRESS = re.compile(r"(auto|(ray://)?[A-Za-z0-9.\-\[\]:]+:\d{1,5})")


def check_address(address: str) -> str:
    """``auto``, ``HOST:PORT`` or ``ray://HOST:PORT`` (a Ray cluster's address).

    >>> check_address("10.0.0.5:6379"), check_address("ray://head:10001")
    ('10.0.0.5:6379', 'ray://head:10001')
    """
    if not _ADDRESS.fullmatch(address):
        raise InputError(
            "--ray",
            f"'{address}': not a Ray address (auto, HOST:PORT or ray://HOST:PORT); "
            "put --ray after SCENARIO, or write --ray=ADDRESS",
        )
    return address


@dataclass
class RayEngine:
    """Ray: a local Ray with ``num_cpus=workers`` (started here and shut down after), or
    the cluster at ``address``; one task per item (``max_retries=retries``), results as
    they finish (``ray.wait``). A Ray already initialized in this process is used as it
    is. Every node needs DD&P installed, and the items' paths must mean the same there
    (a shared file system for run directories)."""

    workers: int = 2
    address: str | None = None
    retries: int = 1
    temp_dir: str | None = None
    name: str = "ray"

    def start(self) -> bool:
        """Initialize Ray unless it is; whether this call started it."""
        import ray

        if ray.is_initialized():
            return False
        options: dict[str, Any] = {
            "include_dashboard": False,
            "log_to_driver": False,
            "configure_logging": False,
        }
        if self.address is None:
            options["num_cpus"] = self.workers
            if self.temp_dir is not None:
                options["_temp_dir"] = self.temp_dir
        else:
            options["address"] = self.address
        try:
            ray.init(**options)
        except (ConnectionError, ValueError, RuntimeError) as exc:
            raise InputError("--ray", f"cannot start or join Ray: {_first_line(exc)}") from None
        return True

    def map(self, fn: Callable[[Any], Any], items: Sequence[Any]) -> Iterator[Result]:
        import ray

        started = self.start()
        try:
            task = ray.remote(num_cpus=1, max_retries=self.retries, retry_exceptions=False)(fn)
            refs = {task.remote(item): i for i, item in enumerate(items)}
            pending = list(refs)
            while pending:
                done, pending = ray.wait(pending, num_returns=1)
                for ref in done:
                    i = refs[ref]
                    try:
                        yield Done(i, ray.get(ref))
                    except ray.exceptions.RayTaskError as exc:  # the function raised
                        yield Lost(i, _first_line(exc.cause or exc), 1)
                    except ray.exceptions.RayError as exc:  # its worker or node died
                        yield Lost(
                            i,
                            f"its Ray worker died on every attempt ({_first_line(exc)})",
                            self.retries + 1,
                        )
        finally:
            if started:
                ray.shutdown()
