"""``ddp shell RUN_DIR``: query a run's belief base, interactively or from a script."""

from __future__ import annotations

import sys

import click


@click.command(name="shell")
@click.argument("run_dir", type=click.Path(file_okay=False))
@click.option(
    "--rules",
    "rules",
    multiple=True,
    type=click.Path(dir_okay=False),
    help="A domain rules file (.lp) for new assertions; repeatable.",
)
def shell(run_dir: str, rules: tuple[str, ...]) -> int:
    """Load RUN_DIR's facts.jsonl (and plan.jsonl) and answer queries.

    On a terminal: line editing, history and completion of predicate and object names.
    Otherwise commands are read from stdin, one a line, answers on stdout; a malformed
    line is reported on stderr as <stdin>:LINE:COL: message, the rest still runs, and
    the exit status is then 2. Type 'help' for the commands.
    """
    from ddp.beliefbase.runlog import load_run
    from ddp.beliefbase.shell import Shell

    run = load_run(run_dir, rules)
    core = Shell(run.belief_base, run.plans)
    if sys.stdin.isatty() and sys.stdout.isatty():
        return _interactive(core)
    for number, line in enumerate(sys.stdin, start=1):
        answer = core.execute(line)
        if core.last_error is not None:
            click.echo(
                f"<stdin>:{number}:{core.last_error.col}: {_message(core.last_error)}", err=True
            )
        elif answer:
            click.echo(answer)
        if core.done:
            break
    return 2 if core.errors else 0


def _message(error: Exception) -> str:
    text = str(error)
    return text.split(": ", 1)[1] if text.startswith("col ") else text


def _interactive(core) -> int:
    from prompt_toolkit import PromptSession
    from prompt_toolkit.completion import WordCompleter
    from prompt_toolkit.history import InMemoryHistory

    session = PromptSession(history=InMemoryHistory())
    click.echo(f"belief base at {core.time_s:g} s; 'help' for the commands, 'quit' to leave")
    while not core.done:
        completer = WordCompleter(core.words(), sentence=False, match_middle=False)
        try:
            line = session.prompt(f"[{core.time_s:g} s] ", completer=completer)
        except (EOFError, KeyboardInterrupt):
            break
        answer = core.execute(line)
        if answer:
            click.echo(answer)
    return 0
