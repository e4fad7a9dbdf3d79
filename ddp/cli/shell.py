"""``ddp shell RUN_DIR``: query a run's belief base, interactively or from a script."""

from __future__ import annotations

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
    from ddp.cli._live_shell import ShellSession

    run = load_run(run_dir, rules)
    for warning in run.warnings:
        click.echo(f"warning: {warning}", err=True)
    core = Shell(run.belief_base, run.plans)
    session = ShellSession(core)
    session.run(paused=False)
    return 2 if core.errors and not session.interactive else 0
