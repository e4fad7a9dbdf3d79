"""``ddp plan DOMAIN PROBLEM``: plan with an off-the-shelf planner, print the validated plan."""

from __future__ import annotations

import json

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
def plan(
    domain: str | None, problem: str | None, planner: str, timeout_s: float | None, as_json: bool
) -> int:
    """Plan for a PDDL DOMAIN and PROBLEM; every plan is validated before it is printed.

    Prints one action a line, e.g. (go-in-rm roomb doorb). Exit 0 with a plan, 1 when the
    problem is unsolvable, the planner timed out or failed (the status and reason on
    stderr), 2 for malformed PDDL (FILE:LINE:COL: message).
    """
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
    if as_json:
        click.echo(json.dumps(result.to_json()))
    elif result.solved:
        for action in result.actions:
            click.echo(action)
    if not result.solved:
        click.echo(f"ddp plan: {result.status}: {result.message}", err=True)
        return 1
    return 0
