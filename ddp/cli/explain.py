"""``ddp explain LOG -c F.chr NAME``: why chronicle NAME occurred, or why it did not."""

from __future__ import annotations

import click

from ddp.cli._options import NON_NEGATIVE, POSITIVE, log_and_chronicles
from ddp.cli.replay import belief_intervals, resolve_log


@click.command(name="explain")
@log_and_chronicles(required=True, help="Chronicle file (.chr); repeat for several.", run_dirs=True)
@click.argument("name")
@click.option(
    "--near",
    "near_s",
    type=NON_NEGATIVE,
    help="Time (s, the log's clock) the chronicle should have been recognized near.",
)
@click.option(
    "--window",
    "window_s",
    type=POSITIVE,
    default=10.0,
    show_default=True,
    help="With --near: how far (s) the recognition point may lie from it.",
)
@click.option(
    "--facts",
    "facts_file",
    type=click.Path(dir_okay=False),
    help="Belief events (JSON lines, as facts.jsonl) for the chronicles' holds statements.",
)
@click.option(
    "--plot", "plot_path", type=click.Path(dir_okay=False), help="Draw the explanation (PNG/SVG)."
)
def explain(
    log: str,
    chronicle_files: tuple[str, ...],
    name: str,
    near_s: float | None,
    window_s: float,
    facts_file: str | None,
    plot_path: str | None,
) -> int:
    """Explain chronicle NAME on LOG (a log file or a run directory).

    If NAME occurred (with --near: its recognition ticks meet the window around the
    time), print its witness and, construct by construct, the runs and edges that satisfy
    it; exit 0. If not, print the first construct (in the order of the points it
    constrains) that no assignment satisfies together with the ones before it, where it
    is in the file, and the signal's runs and values against its thresholds there; exit 1.
    Exit 2 for bad input, an unknown NAME included.
    """
    from ddp.errors import InputError
    from ddp.logio import read_log
    from ddp.recognizer import load_chronicles
    from ddp.recognizer.explain import explain as explain_

    chronicles = load_chronicles(chronicle_files)
    if name not in chronicles.names:
        raise InputError(
            chronicle_files[0],
            f"no chronicle '{name}'; the files define: {', '.join(chronicles.names) or 'none'}",
        )
    log_path, facts_path = resolve_log(log, facts_file)
    activation_log = read_log(log_path)
    time0 = float(activation_log.frame.get_column("time")[0])
    facts = belief_intervals(facts_path, time0, activation_log.dt_s) if facts_path else []
    near = None if near_s is None else round((near_s - time0) / activation_log.dt_s)
    window = max(1, round(window_s / activation_log.dt_s))
    result = explain_(activation_log, chronicles, name, facts, near, window)
    click.echo(result.format())
    if plot_path:
        from ddp.recognizer.plot import plot_explanation

        plot_explanation(activation_log.frame, result, plot_path)
    return 0 if result.occurred else 1
