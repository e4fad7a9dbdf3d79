"""Fast Downward on PDDL files, without unified-planning: ``ddp plan``'s default path.

What FD's own driver does, minus its two interpreter start-ups: the translator
(``fd_translate``) runs in a forked child of this process (so a deadline can stop it and
its memory is returned), writing ``output.sas`` into a fresh temporary directory; then
the ``downward`` search binary reads it, as a subprocess killed at the deadline. Exit
codes are FD's (``driver/returncodes.py``). The files go to FD as they are: no reading
and writing back by another library, so whatever FD reads, this plans for.
"""

from __future__ import annotations

import os
import select
import signal
import subprocess
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

from ddp.planning import fd_translate
from ddp.planning.fd_translate import TRANSLATE_CRITICAL_ERROR, _aliases, translate
from ddp.planning.result import PlanStatus

SEARCH_BINARY = fd_translate.SEARCH_BINARY
SEARCHES = {
    "fast-downward": ("alias", "lama-first"),
    "fast-downward-inprocess": ("alias", "lama-first"),
    "fast-downward-opt": ("search", "astar(lmcut())"),
}
"""The planner names this path runs: FD's configurations as up-fast-downward sets them."""

_SOLVED = {0, 1, 2, 3}
_UNSOLVABLE = {10, 11, 12, 13}
_OUT_OF_TIME = {21, 23, 24}
_OUT_OF_MEMORY = {20, 22}


@dataclass(frozen=True)
class FDRun:
    """What one run of Fast Downward gave: a status, the plan's actions (PDDL syntax, as FD
    writes them), a message when there is no plan, and the seconds of each stage."""

    status: PlanStatus
    actions: list[str]
    message: str
    translate_s: float
    search_s: float


def search_arguments(planner: str) -> list[str]:
    kind, value = SEARCHES[planner]
    if kind == "alias":
        return [arg.replace("\n", " ") for arg in _aliases()[value]]
    return ["--search", value]


def run_fast_downward(
    domain: str | Path,
    problem: str | Path,
    planner: str = "fast-downward",
    timeout_s: float | None = None,
) -> FDRun:
    """Translate and search; "no plan" of any kind is a status, never an exception."""
    deadline = None if timeout_s is None else time.monotonic() + timeout_s
    import fast_downward.translate.main  # noqa: F401 - imported once here, not in each child

    with tempfile.TemporaryDirectory(prefix="ddp-fd-") as tmp:
        sas = os.path.join(tmp, "output.sas")
        start = time.perf_counter()
        code, message = _translate_in_child(str(domain), str(problem), sas, deadline)
        translated = time.perf_counter()
        translate_s = translated - start
        if code is None:
            return FDRun(
                PlanStatus.TIMEOUT,
                [],
                f"timed out after {timeout_s:g} s (translating)",
                translate_s,
                0.0,
            )
        if code != 0:
            return FDRun(*_failure(code, f"translator: {message}"), translate_s, 0.0)
        plan_file = os.path.join(tmp, "sas_plan")
        log = os.path.join(tmp, "search.log")
        remaining = None if deadline is None else max(deadline - time.monotonic(), 0.01)
        with open(sas, "rb") as task, open(log, "wb") as out:
            try:
                code = subprocess.run(
                    [
                        str(SEARCH_BINARY),
                        "--internal-plan-file",
                        plan_file,
                        *search_arguments(planner),
                    ],
                    stdin=task,
                    stdout=out,
                    stderr=subprocess.STDOUT,
                    timeout=remaining,
                    check=False,
                ).returncode
            except OSError as exc:  # the binary is missing or cannot be executed
                why = f"cannot run the search ({SEARCH_BINARY}): {exc.strerror or exc}"
                return FDRun(PlanStatus.ERROR, [], why, translate_s, 0.0)
            except subprocess.TimeoutExpired:
                search_s = time.perf_counter() - translated
                return FDRun(
                    PlanStatus.TIMEOUT,
                    [],
                    f"timed out after {timeout_s:g} s (searching)",
                    translate_s,
                    search_s,
                )
        search_s = time.perf_counter() - translated
        if code in _SOLVED and os.path.exists(plan_file):
            return FDRun(PlanStatus.SOLVED, read_plan_file(plan_file), "", translate_s, search_s)
        tail = Path(log).read_text(encoding="utf-8", errors="replace").strip().splitlines()[-3:]
        return FDRun(*_failure(code, f"search: {' '.join(tail)}"), translate_s, search_s)


def read_plan_file(path: str | Path) -> list[str]:
    """The actions of a plan file FD wrote (``(name arg ...)`` lines; ``;`` comments skipped)."""
    lines = Path(path).read_text(encoding="utf-8").splitlines()
    words = [
        line.strip().strip("()").split() for line in lines if not line.lstrip().startswith(";")
    ]
    return ["(" + " ".join(w) + ")" for w in words if w]


def _failure(code: int, detail: str) -> tuple[PlanStatus, list[str], str]:
    if code in _UNSOLVABLE:
        return PlanStatus.UNSOLVABLE, [], "the planner found no plan (unsolvable)"
    if code in _OUT_OF_TIME:
        return PlanStatus.TIMEOUT, [], "the planner ran out of time"
    if code in _OUT_OF_MEMORY:
        return PlanStatus.ERROR, [], f"the planner ran out of memory (exit {code})"
    if code < 0:
        return PlanStatus.ERROR, [], f"the planner was killed by signal {-code}"
    return PlanStatus.ERROR, [], f"planner failed (exit {code}): {detail}"[:400]


def _translate_in_child(
    domain: str, problem: str, sas: str, deadline: float | None
) -> tuple[int | None, str]:
    """(exit code, message) of the translator run in a forked child; code None when the
    deadline passed first (the child is killed)."""
    read_end, write_end = os.pipe()
    pid = os.fork()
    if pid == 0:  # the child: translate, report, exit without running the parent's cleanup
        code = TRANSLATE_CRITICAL_ERROR
        try:
            os.close(read_end)
            devnull = os.open(os.devnull, os.O_WRONLY)
            os.dup2(devnull, 1)  # the translator prints its progress
            os.dup2(devnull, 2)
            code, message = translate(domain, problem, sas)
            os.write(write_end, message.encode("utf-8", "replace")[:4000])
        finally:
            os._exit(code)
    os.close(write_end)
    try:
        chunks = []
        while True:
            wait = None if deadline is None else deadline - time.monotonic()
            if wait is not None and wait <= 0:
                os.kill(pid, signal.SIGKILL)
                os.waitpid(pid, 0)
                return None, ""
            ready, _, _ = select.select([read_end], [], [], wait)
            if not ready:
                continue
            chunk = os.read(read_end, 4096)
            if not chunk:
                break
            chunks.append(chunk)
        _, status = os.waitpid(pid, 0)
    finally:
        os.close(read_end)
    message = b"".join(chunks).decode("utf-8", "replace")
    if os.WIFSIGNALED(status):
        return TRANSLATE_CRITICAL_ERROR, f"killed by signal {os.WTERMSIG(status)}"
    return os.WEXITSTATUS(status), message
