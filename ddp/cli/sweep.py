"""``ddp sweep SCENARIO --seeds 0-99``: scenario × floors × seeds in parallel, judged by
ground truth, summarized in one table."""

from __future__ import annotations

import json
import os
import sys
from pathlib import Path
from typing import Any

import click

from ddp.cli._options import POSITIVE, parallel_options


def _out_dir(value: str | None) -> Path | None:
    if value is not None and not value.strip():
        raise click.BadParameter("empty path; name a directory, or leave out --out")
    return Path(value) if value is not None else None


@click.command(name="sweep")
@click.argument("scenario", type=click.Path(path_type=Path))
@click.option(
    "--seeds",
    required=True,
    metavar="SEEDS",
    help="Seeds: N, FIRST-LAST, or a list of both (0-99, 3,5,7-9).",
)
@click.option(
    "--arena",
    "arenas",
    multiple=True,
    type=click.Path(path_type=Path, dir_okay=False),
    help="A floor (arena file) to run on instead of the scenario's; repeatable.",
)
@click.option(
    "--deliver",
    "deliveries",
    multiple=True,
    metavar="LETTER=ROOM",
    help="An errand for every run (repeatable), as for ddp run.",
)
@click.option(
    "--seconds", type=POSITIVE, default=None, help="Simulated seconds (default: the scenario's)."
)
@parallel_options(
    "Runs at once (default: the number of cores); with a local Ray, its num_cpus.",
    "Run on Ray: a local Ray, or the cluster at ADDRESS (auto, HOST:PORT, "
    "ray://HOST:PORT). Needs pip install 'ddp[ray]'.",
)
@click.option(
    "--out",
    type=click.Path(),
    callback=lambda ctx, param, value: _out_dir(value),
    default=None,
    help="Sweep directory: new or empty (default: a new sweeps/<scenario>-<n>/).",
)
@click.option(
    "--json", "as_json", is_flag=True, help="A JSON line per run as it ends, then totals."
)
@click.option("--quiet", is_flag=True, help="No progress bar, no table.")
def sweep(
    scenario: Path,
    seeds: str,
    arenas: tuple[Path, ...],
    deliveries: tuple[str, ...],
    seconds: float | None,
    workers: int | None,
    ray_address: str | None,
    out: Path | None,
    as_json: bool,
    quiet: bool,
) -> int:
    """Run SCENARIO on every floor (--arena, else the scenario's) with every seed, in
    parallel: one run directory each in a new sweep directory, with records.jsonl (a
    line per run as it ends), summary.parquet (a row per run: goal and why not,
    simulated time, each fact's recall, precision and latency against ground truth, pose
    error, wall time) and sweep.json (what was asked).

    Without --ray a pool of --workers processes (each imports DD&P once); with --ray a
    Ray task per run. A run whose worker dies is retried once; if it dies again the run
    is named as failed. Everything is validated before the first run. Exit 0 when every
    run completed (whatever its goal's outcome), 1 when any could not, 2 for bad input.
    """
    from ddp.cli.run import resolve_scenario
    from ddp.scenario.config import MAX_SECONDS
    from ddp.sweep import engine, parse_seeds, prepare_sweep, run_sweep
    from ddp.sweep.engines import check_address

    if seconds is not None and seconds > MAX_SECONDS:
        raise click.BadParameter(
            f"{seconds:g}: must be at most {MAX_SECONDS:g}", param_hint="'--seconds'"
        )
    seed_list = parse_seeds(seeds)
    if ray_address:
        check_address(ray_address)
    if ray_address is not None:
        _need_ray()
    n_workers = workers or os.cpu_count() or 1
    path = resolve_scenario(scenario)
    chosen = engine(n_workers, None if ray_address is None else (ray_address or True))
    plan = prepare_sweep(
        path, seed_list, arenas, deliveries, seconds, chosen, n_workers, out, ray=ray_address
    )
    name, cases, directory = plan.name, plan.cases, plan.directory
    from rich.console import Console
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        TextColumn,
        TimeElapsedColumn,
        TimeRemainingColumn,
    )

    err = Console(stderr=True)
    where = "Ray" if ray_address is not None else f"{n_workers} workers"
    show = not quiet and sys.stderr.isatty()
    failed = 0
    with Progress(
        TextColumn(f"{name}: {len(cases)} runs on {where}"),
        BarColumn(),
        MofNCompleteColumn(),
        TextColumn("{task.fields[failed]}"),
        TimeElapsedColumn(),
        TimeRemainingColumn(),
        console=err,
        disable=not show,
        transient=True,
    ) as bar:
        task = bar.add_task("sweep", total=len(cases), failed="")

        def on_record(record: Any) -> None:
            nonlocal failed
            if record.outcome != "completed":
                failed += 1
            bar.update(task, advance=1, failed=f"{failed} failed" if failed else "")
            if as_json:
                click.echo(json.dumps(record.to_json()))

        result = run_sweep(cases, directory, chosen, n_workers, on_record)
    incomplete = [r for r in result.records if r.outcome != "completed"]
    if as_json:
        click.echo(json.dumps(_totals(result)))
    elif not quiet:
        _print_table(result)
    for r in result.retried:
        err.print(f"[yellow]retried:[/yellow] {r.run}: its worker died; attempt {r.attempt}")
    for r in incomplete:
        click.echo(f"ddp sweep: {r.run} could not complete: {r.error}", err=True)
    if not as_json and not quiet:
        err.print(f"sweep directory: {directory}")
    return 1 if incomplete else 0


