"""``ddp shell RUN_DIR``: query a run's belief base, interactively or from a script."""

from __future__ import annotations

import math

import click

from ddp.cli._options import FiniteFloat, robot_option


@click.command(name="shell")
@click.argument("run_dir", type=click.Path(file_okay=False))
@click.option(
    "--rules",
    "rules",
    multiple=True,
    type=click.Path(dir_okay=False),
    help="A domain rules file (.lp) for new assertions; repeatable.",
)
@click.option(
    "--time-limit",
    "time_limit",
    type=FiniteFloat(0.0, 3600.0),
    default=20.0,
    show_default=True,
    help="Seconds clingo may take to ground the rules, and for each solve.",
)
@robot_option
def shell(run_dir: str, rules: tuple[str, ...], time_limit: float, robot: str | None) -> int:
    """Load RUN_DIR's facts.jsonl (and plan.jsonl) and answer queries (--robot: one
    robot's of a run with several).

    On a terminal: line editing, history and completion of predicate and object names.
    Otherwise commands are read from stdin, one a line, answers on stdout; a malformed
    line is reported on stderr as <stdin>:LINE:COL: message, the rest still runs, and
    the exit status is then 2. Type 'help' for the commands. Queries are bounded (a
    query too large to answer is refused) and so is clingo's work on the rules
    (--time-limit).
    """
    from ddp.beliefbase.runlog import load_run
    from ddp.beliefbase.shell import Shell
    from ddp.beliefbase.solver import Limits
    from ddp.cli._live_shell import ShellSession

    run = load_run(run_dir, rules, Limits(ground_s=time_limit, solve_s=time_limit), robot)
    for warning in run.warnings:
        click.echo(f"warning: {warning}", err=True)
    seconds = run.meta.get("seconds")
    end_s = float(seconds) if isinstance(seconds, int | float) and math.isfinite(seconds) else None
    core = Shell(run.belief_base, run.plans, end_s=end_s)
    session = ShellSession(core)
    session.run(paused=False)
    return 2 if core.errors and not session.interactive else 0
