"""Pictures of a finished run: the Fig. 3-style activation plot (with the recognizer's
occurrences and the executor's operators as bands) and the trajectory on the floor plan.
Drawing sits on top: nothing below imports matplotlib."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from ddp.scenario.assembly import Parts


def write_pictures(parts: Any, gif: bool = False) -> list[Path]:
    """``activations.png`` and ``trajectory.png`` (and ``trajectory.gif``) in the run
    directory; for a team (:class:`ddp.scenario.team.TeamParts`) ``activations-<robot>.png``
    per robot and one ``trajectory.png`` with every robot. The paths written."""
    import polars as pl

    from ddp.sim.render import animate, plot_team_trajectories, plot_trajectory

    run_dir = parts.run_dir
    title = f"{parts.scenario.name}, seed {parts.seed}"
    if hasattr(parts, "team_loop"):
        from ddp.runfiles import robot_file

        written = []
        truths = {}
        for name, one in zip(parts.names, parts.robots, strict=True):
            png = run_dir / robot_file("activations.png", name)
            _activations(one, run_dir / robot_file("activations.parquet", name), png, title)
            written.append(png)
            truths[name] = pl.read_parquet(run_dir / robot_file("truth.parquet", name))
        plot_team_trajectories(parts.world.arena, truths, run_dir / "trajectory.png", title)
        return [*written, run_dir / "trajectory.png"]
    _activations(parts, run_dir / "activations.parquet", run_dir / "activations.png", title)
    truth = pl.read_parquet(run_dir / "truth.parquet")
    written = [run_dir / "activations.png", run_dir / "trajectory.png"]
    plot_trajectory(parts.world.arena, truth, run_dir / "trajectory.png", title)
    if gif:
        animate(parts.world.arena, truth, run_dir / "trajectory.gif")
        written.append(run_dir / "trajectory.gif")
    return written


def _activations(parts: Parts, log: Path, png: Path, title: str) -> None:
    """One robot's activation plot, with its occurrences and its operators as bands."""
    import matplotlib.pyplot as plt
    import polars as pl

    from ddp.executive.plot import operator_spans, shade_operators
    from ddp.recognizer.plot import plot_activations

    act = pl.read_parquet(log)
    rec = parts.recognition
    fig = plot_activations(
        act,
        rec.occurrences if rec is not None else (),
        path=png,
        chronicles=rec.chronicles if rec is not None else None,
        title=title,
    )
    if parts.deliberation is not None and parts.deliberation.plan_events:
        spans = operator_spans(parts.deliberation.plan_events, float(act["time"][-1]))
        shade_operators(fig, spans)
        fig.savefig(png)
    plt.close(fig)
