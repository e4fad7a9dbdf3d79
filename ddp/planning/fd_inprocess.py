"""Fast Downward with its translator run in this process: the fast replanning engine.

unified-planning's ``fast-downward`` engine runs FD's driver script, which starts a
Python translator and then the search binary: two interpreter start-ups per call, most
of a replanning step's time. This engine is the same planner (same translator package,
same ``downward`` binary, same lama-first configuration, same unified-planning plumbing
for files, timeouts and results) with the translation done in-process. It registers with
unified-planning's factory as ``fast-downward-inprocess``.
"""

from __future__ import annotations

import ast
import contextlib
import importlib.util
import io
import shlex
from functools import lru_cache
from pathlib import Path

from up_fast_downward.fast_downward import FastDownwardPDDLPlanner

NAME = "fast-downward-inprocess"
_DOWNWARD = Path(importlib.util.find_spec("up_fast_downward").origin).parent / "downward"


@lru_cache(maxsize=1)
def _aliases() -> dict[str, list[str]]:
    """FD's own search aliases, read from the bundled ``driver/aliases.py`` (literal lists
    assigned as ``ALIASES["name"] = [...]``; the module itself needs the driver package)."""
    tree = ast.parse((_DOWNWARD / "driver" / "aliases.py").read_text(encoding="utf-8"))
    aliases = {}
    for node in tree.body:
        if isinstance(node, ast.Assign) and isinstance(node.targets[0], ast.Subscript):
            target = node.targets[0]
            if getattr(target.value, "id", None) == "ALIASES":
                with contextlib.suppress(ValueError):
                    aliases[ast.literal_eval(target.slice)] = ast.literal_eval(node.value)
    return aliases


def translate(domain: str, problem: str, sas_file: str) -> None:
    """FD's translator (the ``fast_downward.translate`` package) on two PDDL files."""
    from fast_downward.translate import main as translator
    from fast_downward.translate.options import set_options

    set_options([domain, problem, "--sas-file", sas_file])
    with contextlib.redirect_stdout(io.StringIO()):
        translator.main()


class InProcessFastDownward(FastDownwardPDDLPlanner):
    """lama-first, translator in-process, search as a subprocess."""

    def __init__(self, alias: str = "lama-first", **kwargs) -> None:
        super().__init__(fast_downward_alias=alias, **kwargs)
        self._alias = alias

    @property
    def name(self) -> str:
        return NAME

    def _get_cmd(self, domain_filename: str, problem_filename: str, plan_filename: str):
        sas = str(Path(plan_filename).parent / "output.sas")
        try:
            translate(domain_filename, problem_filename, sas)
        except (Exception, SystemExit) as exc:  # reported as the planner's failure
            message = f"translator failed: {type(exc).__name__}: {exc}"
            return ["/bin/sh", "-c", f"echo {shlex.quote(message)} >&2; exit 1"]
        binary = _DOWNWARD / "builds" / "release" / "bin" / "downward"
        search = [arg.replace("\n", " ") for arg in _aliases()[self._alias]]
        # the search binary reads its task from stdin; exec keeps the timeout's kill on it
        return [
            "/bin/sh",
            "-c",
            f'exec "$0" "$@" < {shlex.quote(sas)}',
            str(binary),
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
