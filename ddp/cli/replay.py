"""``ddp replay LOG --chronicles F...``: recognize chronicles on a logged activation history.

``LOG`` may be a run directory: its ``activations.parquet`` is replayed with the belief
facts of its ``facts.jsonl`` (read by :func:`ddp.beliefbase.runlog.fact_events`), at their
times, as the live run gave them to the recognizer; ``--facts FILE`` takes them from any
JSON-lines file of belief events.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import click

from ddp.cli._options import log_and_chronicles, parallel_options, robot_option

_GLOB_CHARS = frozenset("*?[")  # as ddp.sweep.replay.GLOB_CHARS (not imported: start-up)


def resolve_log(
    log: str, facts_file: str | None, robot: str | None = None
) -> tuple[Path, Path | None]:
    """The log file and the facts file: a run directory gives its ``activations.parquet``
    and, unless ``facts_file`` is given, its ``facts.jsonl`` (if there is one); of a run
    with several robots, ``robot``'s (``activations-<robot>.parquet``, ...)."""
    from ddp.runfiles import run_file

    path = Path(log)
    facts = Path(facts_file) if facts_file else None
    if path.is_dir():
        own = run_file(path, "facts.jsonl", robot)
        if facts is None and own.is_file():
            facts = own
        path = run_file(path, "activations.parquet", robot)
    elif robot is not None:
        from ddp.errors import InputError

        raise InputError("--robot", f"--robot takes a run directory, not the file {log}")
    return path, facts


def belief_intervals(facts_path: Path, time0: float, dt_s: float) -> list:
    """Fact intervals from belief events: an atom holds from the tick it was asserted or
    accepted, up to the tick before it was retracted or ended (as the live loop tells the
    online recognizer). Other lines and events are skipped."""
    from ddp.beliefbase.atoms import Atom
    from ddp.beliefbase.records import BeliefEvent
    from ddp.beliefbase.runlog import fact_events
    from ddp.recognizer import FactInterval

    opened: dict[tuple[str, tuple[str, ...]], int] = {}
    out = []
    for event in fact_events(facts_path):
        tick = max(round((event.time - time0) / dt_s), 0)
        atom = Atom.parse(event.fact)
        key = (atom.predicate, tuple(atom.args))
        if event.event in (BeliefEvent.ASSERTED, BeliefEvent.ACCEPTED):
            opened.setdefault(key, tick)
        elif event.event in (BeliefEvent.RETRACTED, BeliefEvent.ENDED) and key in opened:
            start = opened.pop(key)
            out.append(FactInterval(*key, start, max(tick - 1, start)))
    out += [FactInterval(*key, start, None) for key, start in opened.items()]
    return out


@click.command(name="replay")
@log_and_chronicles(
    required=True,
    help="Chronicle file (.chr); repeat for several.",
    run_dirs=True,
)
@click.option("--json", "as_json", is_flag=True, help="One JSON object per occurrence and line.")
@click.option(
    "--facts",
    "facts_file",
    type=click.Path(dir_okay=False),
    help="Belief events (JSON lines, as facts.jsonl) for the chronicles' holds statements.",
)
@click.option(
    "--online", is_flag=True, help="Feed the log one tick at a time to the online recognizer."
)
@click.option(
    "--plot",
    "plot_path",
    type=click.Path(dir_okay=False),
    help="Also draw the log and occurrences (PNG/SVG).",
)
@robot_option
@parallel_options(
    "Batch replay (LOG a glob such as 'runs/**/activations.parquet'): logs at once.",
    "Batch replay on Ray: a local Ray, or the cluster at ADDRESS. Needs 'ddp[ray]'.",
)
def replay(
    log: str,
    chronicle_files: tuple[str, ...],
    as_json: bool,
    facts_file: str | None,
    online: bool,
    plot_path: str | None,
    robot: str | None = None,
    workers: int | None = None,
    ray_address: str | None = None,
) -> int:
    """Recognize the chronicles of the .chr files on LOG (Parquet, Arrow IPC or CSV, or a
    run directory: its activations with the belief facts of its facts.jsonl; with
    --robot, one robot's of a run with several).

    Prints a table of occurrences (chronicle, time, fact, witness), or with --json one
    object a line: {"chronicle", "tick", "time", "points", "fact": {"name", "tick",
    "time"[, "args"]}[, "reported_tick"]}, then, when a chronicle has ``ends``, one
    {"span": {"fact", "args", "start_tick", "end_tick", "start_time", "end_time",
    "started_by", "ended_by"}} per durative fact span. Exit 0 when something was recognized, 1 when
    the log holds no occurrence, 2 for bad input (a malformed log or chronicle file, or a
    chronicle using a signal the log lacks).

    Batch replay: LOG a glob pattern (quoted; ``**`` matches any depth), or --workers or
    --ray: every matching log offline, in parallel, one JSON line per occurrence with its
    log's path first ({"log", "chronicle", ...}), log by log in sorted order; the same
    results as one log at a time.
    """
    if _GLOB_CHARS & set(log) or workers is not None or ray_address is not None:
        if robot is not None:
            from ddp.errors import InputError

            raise InputError("--robot", "--robot takes one run directory, not a batch")
        return _batch(log, chronicle_files, facts_file, online, plot_path, workers, ray_address)
    from ddp.logio import read_log
    from ddp.recognizer.language import load_chronicles
    from ddp.recognizer.matching import check_signals

    chronicles = load_chronicles(chronicle_files)
    log_path, facts_path = resolve_log(log, facts_file, robot)
    activation_log = read_log(log_path)
    check_signals(chronicles, activation_log.signals, activation_log.path)
    facts = []
    if facts_path is not None:
        time0 = float(activation_log.frame.get_column("time")[0])
        facts = belief_intervals(facts_path, time0, activation_log.dt_s)
    if online:
        occs = _online(activation_log, chronicles, facts)
    else:
        occs = _offline(activation_log, chronicles, facts)
    if plot_path:
        from ddp.recognizer.plot import plot_activations

        plot_activations(
            activation_log.frame, occs, plot_path, chronicles=chronicles, title=str(log)
        )
    if as_json:
        for o in occs:
            click.echo(json.dumps(o.to_json(online=online)))
        _spans(occs, chronicles, activation_log)
    else:
        _table(occs, online)
    if not occs:
        click.echo("ddp replay: no occurrence", err=True)
        return 1
    return 0


