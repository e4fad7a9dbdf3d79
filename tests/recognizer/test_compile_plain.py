"""Plain clingo on ``ddp compile``'s program and ``ddp qa --asp``'s facts gives ``ddp
replay``'s answer, also for chronicles over chronicles (``occurs``) and alternatives (``or``).

The oracle is ``recognize`` (layers and the merge of variants done in Python); the
program under test does both in ASP (``asp/merge.lp``, ``Program.plain_rules``).
"""

from __future__ import annotations

import json
import subprocess
import sys

import clingo
import numpy as np
import polars as pl
from hypothesis import given

from ddp.cli import main
from ddp.logio import as_log
from ddp.recognizer import recognize
from ddp.recognizer.compiler import compile_chronicles
from ddp.recognizer.matching import extract, qualitative_facts
from ddp.recognizer.symbols import OccurrenceAtom, WitnessAtom, shown_atom

from . import reference as ref
from .strategies import cases, frame_of, load_text

DT = 0.1
X = [0, 0, 0, 0.5, 1, 1, 1, 0, 0, 0, 0.5, 1, 1, 0, 0, 0, 0, 0, 0, 0]
Y = [0, 0, 0, 0.5, 1, 1, 1, 1, 1, 0, 0, 0, 0.5, 1, 1, 1, 1, 0, 0, 0]
UP = "chronicle Up\n  points a < t\n  [a, t] rise(X)\nend\n"
BOTH = (
    "chronicle Both\n  points a < b < t\n  [a, b] rise(Y)\n  [b, t] hi(Y)\n  occurs Up at b\nend\n"
)
EITHER = "chronicle E\n  points a < t\n  [a, t] rise(X) or rise(Y)\n  fact E at a\nend\n"
# over an alternative: E's occurrences (merged variants) as the facts of Outer
OUTER = "chronicle Outer\n  points a < t\n  [a, t] rise(Y)\n  occurs E at t\nend\n"


def frame() -> pl.DataFrame:
    return pl.DataFrame(
        {"time": np.arange(len(X)) * DT, "X": np.array(X, float), "Y": np.array(Y, float)}
    )


def answer(symbols) -> list[tuple]:
    """(chronicle, binding, tick, {point index: tick}) from the shown atoms."""
    occs: dict[tuple, dict[int, int]] = {}
    witnesses = []
    for sym in symbols:
        atom = shown_atom(sym)
        if isinstance(atom, OccurrenceAtom):
            occs[atom.key] = {}
        elif isinstance(atom, WitnessAtom):
            witnesses.append(atom)
    for w in witnesses:
        occs[w.key][w.point] = w.point_tick
    return sorted((c, b, t, tuple(sorted(p.items()))) for (c, b, t), p in occs.items())


def expected(data, chronicles) -> list[tuple]:
    out = []
    for o in recognize(data, chronicles):
        c = chronicles[o.chronicle]
        points = tuple((i, o.points[p]) for i, p in enumerate(c.points))
        out.append((o.chronicle, tuple(o.binding.values()), o.tick, points))
    return sorted(out)


def plain_clingo(data, chronicles) -> list[tuple]:
    """What clingo answers on the compiled program (``Program.text``, which ``ddp compile``
    prints) with the log's facts (``qualitative_facts``, which ``ddp qa --asp`` prints)."""
    log = as_log(data)
    program = compile_chronicles(chronicles, log.dt_s)
    facts = qualitative_facts(extract(log, program), log.n_ticks, (), program.absences)
    ctl = clingo.Control(["--warn=none"])
    ctl.add("base", [], program.text() + facts)
    ctl.ground([("base", [])])
    models = []
    ctl.solve(on_model=lambda m: models.append(list(m.symbols(shown=True))))
    assert len(models) == 1
    return answer(models[0])


def test_occurs_and_alternatives_by_hand():
    for text in (UP + BOTH, EITHER, EITHER + OUTER):
        chronicles = load_text(text)
        want = expected(frame(), chronicles)
        assert want, text
        assert plain_clingo(frame(), chronicles) == want


def test_ddp_compile_with_plain_clingo_equals_ddp_replay(tmp_path, capsys):
    log = tmp_path / "log.parquet"
    frame().write_parquet(log)
    chr_file = tmp_path / "all.chr"
    chr_file.write_text(UP + BOTH + EITHER + OUTER)
    assert main(["qa", str(log), "-c", str(chr_file), "--asp"]) == 0
    (tmp_path / "facts.lp").write_text(capsys.readouterr().out)
    assert main(["compile", str(chr_file), "--dt", str(DT)]) == 0
    (tmp_path / "program.lp").write_text(capsys.readouterr().out)
    proc = subprocess.run(
        [sys.executable, "-m", "clingo", "program.lp", "facts.lp", "--outf=2", "--warn=none"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=120,
    )
    [model] = json.loads(proc.stdout)["Call"][0]["Witnesses"]
    got = answer(clingo.parse_term(s) for s in model["Value"])
    assert main(["replay", str(log), "-c", str(chr_file), "--json"]) == 0
    replayed = [json.loads(line) for line in capsys.readouterr().out.splitlines()]
    names = {"Up": ("a", "t"), "Both": ("a", "b", "t"), "E": ("a", "t"), "Outer": ("a", "t")}
    want = sorted(
        (
            r["chronicle"],
            (),
            r["tick"],
            tuple(enumerate(r["points"][p] for p in names[r["chronicle"]])),
        )
        for r in replayed
    )
    assert {r["chronicle"] for r in replayed} == set(names)
    assert got == want


@given(cases(max_chronicles=1, choices=True))
def test_alternatives_in_plain_clingo_equal_recognize(case):
    chronicles = load_text(ref.render(case.chrons, case.params, case.dt_s))
    data = frame_of(case)
    assert plain_clingo(data, chronicles) == expected(data, chronicles)


@given(cases(max_chronicles=2))
def test_occurs_in_plain_clingo_equals_recognize(case):
    # the second chronicle (if any) occurs at the recognition point of the first
    inner = case.chrons[0]
    outer = case.chrons[-1] if len(case.chrons) > 1 else case.chrons[0]
    if outer is inner:
        text = ref.render((inner,), case.params, case.dt_s)
    else:
        text = ref.render_occurs(inner, outer, case.params, case.dt_s, None)
    chronicles = load_text(text)
    data = frame_of(case)
    assert plain_clingo(data, chronicles) == expected(data, chronicles)
