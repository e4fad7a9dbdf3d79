"""``ddp replay LOG --chronicles F...``: recognize chronicles on a logged activation history."""

from __future__ import annotations

import json
import sys

import click

from ddp.cli._options import log_and_chronicles


@click.command(name="replay")
@log_and_chronicles(
    required=True,
    help="Chronicle file (.chr); repeat for several.",
)
@click.option("--json", "as_json", is_flag=True, help="One JSON object per occurrence and line.")
@click.option(
    "--online", is_flag=True, help="Feed the log one tick at a time to the online recognizer."
)
@click.option(
    "--plot",
    "plot_path",
    type=click.Path(dir_okay=False),
    help="Also draw the log and occurrences (PNG/SVG).",
)
def replay(
    log: str, chronicle_files: tuple[str, ...], as_json: bool, online: bool, plot_path: str | None
) -> int:
    """Recognize the chronicles of the .chr files on LOG (Parquet, Arrow IPC or CSV).

    Prints a table of occurrences (chronicle, time, fact, witness), or with --json one
    object a line: {"chronicle", "tick", "time", "points", "fact": {"name", "tick",
    "time"[, "args"]}[, "reported_tick"]}. Exit 0 when something was recognized, 1 when
    the log holds no occurrence, 2 for bad input (a malformed log or chronicle file, or a
    chronicle using a signal the log lacks).
    """
    from ddp.logio import read_log
    from ddp.recognizer import load_chronicles
    from ddp.recognizer.matching import check_signals

    chronicles = load_chronicles(chronicle_files)
    activation_log = read_log(log)
    check_signals(chronicles, activation_log.signals, activation_log.path)
    occs = _online(activation_log, chronicles) if online else _offline(activation_log, chronicles)
    if plot_path:
        from ddp.recognizer.plot import plot_activations

        plot_activations(
            activation_log.frame, occs, plot_path, chronicles=chronicles, title=str(log)
        )
    if as_json:
        for o in occs:
            click.echo(json.dumps(o.to_json(online=online)))
    else:
        _table(occs, online)
    if not occs:
        click.echo("ddp replay: no occurrence", err=True)
        return 1
    return 0


def _offline(activation_log, chronicles) -> list:
    from rich.console import Console

    from ddp.recognizer import recognize

    console = Console(stderr=True)
    if not (sys.stderr.isatty() and activation_log.n_ticks > 100_000):
        return recognize(activation_log, chronicles)
    with console.status(
        f"recognizing {len(chronicles)} chronicles on {activation_log.n_ticks} ticks"
    ):
        return recognize(activation_log, chronicles)


def _online(activation_log, chronicles) -> list:
    import numpy as np
    from rich.console import Console
    from rich.progress import Progress

    from ddp.recognizer import OnlineRecognizer

    rec = OnlineRecognizer(chronicles, signals=activation_log.signals, dt_s=activation_log.dt_s)
    rows = np.column_stack([activation_log.values(s) for s in activation_log.signals])
    time0 = float(activation_log.frame.get_column("time")[0])
    found = []
    show = sys.stderr.isatty() and len(rows) > 20_000
    with Progress(console=Console(stderr=True), disable=not show, transient=True) as progress:
        task = progress.add_task("replaying", total=len(rows))
        for i, row in enumerate(rows):
            found.extend(rec.push(row))
            if show and i % 2000 == 0:
                progress.update(task, completed=i)
        found.extend(rec.finish())
    if time0:
        from dataclasses import replace

        found = [
            replace(o, time=round(o.time + time0, 9), fact_time=round(o.fact_time + time0, 9))
            for o in found
        ]
    return sorted(found, key=lambda o: (o.tick, o.chronicle))


def _table(occs, online: bool) -> None:
    from rich.console import Console
    from rich.table import Table

    table = Table(title=f"{len(occs)} occurrence{'s' if len(occs) != 1 else ''}")
    table.add_column("chronicle")
    table.add_column("tick", justify="right")
    table.add_column("time (s)", justify="right")
    table.add_column("fact")
    table.add_column("witness")
    if online:
        table.add_column("reported", justify="right")
    for o in occs:
        row = [
            o.chronicle,
            str(o.tick),
            f"{o.time:g}",
            f"{o.fact_atom()} @ {o.fact_time:g} s",
            " ".join(f"{p}={t}" for p, t in o.points.items()),
        ]
        if online:
            row.append(str(o.reported_tick))
        table.add_row(*row)
    Console(soft_wrap=True).print(table)
