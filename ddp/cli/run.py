"""``ddp run SCENARIO``: run a scenario headless in the simulator (closed loop)."""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Any

import click

from ddp.cli._live_shell import PauseHook, ShellSession, shell_core
from ddp.cli._options import NON_NEGATIVE, POSITIVE, SEED

# The examples shipped with the source tree; `ddp run` alone runs the mail-delivery mission,
# and `ddp run NAME` any example by its folder name.
EXAMPLES_DIR = Path(__file__).resolve().parents[2] / "examples"
DEFAULT_SCENARIO = "mail_delivery"


def resolve_scenario(scenario: Path | None) -> Path:
    """A scenario folder or file as given, else a shipped example of that name."""
    from ddp.errors import InputError

    if scenario is None:
        scenario = Path(DEFAULT_SCENARIO)
    if scenario.exists():
        return scenario
    example = EXAMPLES_DIR / scenario
    if len(scenario.parts) == 1 and example.is_dir():
        return example
    known = sorted(p.parent.name for p in EXAMPLES_DIR.glob("*/scenario.toml"))
    hint = f"; shipped examples: {', '.join(known)}" if known else ""
    raise InputError(
        scenario, f"no such scenario: a folder with scenario.toml, or a scenario .toml file{hint}"
    )


def _out_dir(value: str | None) -> Path | None:
    if value is not None and not value.strip():
        raise click.BadParameter("empty path; name a directory, or leave out --out")
    return Path(value) if value is not None else None


@click.command(name="run")
@click.argument("scenario", type=click.Path(path_type=Path), required=False)
@click.option(
    "--seconds", type=POSITIVE, default=None, help="Simulated seconds (default: the scenario's)."
)
@click.option(
    "--seed", type=SEED, default=None, help="Random seed, 0 to 2^32-1 (default: the scenario's)."
)
@click.option(
    "--arena",
    type=click.Path(path_type=Path, dir_okay=False),
    default=None,
    help="Run on this arena (floor plan) instead of the scenario's.",
)
@click.option(
    "--start", default=None, metavar="NAME", help="Start pose of the arena (a [[starts]] name)."
)
@click.option(
    "--deliver",
    "deliveries",
    multiple=True,
    metavar="LETTER=ROOM",
    help="An errand for the scenario's domain (repeatable; the office: a letter and its "
    "room, or LETTER=FROM->ROOM to pick it up first); replaces the scenario's errands.",
)
@click.option(
    "--out",
    type=click.Path(),  # a str: click would turn '' into '.'
    callback=lambda ctx, param, value: _out_dir(value),
    default=None,
    help="Run directory: new or empty (default: a new runs/<scenario>-seed<N>[-K]/).",
)
@click.option(
    "--overwrite",
    is_flag=True,
    help="Replace the run in --out (emptied only after the input was validated).",
)
@click.option("--no-plots", is_flag=True, help="Skip the activation and trajectory pictures.")
@click.option("--gif", is_flag=True, help="Also write an animated trajectory.gif.")
@click.option(
    "--json", "as_json", is_flag=True, help="Events as JSON lines on stdout, run.json last."
)
@click.option("--quiet", is_flag=True, help="No progress bar, no event lines.")
@click.option(
    "--fault",
    "faults",
    multiple=True,
    metavar="NAME[=VALUE]",
    help="Switch on one of the domain's faults (repeatable; the office: door_closed[=DOOR], "
    "door_blocked[=DOOR], odometry_drift[=FACTOR], new_goal=ATOM@SECONDS, "
    "assert_fact=ATOM@SECONDS).",
)
@click.option(
    "--no-deliberation", is_flag=True, help="Unplug the deliberative part: behaviors only."
)
@click.option(
    "--shell", "open_shell", is_flag=True, help="Open the belief-base shell when the run ends."
)
@click.option(
    "--shell-at",
    "shell_at",
    multiple=True,
    type=NON_NEGATIVE,
    metavar="SECONDS",
    help="Pause at this simulated time with the shell on the live belief base; repeatable.",
)
def run(
    scenario: Path | None,
    seconds: float | None,
    seed: int | None,
    arena: Path | None,
    start: str | None,
    deliveries: tuple[str, ...],
    out: Path | None,
    overwrite: bool,
    no_plots: bool,
    gif: bool,
    as_json: bool,
    quiet: bool,
    faults: tuple[str, ...],
    no_deliberation: bool,
    open_shell: bool,
    shell_at: tuple[float, ...],
) -> int:
    """Run SCENARIO (a folder with scenario.toml) and write its run directory.

    SCENARIO may also name a shipped example (example1, mail_delivery); without it the
    mail-delivery mission runs.

    The run directory is its own: without --out a new runs/<scenario>-seed<N>/ (then
    -2, -3, … when taken); an --out that holds a run is refused unless --overwrite, and
    one that another run is writing to is refused always. Nothing is written before the
    input is valid. Writes activations.parquet, truth.parquet, facts.jsonl, run.json and (unless
    --no-plots) activations.png and trajectory.png, and plan.jsonl for a scenario with
    [deliberation]; with several robots ([[robots]]) each robot's files carry its name
    (activations-r1.parquet, facts-r1.jsonl, ...) and trajectory.png shows them all.
    Events (plans, operators, recognitions, belief changes) are printed to stdout as
    they happen, one line each (JSON lines with --json, run.json last; --quiet: none).
    With [deliberation] the exit status is 0 when the mission's goal was reached, 1 when
    not. --shell opens the belief-base shell on the final in-memory state (also after
    Ctrl-C); --shell-at T pauses the run at simulated time T with the shell on the live
    state ('continue' resumes, 'stop' ends the run).
    """
    from rich.console import Console

    from ddp.cli._events import describe_event
    from ddp.scenario import prepare
    from ddp.scenario.config import MAX_SECONDS

    if seconds is not None and seconds > MAX_SECONDS:
        raise click.BadParameter(
            f"{seconds:g}: must be at most {MAX_SECONDS:g}", param_hint="'--seconds'"
        )
    console = Console(stderr=True)

    def on_event(event: dict) -> None:
        if quiet:
            return
        if as_json:
            click.echo(json.dumps(event))
        else:
            robot = event.get("robot")  # one robot of a team: its name first
            click.echo(f"{robot:<4}{describe_event(event)}" if robot else describe_event(event))

    from ddp.scenario import load_scenario

    loaded = load_scenario(resolve_scenario(scenario))
    if loaded.robots and (open_shell or shell_at):
        raise click.UsageError(
            "--shell and --shell-at take one robot: after the run, "
            f"ddp shell RUN_DIR --robot {loaded.robots[0].name}"
        )
    if loaded.robots and gif:
        raise click.UsageError("--gif draws one robot: a run with several has trajectory.png")
    parts = prepare(
        loaded,
        seed=seed,
        out=out,
        arena=arena,
        start=start,
        fault_texts=faults,
        errands=deliveries,
        unplug_deliberation=no_deliberation,
        overwrite=overwrite,
        on_event=on_event,
    )
    try:
        return _run(parts, seconds, no_plots, gif, as_json, quiet, open_shell, shell_at, console)
    finally:
        parts.release()


