"""The ASP program's sweep in Python (``ddp.recognizer.sweep``) against clingo on the program.

The oracle is clingo itself: on random logs and chronicles (absences, lower bounds,
alternatives, ``holds`` with bindings), ``sweep.matches`` must return exactly the raw
matches ``solve`` reads from clingo's model on the same facts, and the online recognizer
must give the offline occurrences with either solver.
"""

from __future__ import annotations

from hypothesis import given

from ddp.recognizer import FactInterval, recognize, sweep
from ddp.recognizer.compiler import compile_chronicles
from ddp.recognizer.matching import (
    ChannelFacts,
    extract,
    qualitative_facts,
    solve,
)

from . import reference as ref
from .strategies import cases, fact_cases, frame_of, load_text, run_online


def both(case, chronicles, facts=()) -> tuple[list, list]:
    from ddp.logio import as_log

    log = as_log(frame_of(case))
    program = compile_chronicles(chronicles, log.dt_s)
    chans = {k: ChannelFacts.of(v) for k, v in extract(log, program).items()}
    text = qualitative_facts(chans, log.n_ticks, facts, program.absences)
    return solve(program, text), sweep.matches(program, chans, log.n_ticks, facts)


@given(cases())
def test_sweep_equals_clingo(case):
    chronicles = load_text(ref.render(case.chrons, case.params, case.dt_s))
    by_clingo, by_sweep = both(case, chronicles)
    assert by_sweep == by_clingo


@given(cases(max_chronicles=1, choices=True))
def test_sweep_equals_clingo_with_alternatives(case):
    chronicles = load_text(ref.render(case.chrons, case.params, case.dt_s))
    by_clingo, by_sweep = both(case, chronicles)
    assert by_sweep == by_clingo


@given(fact_cases())
def test_sweep_equals_clingo_with_facts(drawn):
    case, facts = drawn
    chronicles = load_text(ref.render(case.chrons, case.params, case.dt_s))
    intervals = [FactInterval(p, a, s, e) for p, a, s, e in facts]
    by_clingo, by_sweep = both(case, chronicles, intervals)
    assert by_sweep == by_clingo


def key(o) -> tuple:
    return (o.chronicle, o.tick, o.fact_tick, o.fact, o.fact_args)


@given(cases(max_chronicles=2))
def test_online_with_clingo_equals_offline(case):
    chronicles = load_text(ref.render(case.chrons, case.params, case.dt_s))
    online = sorted(key(o) for _, o in run_online(chronicles, case, solver="clingo"))
    assert online == sorted(map(key, recognize(frame_of(case), chronicles)))