def _need_ray() -> None:
    import importlib.util

    from ddp.errors import InputError

    if importlib.util.find_spec("ray") is None:
        raise InputError("--ray", "Ray is not installed: pip install 'ddp[ray]'")


def _totals(result: Any) -> dict:
    from ddp.sweep import pooled

    return {
        "sweep": str(result.out),
        "runs": len(result.records),
        "completed": sum(r.outcome == "completed" for r in result.records),
        "incomplete": [r.run for r in result.records if r.outcome != "completed"],
        "retried": [r.run for r in result.retried],
        "engine": result.engine,
        "workers": result.workers,
        "wall_s": round(result.wall_s, 3),
        "sim_s": round(sum(r.sim_s for r in result.records), 3),
        "facts": [
            {
                "fact": p.fact,
                "source": str(p.source),
                "visits": p.visits,
                "found": p.found,
                "recs": p.recs,
                "correct": p.correct,
                "recall": p.recall,
                "precision": p.precision,
                "latency_mean_s": p.latency_mean_s,
            }
            for p in pooled(result.records)
        ],
    }


def _rate(num: int | None, den: int | None) -> str:
    if num is None or den is None or den == 0:
        return "-"
    return f"{num}/{den}"


def _print_table(result: Any) -> None:
    from rich.console import Console
    from rich.table import Table

    from ddp.sweep import pooled
    from ddp.sweep.summary import fact_keys, fact_prefix

    frame = result.frame()
    keys = [k for k in fact_keys(result.records) if f"{fact_prefix(*k)}_visits" in frame.columns]
    table = Table(
        title=f"{len(result.records)} runs, {result.wall_s:.1f} s wall",
        caption="facts: recall (visits found), precision (takings-on true), mean latency s",
    )
    table.add_column("run", no_wrap=True)
    table.add_column("outcome", no_wrap=True)
    table.add_column("goal", no_wrap=True)
    table.add_column("why not", max_width=36, no_wrap=True, overflow="ellipsis")
    table.add_column("sim s", justify="right")
    for fact, source in keys:
        table.add_column(fact_prefix(fact, source).replace("_", " "), justify="right")
    table.add_column("pose err\np95 m", justify="right")
    table.add_column("wall s", justify="right")
    for row in frame.iter_rows(named=True):
        cells = [
            row["run"],
            row["outcome"] if row["outcome"] == "completed" else f"[red]{row['outcome']}[/red]",
            row["goal"] or "-",
            (row["why_not"] or row["error"] or "")[:60],
            f"{row['sim_s']:.1f}",
        ]
        for fact, source in keys:
            p = fact_prefix(fact, source)
            lat = row[f"{p}_latency_s"]
            cells.append(
                f"{_rate(row[f'{p}_found'], row[f'{p}_visits'])} "
                f"{_rate(row[f'{p}_correct'], row[f'{p}_recs'])} "
                + ("-" if lat is None else f"{lat:.2f}")
            )
        p95 = row["pose_err_p95_m"]
        cells += ["-" if p95 is None else f"{p95:.2f}", f"{row['wall_s']:.2f}"]
        table.add_row(*cells)
    console = Console(soft_wrap=False, width=None if sys.stdout.isatty() else 200)
    console.print(table)
    for p in pooled(result.records):
        label = fact_prefix(p.fact, p.source).replace("_", " ")
        recall = "-" if p.recall is None else f"{p.recall:.1%}"
        precision = "-" if p.precision is None else f"{p.precision:.1%}"
        lat = "" if p.latency_mean_s is None else f", latency mean {p.latency_mean_s:.2f} s"
        console.print(
            f"{label}: recall {p.found}/{p.visits} ({recall}), "
            f"precision {p.correct}/{p.recs} ({precision}){lat}"
        )
    sim = sum(r.sim_s for r in result.records)
    console.print(
        f"{sim:.0f} s simulated in {result.wall_s:.1f} s wall "
        f"({sim / result.wall_s if result.wall_s else 0:.0f}x real time)"
    )