def _run(
    parts: Any,
    seconds: float | None,
    no_plots: bool,
    gif: bool,
    as_json: bool,
    quiet: bool,
    open_shell: bool,
    shell_at: tuple[float, ...],
    console: Any,
) -> int:
    """The prepared run, its pictures and its summary; the exit status."""
    from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

    from ddp.runtime.loop import RunStatus
    from ddp.scenario.results import succeeded

    sc, run_dir = parts.scenario, parts.run_dir
    secs = sc.seconds if seconds is None else seconds
    dt_s = parts.world.dt_s
    sessions: list[ShellSession] = []

    def session() -> ShellSession:
        if not sessions:
            sessions.append(ShellSession(shell_core(parts, run_dir)))
        return sessions[0]

    if shell_at:
        parts.loop.add_hook(PauseHook(shell_at, session))
    for warning in parts.warnings:
        console.print(f"[yellow]warning:[/yellow] {warning}")
    show = not quiet and sys.stderr.isatty()
    if show:
        with Progress(
            TextColumn(f"{sc.name} seed {parts.seed}"),
            BarColumn(),
            TextColumn("{task.fields[sim]:.1f} s sim"),
            TimeRemainingColumn(),
            console=console,
            transient=True,
        ) as bar:
            task = bar.add_task("run", total=parts.ticks(secs), sim=0.0)
            result, meta = parts.run(
                secs, progress=lambda k, n: bar.update(task, completed=k, sim=k * dt_s)
            )
    else:
        result, meta = parts.run(secs)
    if not no_plots:
        from ddp.scenario.pictures import write_pictures

        write_pictures(parts, gif=gif)
    if as_json:
        click.echo(json.dumps(meta))
    elif not quiet:
        s = meta["summary"]
        team = "robots" in s
        if team:
            console.print(
                f"{result.status}: {result.time_s:.1f} s simulated, robot-robot contacts "
                f"{s['robot_contacts']}"
            )
        for name, one in s["robots"].items() if team else [("", s)]:
            lead = f"{name}: " if team else f"{result.status}: {result.time_s:.1f} s simulated, "
            console.print(
                f"{lead}final region {one['final_region']}, recognized: "
                f"{', '.join(one['recognized']) or 'nothing'}"
            )
            goal = one.get("goal_status")
            if goal is not None:
                console.print(
                    f"{name + ': ' if team else ''}goal {', '.join(one.get('goal', []))}: "
                    f"{goal} ({one.get('goal_reason', '')})"
                )
        console.print(f"run directory: {run_dir}")
    if open_shell:
        session().run(paused=False)
    if result.status == RunStatus.INTERRUPTED:
        return 130
    return 0 if succeeded(meta["summary"]) else 1
