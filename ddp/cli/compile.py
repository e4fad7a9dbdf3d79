"""``ddp compile F.chr``: print the ASP program the chronicles compile to."""

from __future__ import annotations

import click

from ddp.cli._options import FiniteFloat

# the shortest tick: durations (at most 1e6 s) stay inside clingo's 32-bit integers
MIN_DT_S = 1e-3

HEADER = """\
% ASP program compiled by `ddp compile` from: {files}
% for logs with a tick of {dt:g} s (durations in ticks depend on it).
%
% Run it with plain clingo on the qualitative facts of a log:
%   ddp qa LOG --chronicles {first} --asp > facts.lp
%   ddp compile {first} --dt {dt:g} > program.lp
%   clingo program.lp facts.lp
% The answer lists occurrence(Chronicle, Binding, Tick) and
% witness(Chronicle, Binding, Tick, PointIndex, PointTick); Binding is u for a chronicle
% without variables, b(...) with the values of its variables otherwise. Chronicles with
% alternatives (or) and over chronicles (occurs) included: the same answer as ddp replay.
"""


@click.command(name="compile")
@click.argument("files", nargs=-1, required=True, type=click.Path(dir_okay=False))
@click.option(
    "--dt",
    "dt_s",
    type=FiniteFloat(MIN_DT_S, 1.0, low_open=False),
    default=0.025,
    show_default=True,
    help=f"Tick period of the logs (s), {MIN_DT_S:g} to 1.",
)
@click.option("--generated-only", is_flag=True, help="Print only the chronicle-specific rules.")
def compile_(files: tuple[str, ...], dt_s: float, generated_only: bool) -> int:
    """Compile chronicle FILES to ASP and print the program, commented."""
    from ddp.recognizer.compiler import compile_chronicles
    from ddp.recognizer.language import load_chronicles

    program = compile_chronicles(load_chronicles(files), dt_s)
    click.echo(HEADER.format(files=", ".join(files), dt=dt_s, first=files[0]))
    click.echo(program.generated() if generated_only else program.text())
    return 0
