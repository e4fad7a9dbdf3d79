"""``ddp qa LOG``: a log's qualitative activations (runs and edges), as a table, JSON or ASP."""

from __future__ import annotations

import json

import click

from ddp.cli._options import log_and_chronicles


@click.command(name="qa")
@log_and_chronicles(
    required=False,
    help="Use the signal parameters of these chronicle files (default: hi=0.8 lo=0.2 min=1 tick tol=0.05 for every signal).",
    run_dirs=True,
)
@click.option("--json", "as_json", is_flag=True, help="Print a JSON object instead of tables.")
@click.option(
    "--asp", "as_asp", is_flag=True, help="Print the ASP facts the recognizer gives clingo."
)
@click.option(
    "--facts",
    "facts_file",
    type=click.Path(dir_okay=False),
    help="With --asp: belief events (JSON lines) to include as fact intervals (default: a "
    "run directory's facts.jsonl).",
)
def qa(
    log: str,
    chronicle_files: tuple[str, ...],
    as_json: bool,
    as_asp: bool,
    facts_file: str | None = None,
) -> int:
    """List each signal's valid H and L runs and its rising and falling edges.

    With --asp the output is the fact file for the program of `ddp compile`:
    `clingo program.lp facts.lp` then recognizes the chronicles.
    """
    from ddp.cli.replay import belief_intervals, resolve_log
    from ddp.logio import read_log
    from ddp.recognizer.compiler import Channel
    from ddp.recognizer.language import SignalParams, load_chronicles
    from ddp.recognizer.matching import check_signals, qualitative_facts
    from ddp.recognizer.qualitative import LEVEL_NAMES, H, L, qualitative

    log_path, facts_path = resolve_log(log, facts_file)
    activation_log = read_log(log_path)
    dt = activation_log.dt_s
    absences: dict = {}
    if chronicle_files:
        from ddp.recognizer.compiler import compile_chronicles

        chronicles = load_chronicles(chronicle_files)
        check_signals(chronicles, activation_log.signals, activation_log.path)
        program = compile_chronicles(chronicles, dt)
        channels = list(program.channels)
        absences = program.absences
    else:
        default = SignalParams().ticks(dt)
        channels = [Channel(s, s, default) for s in activation_log.signals]
    quals = {
        ch.name: qualitative(ch.signal, activation_log.values(ch.signal), ch.params)
        for ch in channels
    }
    if as_asp:
        facts = []
        if facts_path is not None:
            time0 = float(activation_log.frame.get_column("time")[0])
            facts = belief_intervals(facts_path, time0, dt)
        shown = json.dumps(str(log))  # one line, whatever the path holds
        click.echo(
            f"% qualitative activations of {shown}: {activation_log.n_ticks} ticks of {dt:g} s"
        )
        click.echo(qualitative_facts(quals, activation_log.n_ticks, facts, absences), nl=False)
        return 0
    time0 = float(activation_log.frame.get_column("time")[0])

    def at(tick: int) -> float:
        return round(time0 + tick * dt, 9)

    report = []
    for ch in channels:
        q = quals[ch.name]
        runs = [
            {
                "level": LEVEL_NAMES[int(lv)],
                "start": int(s),
                "end": int(e),
                "start_time": at(s),
                "end_time": at(e),
            }
            for s, e, lv in zip(q.start.tolist(), q.end.tolist(), q.level.tolist(), strict=False)
            if lv in (H, L)
        ]
        edges = {
            kind: [
                {"t1": int(a), "t2": int(b), "t1_time": at(a), "t2_time": at(b)}
                for a, b in zip(ed.t1.tolist(), ed.t2.tolist(), strict=False)
            ]
            for kind, ed in (("rise", q.rise), ("fall", q.fall))
        }
        p = ch.params
        params = {"hi": p.hi, "lo": p.lo, "min_hi": p.min_hi, "min_lo": p.min_lo, "tol": p.tol}
        report.append(
            {"signal": ch.signal, "channel": ch.name, "params": params, "runs": runs, **edges}
        )
    if as_json:
        click.echo(
            json.dumps(
                {"log": str(log), "dt_s": dt, "ticks": activation_log.n_ticks, "signals": report}
            )
        )
        return 0
    from rich.console import Console
    from rich.table import Table

    console = Console(soft_wrap=True)
    for item in report:
        p = item["params"]
        table = Table(
            title=f"{item['channel']}  (hi={p['hi']:g} lo={p['lo']:g} min_hi={p['min_hi']} min_lo={p['min_lo']} ticks, tol={p['tol']:g})",
            title_justify="left",
        )
        for col in ("what", "from tick", "to tick", "from (s)", "to (s)"):
            table.add_column(col, justify="left" if col == "what" else "right")
        rows = [
            (r["start"], f"{r['level']} run", r["start"], r["end"], r["start_time"], r["end_time"])
            for r in item["runs"]
        ]
        rows += [
            (e["t1"], "rise ↑", e["t1"], e["t2"], e["t1_time"], e["t2_time"]) for e in item["rise"]
        ]
        rows += [
            (e["t1"], "fall ↓", e["t1"], e["t2"], e["t1_time"], e["t2_time"]) for e in item["fall"]
        ]
        for _, what, a, b, ta, tb in sorted(rows, key=lambda r: (r[0], r[1])):
            table.add_row(what, str(a), str(b), f"{ta:g}", f"{tb:g}")
        console.print(table)
    return 0
