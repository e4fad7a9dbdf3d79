"""``ddp plan DOMAIN PROBLEM``: plan with an off-the-shelf planner, print the validated plan.

Imports only what the call needs: planning files with Fast Downward (the default) never
imports unified-planning (seconds of start-up); other planners and ``--planner list`` do.
"""

from __future__ import annotations

import json
import os
from dataclasses import replace
from pathlib import Path

import click


@click.command(name="plan")
@click.argument("domain", type=click.Path(dir_okay=False), required=False)
@click.argument("problem", type=click.Path(dir_okay=False), required=False)
@click.option(
    "--planner",
    default="fast-downward",
    show_default=True,
    help="A unified-planning engine name; 'list' prints the installed ones.",
)
@click.option("--timeout", "timeout_s", type=float, default=None, help="Give up after S seconds.")
@click.option("--json", "as_json", is_flag=True, help="Print a JSON object instead of the plan.")
@click.option(
    "--timings",
    is_flag=True,
    help="Print where the time went (start-up, read, translate, search, validate) on stderr.",
)
def plan(
    domain: str | None,
    problem: str | None,
    planner: str,
    timeout_s: float | None,
    as_json: bool,
    timings: bool,
) -> int:
    """Plan for a PDDL DOMAIN and PROBLEM; every plan is validated before it is printed.

    Prints one action a line, e.g. (go-in-rm roomb doorb). Exit 0 with a plan, 1 when the
    problem is unsolvable, the planner timed out or failed (the status and reason on
    stderr), 2 for malformed PDDL (FILE:LINE:COL: message). --json adds the plan's cost
    and the timings.
    """
    startup_s = _process_age_s()
    from ddp.planning.planners import UnknownPlanner, list_planners
    from ddp.planning.planners import plan as run_planner

    if planner == "list":
        names = list_planners()
        click.echo(json.dumps({"planners": names}) if as_json else "\n".join(names))
        return 0
    if domain is None or problem is None:
        raise click.UsageError("DOMAIN and PROBLEM are required (or --planner list)")
    if timeout_s is not None and timeout_s <= 0:
        raise click.BadParameter("must be positive", param_hint="--timeout")
    try:
        result = run_planner(domain, problem, planner=planner, timeout_s=timeout_s)
    except UnknownPlanner as exc:
        raise click.BadParameter(
            f"unknown planner {exc.name!r}; available: {', '.join(exc.names)}",
            param_hint="--planner",
        ) from None
    if result.timings is not None:
        result = replace(result, timings=replace(result.timings, startup_s=startup_s))
    if result.note:
        click.echo(f"ddp plan: note: {result.note}", err=True)
    if timings and result.timings is not None:
        parts = [f"{k.removesuffix('_s')} {v:.3f} s" for k, v in result.timings.to_json().items()]
        click.echo(
            f"ddp plan: timings: {', '.join(parts)}; planning {result.seconds:.3f} s", err=True
        )
    if as_json:
        click.echo(json.dumps(result.to_json()))
    elif result.solved:
        for action in result.actions:
            click.echo(action)
    if not result.solved:
        click.echo(f"ddp plan: {result.status}: {result.message}", err=True)
        return 1
    return 0


def _process_age_s() -> float | None:
    """Seconds since this process started (Linux ``/proc``; None elsewhere): the start-up
    of the interpreter and of the ``ddp`` command before planning began."""
    try:
        stat = Path("/proc/self/stat").read_text()
        started_ticks = int(stat.rsplit(")", 1)[1].split()[19])
        uptime_s = float(Path("/proc/uptime").read_text().split()[0])
        return max(uptime_s - started_ticks / os.sysconf("SC_CLK_TCK"), 0.0)
    except (OSError, ValueError, IndexError):
        return None
