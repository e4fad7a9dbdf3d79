"""``ddp plot LOG``: draw an activation log like the paper's Fig. 3."""

from __future__ import annotations

from pathlib import Path

import click

from ddp.cli._options import log_and_chronicles


@click.command(name="plot")
@log_and_chronicles(
    required=False,
    help="Recognize these chronicles and mark their occurrences (and use their thresholds).",
)
@click.option(
    "--out",
    "out",
    type=click.Path(dir_okay=False),
    help="Output .png or .svg (default: LOG with .png).",
)
def plot(log: str, chronicle_files: tuple[str, ...], out: str | None) -> int:
    """One lane per signal with its hi/lo bands; occurrences with witness points and fact time."""
    from ddp.errors import InputError
    from ddp.logio import read_log
    from ddp.recognizer import load_chronicles, recognize
    from ddp.recognizer.plot import plot_activations

    target = Path(out) if out else Path(log).with_suffix(".png")
    if target.suffix.lower() not in (".png", ".svg"):
        raise InputError(target, f"unknown plot format '{target.suffix}' (expected .png or .svg)")
    activation_log = read_log(log)
    chronicles = load_chronicles(chronicle_files) if chronicle_files else None
    occs = recognize(activation_log, chronicles) if chronicles else []
    plot_activations(activation_log.frame, occs, target, chronicles=chronicles, title=str(log))
    click.echo(f"{target}: {len(activation_log.signals)} signals, {len(occs)} occurrences")
    return 0
