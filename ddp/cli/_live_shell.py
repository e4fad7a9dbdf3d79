"""The belief-base shell inside ``ddp run``: paused at chosen simulated times, and at the end.

While a paused shell is open simulation time stands still; ``continue`` (or the end of
input, Ctrl-D) resumes the run, ``stop`` ends it there; Ctrl-C clears the line. Commands come from the terminal (line
editing, history, completion) or, when stdin is not a terminal, one a line from stdin, so
a live session is scriptable: ``printf '?- CloseTo(X).\\ncontinue\\n' | ddp run … --shell-at 20``.
"""

from __future__ import annotations

import sys
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import click

CONTINUE, STOP = "continue", "stop"


class ShellSession:
    """Reads shell lines from the terminal or stdin across several pauses of one run."""

    def __init__(self, core: Any, prompt: Any = None) -> None:
        """``prompt``: a prompt_toolkit ``PromptSession`` to read from (a terminal's by
        default when stdin and stdout are terminals; tests pass one on a pipe)."""
        self.core = core
        self.line_number = 0  # stdin lines read so far, for <stdin>:LINE:COL errors
        self.interactive = prompt is not None or (sys.stdin.isatty() and sys.stdout.isatty())
        self._prompt: Any = prompt

    def run(self, paused: bool) -> str:
        """Answer lines until ``continue`` / ``stop`` (when paused), ``quit`` or end of input."""
        core = self.core
        core.done = False
        if self.interactive:
            hint = "'continue' resumes, 'stop' ends the run" if paused else "'quit' to leave"
            click.echo(f"belief base at {core.time_s:g} s; 'help' for the commands, {hint}")
        while not core.done:
            line = self._read()
            if line is None:
                return CONTINUE
            word = line.strip().lower()
            if paused and word in (CONTINUE, STOP):
                return word
            answer = core.execute(line)
            if core.last_error is not None and not self.interactive:
                col = core.last_error.col
                message = str(core.last_error).removeprefix(f"col {col}: ")
                click.echo(f"<stdin>:{self.line_number}:{col}: {message}", err=True)
            elif answer:
                click.echo(answer)
        return CONTINUE

    def _read(self) -> str | None:
        if not self.interactive:
            line = sys.stdin.readline()
            if not line:
                return None
            self.line_number += 1
            return line
        from prompt_toolkit import PromptSession
        from prompt_toolkit.completion import WordCompleter

        if self._prompt is None:
            self._prompt = PromptSession()
        words = [*self.core.words(), CONTINUE, STOP]
        try:
            return self._prompt.prompt(
                f"[{self.core.time_s:g} s] ", completer=WordCompleter(words, sentence=False)
            )
        except KeyboardInterrupt:  # Ctrl-C clears the line, as in a terminal's shell
            return ""
        except EOFError:  # Ctrl-D leaves
            return None


class PauseHook:
    """A loop hook that opens the shell on the live belief base at given simulated times."""

    def __init__(self, times_s: Sequence[float], session: Callable[[], ShellSession]) -> None:
        self.times_s = sorted(times_s)
        self.session = session

    def on_tick(self, tick: int, time_s: float, state: Any) -> None:
        if not self.times_s or time_s + 1e-9 < self.times_s[0]:
            return
        while self.times_s and self.times_s[0] <= time_s + 1e-9:
            self.times_s.pop(0)
        if self.session().run(paused=True) == STOP:
            state.request_stop(f"stopped from the shell at {time_s:g} s")


def shell_core(parts: Any, run_dir: Path) -> Any:
    """A shell on the run's in-memory belief base, or one rebuilt from its facts.jsonl."""
    from ddp.beliefbase.shell import Shell

    delib = parts.deliberation
    if delib is not None:
        state = parts.loop.state
        return Shell(
            delib.belief_base, delib, clock=lambda: state.time_s, on_change=delib.beliefs_changed
        )
    from ddp.beliefbase.runlog import load_run

    run = load_run(run_dir)
    return Shell(run.belief_base, run.plans)
