"""Pictures of a finished run: the Fig. 3-style activation plot (with the recognizer's
occurrences and the executor's operators as bands) and the trajectory on the floor plan.
Drawing sits on top: nothing below imports matplotlib."""

from __future__ import annotations

from pathlib import Path

from ddp.scenario.assembly import Parts


def write_pictures(parts: Parts, gif: bool = False) -> list[Path]:
    """``activations.png`` and ``trajectory.png`` (and ``trajectory.gif``) in the run
    directory; the paths written."""
    import matplotlib.pyplot as plt
    import polars as pl

    from ddp.executive.plot import operator_spans, shade_operators
    from ddp.recognizer.plot import plot_activations
    from ddp.sim.render import animate, plot_trajectory

    run_dir = parts.run_dir
    title = f"{parts.scenario.name}, seed {parts.seed}"
    act = pl.read_parquet(run_dir / "activations.parquet")
    truth = pl.read_parquet(run_dir / "truth.parquet")
    rec = parts.recognition
    fig = plot_activations(
        act,
        rec.occurrences if rec is not None else (),
        path=run_dir / "activations.png",
        chronicles=rec.chronicles if rec is not None else None,
        title=title,
    )
    if parts.deliberation is not None and parts.deliberation.plan_events:
        spans = operator_spans(parts.deliberation.plan_events, float(act["time"][-1]))
        shade_operators(fig, spans)
        fig.savefig(run_dir / "activations.png")
    plt.close(fig)
    written = [run_dir / "activations.png", run_dir / "trajectory.png"]
    plot_trajectory(parts.world.arena, truth, run_dir / "trajectory.png", title)
    if gif:
        animate(parts.world.arena, truth, run_dir / "trajectory.gif")
        written.append(run_dir / "trajectory.gif")
    return written
