"""``ddp run SCENARIO``: run a scenario headless in the simulator (closed loop)."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import click

from ddp.cli._live_shell import PauseHook, ShellSession, shell_core


def _plot_activations(frame, path: Path, title: str, recognition=None, plan=()) -> None:  # noqa: ANN001
    """Fig. 3-style plot: the recognizer's (with occurrences and thresholds) if available,
    with the executor's operators as bands when the run had a plan."""
    import matplotlib.pyplot as plt

    from ddp.recognizer.plot import plot_activations

    occurrences = recognition.occurrences if recognition is not None else ()
    chronicles = recognition.chronicles if recognition is not None else None
    fig = plot_activations(frame, occurrences, path=path, chronicles=chronicles, title=title)
    if plan:
        from ddp.runtime.plan_plot import operator_spans, shade_operators

        shade_operators(fig, operator_spans(plan, float(frame["time"][-1])))
        fig.savefig(path)
    plt.close(fig)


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


@click.command(name="run")
@click.argument("scenario", type=click.Path(path_type=Path), required=False)
@click.option(
    "--seconds", type=float, default=None, help="Simulated seconds (default: the scenario's)."
)
@click.option("--seed", type=int, default=None, help="Random seed (default: the scenario's).")
@click.option(
    "--out",
    type=click.Path(path_type=Path),
    default=None,
    help="Run directory (default: runs/<scenario>-seed<N>/).",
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
    help="Switch on a fault (repeatable): door_closed[=DOOR], door_blocked[=DOOR], "
    "odometry_drift[=FACTOR], new_goal=ATOM@SECONDS, assert_fact=ATOM@SECONDS.",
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
    type=float,
    metavar="SECONDS",
    help="Pause at this simulated time with the shell on the live belief base; repeatable.",
)
def run(
    scenario: Path | None,
    seconds: float | None,
    seed: int | None,
    out: Path | None,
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

    Writes activations.parquet, truth.parquet, facts.jsonl, run.json and (unless
    --no-plots) activations.png and trajectory.png, and plan.jsonl for a scenario with
    [deliberation]. Events (plans, operators, recognitions, belief changes) are printed
    to stdout as they happen, one line each (JSON lines with --json, run.json last).
    With [deliberation] the exit status is 0 when the mission's goal was reached, 1 when
    not. --shell opens the belief-base shell on the final in-memory state (also after
    Ctrl-C); --shell-at T pauses the run at simulated time T with the shell on the live
    state ('continue' resumes, 'stop' ends the run).
    """
    from rich.console import Console
    from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

    from ddp.cli._events import describe_event
    from ddp.errors import InputError
    from ddp.runtime.faults import parse_cli_fault
    from ddp.scenario import build, default_run_dir, load_scenario, write_run_json

    console = Console(stderr=True)
    sc = load_scenario(resolve_scenario(scenario))
    seed_ = sc.seed if seed is None else seed
    secs = sc.seconds if seconds is None else seconds
    run_dir = out if out is not None else default_run_dir(sc, seed_)
    for text in faults:
        try:
            name, value = parse_cli_fault(text)
        except ValueError as exc:
            raise InputError("--fault", str(exc)) from None
        sc.data["faults"] = {**sc.data.get("faults", {}), name: value}

    def on_event(event: dict) -> None:
        if as_json:
            click.echo(json.dumps(event))
        elif not quiet:
            click.echo(describe_event(event))

    skip = ("deliberation", "faults") if no_deliberation else ()
    parts = build(sc, seed_, run_dir, on_event=on_event, skip_sections=skip)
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
            TextColumn(f"{sc.name} seed {seed_}"),
            BarColumn(),
            TextColumn("{task.fields[sim]:.1f} s sim"),
            TimeRemainingColumn(),
            console=console,
            transient=True,
        ) as bar:
            task = bar.add_task("run", total=round(secs * 40), sim=0.0)
            result = parts.loop.run(
                secs, progress=lambda k, n: bar.update(task, completed=k, sim=k / 40)
            )
    else:
        result = parts.loop.run(secs)
    meta = write_run_json(parts, seed_, result)
    if not no_plots:
        import polars as pl

        from ddp.sim.render import animate, plot_trajectory

        act = pl.read_parquet(run_dir / "activations.parquet")
        truth = pl.read_parquet(run_dir / "truth.parquet")
        delib = parts.loop.state.extras.get("deliberation")
        _plot_activations(
            act,
            run_dir / "activations.png",
            f"{sc.name}, seed {seed_}",
            parts.recognition,
            delib.plan_events if delib is not None else (),
        )
        plot_trajectory(
            parts.world.arena, truth, run_dir / "trajectory.png", f"{sc.name}, seed {seed_}"
        )
        if gif:
            animate(parts.world.arena, truth, run_dir / "trajectory.gif")
    if as_json:
        click.echo(json.dumps(meta))
    elif not quiet:
        s = meta["summary"]
        console.print(
            f"{result.status}: {result.time_s:.1f} s simulated, final region "
            f"{s['final_region']}, recognized: {', '.join(s['recognized']) or 'nothing'}"
        )
        goal = s.get("goal_status")
        if goal is not None:
            console.print(
                f"goal {', '.join(s.get('goal', []))}: {goal} ({s.get('goal_reason', '')})"
            )
        console.print(f"run directory: {run_dir}")
    if open_shell:
        session().run(paused=False)
    if result.status == "interrupted":
        return 130
    goal_status = meta["summary"].get("goal_status")
    return 0 if goal_status in (None, "reached") else 1
