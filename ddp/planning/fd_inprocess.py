"""Fast Downward with its translator run in this process: the fast replanning engine.

unified-planning's ``fast-downward`` engine runs FD's driver script, which starts a
Python translator and then the search binary: two interpreter start-ups per call, most
of a replanning step's time. This engine is the same planner (same translator package,
same ``downward`` binary, same lama-first configuration, same unified-planning plumbing
for files, timeouts and results) with the translation done in-process
(``fd_translate``). It registers with unified-planning's factory as
``fast-downward-inprocess``; ``ddp.planning`` runs ``fast-downward`` with it.

A failed translation becomes a search command that prints the message and exits with the
driver's exit code, so unified-planning reports the failure like the driver's
(``INTERNAL_ERROR``, ``MEMOUT``), not as "no plan".

The plan file (one ``(action args)`` line per step, ``;`` comments) is read back as
unified-planning's reader reads a sequential plan, without building the reader: its PDDL
grammar costs about 10 ms a call, a fifth of a replanning step.
"""

from __future__ import annotations

import re
import shlex
from collections.abc import Callable
from pathlib import Path
from typing import Any

from up_fast_downward.fast_downward import FastDownwardPDDLPlanner

from ddp.planning.fd_translate import (  # noqa: F401 - the translator's names, re-exported
    _DOWNWARD,
    SEARCH_BINARY,
    TRANSLATE_CRITICAL_ERROR,
    TRANSLATE_INPUT_ERROR,
    TRANSLATE_OUT_OF_MEMORY,
    _aliases,
    _exit_code,
    translate,
)

NAME = "fast-downward-inprocess"
_STEP = re.compile(r"^\s*\(\s*([\w?-]+)((\s+[\w?-]+)*)\s*\)\s*$")  # unified-planning's
_SKIP = re.compile(r"^\s*(;.*)?$")


class InProcessFastDownward(FastDownwardPDDLPlanner):
    """lama-first, translator in-process, search as a subprocess."""

    def __init__(self, alias: str = "lama-first", **kwargs) -> None:
        super().__init__(fast_downward_alias=alias, **kwargs)
        self._alias = alias

    @property
    def name(self) -> str:
        return NAME

    def _plan_from_str(
        self, problem: Any, plan_str: str, get_item_named: Callable[[str], Any]
    ) -> Any:
        """The sequential plan of FD's plan file; anything else (a line that is not a
        step, a name that is not the problem's) goes to unified-planning's reader, which
        raises its own error."""
        from unified_planning.model import Action, Object
        from unified_planning.plans import ActionInstance, SequentialPlan

        steps = []
        for line in plan_str.splitlines():
            if _SKIP.match(line):
                continue
            step = _STEP.match(line.lower())
            action = get_item_named(step.group(1)) if step else None
            args = [get_item_named(a) for a in step.group(2).split()] if step else []
            if not isinstance(action, Action) or not all(isinstance(a, Object) for a in args):
                return super()._plan_from_str(problem, plan_str, get_item_named)
            objects = problem.environment.expression_manager.ObjectExp
            steps.append(ActionInstance(action, tuple(objects(a) for a in args)))
        return SequentialPlan(steps)

    def _get_cmd(self, domain_filename: str, problem_filename: str, plan_filename: str):
        sas = str(Path(plan_filename).parent / "output.sas")
        code, message = translate(domain_filename, problem_filename, sas)
        if code != 0:  # the search command reports the translator's failure
            message = f"translator failed: {message}"
            return ["/bin/sh", "-c", f"echo {shlex.quote(message)} >&2; exit {code}"]
        search = [arg.replace("\n", " ") for arg in _aliases()[self._alias]]
        # the search binary reads its task from stdin; exec keeps the timeout's kill on it
        return [
            "/bin/sh",
            "-c",
            f'exec "$0" "$@" < {shlex.quote(sas)}',
            str(SEARCH_BINARY),
            "--internal-plan-file",
            plan_filename,
            *search,
        ]


def register() -> None:
    """Make ``fast-downward-inprocess`` an engine name unified-planning knows."""
    from unified_planning.shortcuts import get_environment

    factory = get_environment().factory
    if NAME not in factory.engines:
        factory.add_engine(NAME, __name__, "InProcessFastDownward")