def _spans(occs, chronicles, activation_log) -> None:
    """One ``{"span": …}`` line per durative fact span (when some chronicle has ``ends``)."""
    from ddp.recognizer.spans import fact_spans, has_ends

    if not has_ends(chronicles):
        return
    time0 = float(activation_log.frame.get_column("time")[0])
    for span in fact_spans(occs, chronicles):
        click.echo(json.dumps(span.to_json(activation_log.dt_s, time0)))


def _batch(
    pattern: str,
    chronicle_files: tuple[str, ...],
    facts_file: str | None,
    online: bool,
    plot_path: str | None,
    workers: int | None,
    ray_address: str | None,
) -> int:
    """Many logs through :func:`ddp.sweep.replay_many` (a process pool or Ray)."""
    import os

    from ddp.errors import InputError
    from ddp.sweep import expand_logs, replay_many

    for given, name in ((facts_file, "--facts"), (online, "--online"), (plot_path, "--plot")):
        if given:
            raise InputError(name, f"{name} is for one log, not a batch replay")
    if ray_address is not None:
        import importlib.util

        if importlib.util.find_spec("ray") is None:
            raise InputError("--ray", "Ray is not installed: pip install 'ddp[ray]'")
    logs = expand_logs([pattern])
    n = workers or min(os.cpu_count() or 1, len(logs))
    ray = None if ray_address is None else (ray_address or True)
    found = 0
    for record in replay_many(logs, chronicle_files, workers=n, ray=ray):
        click.echo(json.dumps(record))
        found += 1
    if not found:
        click.echo(f"ddp replay: no occurrence in {len(logs)} logs", err=True)
        return 1
    return 0


def _offline(activation_log, chronicles, facts=()) -> list:
    from ddp.recognizer.matching import recognize

    if not (sys.stderr.isatty() and activation_log.n_ticks > 100_000):
        return recognize(activation_log, chronicles, facts)
    from rich.console import Console

    console = Console(stderr=True)
    with console.status(
        f"recognizing {len(chronicles)} chronicles on {activation_log.n_ticks} ticks"
    ):
        return recognize(activation_log, chronicles, facts)


def _online(activation_log, chronicles, facts=()) -> list:
    import numpy as np
    from rich.console import Console
    from rich.progress import Progress

    from ddp.recognizer import OnlineRecognizer

    rec = OnlineRecognizer(chronicles, signals=activation_log.signals, dt_s=activation_log.dt_s)
    rows = np.column_stack([activation_log.values(s) for s in activation_log.signals])
    time0 = float(activation_log.frame.get_column("time")[0])
    found = []
    starts: dict[int, list] = {}
    ends: dict[int, list] = {}
    for f in facts:
        starts.setdefault(f.start_tick, []).append(f)
        if f.end_tick is not None:
            ends.setdefault(f.end_tick, []).append(f)
    show = sys.stderr.isatty() and len(rows) > 20_000
    with Progress(console=Console(stderr=True), disable=not show, transient=True) as progress:
        task = progress.add_task("replaying", total=len(rows))
        for i, row in enumerate(rows):
            for f in starts.get(i, ()):
                rec.assert_fact(f.predicate, f.args, i)
            found.extend(rec.push(row))
            for f in ends.get(i, ()):
                rec.retract_fact(f.predicate, f.args, i)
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
