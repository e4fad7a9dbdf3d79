"""``ddp plot LOG``: draw an activation log like the paper's Fig. 3.

At most :data:`MAX_PANELS` lanes are drawn (a lane costs a matplotlib axes: hundreds make
a picture nobody reads, and take minutes): the signals named with ``--signal``, else
those the chronicles use, then the others in file order, and the command says how many
were left out. Signal names are drawn as text, never as mathtext (``$\\frac$`` is a name).
"""

from __future__ import annotations

from pathlib import Path

import click

from ddp.cli._options import log_and_chronicles, robot_option

MAX_PANELS = 40


@click.command(name="plot")
@log_and_chronicles(
    required=False,
    help="Recognize these chronicles and mark their occurrences (and use their thresholds).",
    run_dirs=True,
)
@robot_option
@click.option(
    "--out",
    "out",
    type=click.Path(dir_okay=False),
    help="Output .png or .svg (default: LOG with .png).",
)
@click.option(
    "--signal",
    "chosen",
    multiple=True,
    help=f"Plot this signal (repeatable; at most {MAX_PANELS}); default: the chronicles' "
    "signals first, then the others.",
)
def plot(
    log: str,
    chronicle_files: tuple[str, ...],
    robot: str | None,
    out: str | None,
    chosen: tuple[str, ...],
) -> int:
    """One lane per signal with its hi/lo bands; occurrences with witness points and fact
    time. LOG may be a run directory (its activations; ``--robot`` of a team run's)."""
    from ddp.cli.replay import belief_intervals, resolve_log
    from ddp.errors import InputError
    from ddp.logio import read_log
    from ddp.recognizer import load_chronicles, recognize

    log_path, facts_path = resolve_log(log, None, robot)  # a run directory: its facts too
    log = str(log_path)
    target = Path(out) if out else Path(log).with_suffix(".png")
    if target.suffix.lower() not in (".png", ".svg"):
        raise InputError(target, f"unknown plot format '{target.suffix}' (expected .png or .svg)")
    if out is None and target.exists():
        raise InputError(target, "exists (a run's own picture?): name the plot with --out")
    activation_log = read_log(log)
    signals = activation_log.signals
    if not signals:
        raise InputError(log, "nothing to plot: the log has no signal, only 'time'")
    unknown = [s for s in chosen if s not in signals]
    if unknown:
        raise InputError(log, f"--signal {unknown[0]!r}: the log has no such column")
    if len(chosen) > MAX_PANELS:
        raise InputError(log, f"--signal given {len(chosen)} times: at most {MAX_PANELS} panels")
    chronicles = load_chronicles(chronicle_files) if chronicle_files else None
    facts = []
    if chronicles and facts_path is not None:
        time0 = float(activation_log.frame.get_column("time")[0])
        facts = belief_intervals(facts_path, time0, activation_log.dt_s)
    occs = recognize(activation_log, chronicles, facts=facts) if chronicles else []
    lanes = list(dict.fromkeys(chosen)) or _lanes(signals, chronicles)
    _draw(activation_log.frame, occs, target, chronicles, lanes, str(log))
    shown = f"{len(signals)} signals"
    if len(lanes) < len(signals):
        shown = (
            f"{len(lanes)} of {len(signals)} signals (at most {MAX_PANELS} panels; "
            "choose them with --signal)"
        )
    click.echo(f"{target}: {shown}, {len(occs)} occurrences")
    return 0


def _lanes(signals: list[str], chronicles) -> list[str]:
    """At most MAX_PANELS signals: those the chronicles use first, then in file order."""
    used: list[str] = []
    for chronicle in chronicles or ():
        used += [s for s in chronicle.params if s in signals]
    return list(dict.fromkeys([*used, *signals]))[:MAX_PANELS]


def _draw(frame, occurrences, target: Path, chronicles, lanes: list[str], title: str) -> None:
    import matplotlib

    from ddp.recognizer.plot import plot_activations

    # names and paths are text: "$\frac$" must not go to mathtext (it would raise)
    with matplotlib.rc_context({"text.parse_math": False}):
        plot_activations(
            frame, occurrences, target, chronicles=chronicles, signals=lanes, title=title
        )
