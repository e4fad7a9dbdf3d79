"""The ASP program as clingo program parts, and the shown atoms decoded by name."""

from __future__ import annotations

import re
from pathlib import Path

import clingo
import clingo.ast
import pytest
from clingo import Function, Number, String

from ddp.logio import read_log
from ddp.recognizer import load_chronicles
from ddp.recognizer.asp_parts import number, parts, statements, variable
from ddp.recognizer.compiler import FAMILIES, compile_chronicles
from ddp.recognizer.matching import extract, qualitative_facts, solve
from ddp.recognizer.symbols import OccurrenceAtom, SymbolError, WitnessAtom, shown_atom

DATA = Path(__file__).resolve().parents[1] / "data" / "fig3"


@pytest.fixture(scope="module")
def fig3():
    log = read_log(DATA / "activations.csv")
    program = compile_chronicles(load_chronicles([DATA / "inroom.chr"]), log.dt_s)
    return program, qualitative_facts(extract(log, program), log.n_ticks)


# ------------------------------------------------------------------------- program parts


def test_the_lp_files_are_the_parts_the_compiler_names():
    found = {name: part.parameters for name, part in parts().items()}
    assert found == {
        "base": (),
        **dict.fromkeys(FAMILIES, ()),
        "index": (),
        "step": ("k", "j"),
        "merge": (),  # for plain clingo only (ddp compile's output)
    }
    assert all(part.statements for part in parts().values())


def test_a_part_instance_has_its_arguments_for_its_parameters():
    written = [str(s) for s in statements("step", (number(2), number(3)))]
    generic = [str(s) for s in statements("step", (variable("K"), variable("J")))]
    assert len(written) == len(generic) == len(parts()["step"].statements)
    assert (
        written[0]
        == "top(C,B,2,Y,M) :- piece(C,B,2,_,_,Y); M = #max { A: piece(C,B,2,A,_,Y) }; step(C,2,3)."
    )
    assert (
        generic[0]
        == "top(C,B,K,Y,M) :- piece(C,B,K,_,_,Y); M = #max { A: piece(C,B,K,A,_,Y) }; step(C,K,J)."
    )
    assert not any(re.search(r"\b[kj]\b", rule) for rule in written + generic)
    assert sum("step(C,2,3)" in r for r in written) == sum("step(C,K,J)" in r for r in generic) > 0


def test_a_part_takes_as_many_arguments_as_it_has_parameters():
    with pytest.raises(ValueError, match=r"step\(k, j\) takes 2 arguments, got 1"):
        statements("step", (number(0),))
    with pytest.raises(KeyError, match="no program part 'nope'"):
        statements("nope")


def test_programs_name_the_parts_their_chronicles_use(fig3):
    program, _ = fig3
    unrolled = [(name, tuple(map(str, args))) for name, args in program.parts()]
    assert unrolled == [
        ("base", ()),
        *((f, ()) for f in ("h", "l", "rl", "rh", "fh", "fl")),
        ("index", ()),
        *(("step", (str(k), str(k + 1))) for k in range(5)),
    ]
    compact = [(name, tuple(map(str, args))) for name, args in program.parts(unrolled=False)]
    assert compact[-1] == ("step", ("K", "J")) and ("index", ()) not in compact


def test_the_printed_program_is_all_base_and_stratified(fig3):
    """``ddp compile``'s text: no part left for plain clingo to skip, and clingo's grounder
    alone computes its model (every atom a fact): what keeps offline grounding linear."""
    program, facts = fig3
    text = program.text()
    directives = []
    clingo.ast.parse_string(
        text, lambda s: s.ast_type == clingo.ast.ASTType.Program and directives.append(s.name)
    )
    assert directives == ["base"]  # the parser's own, at the start
    assert text.count("#program step(k, j) with") == 5
    ctl = clingo.Control(["--warn=none"])
    ctl.add("base", [], text + facts)
    ctl.ground([("base", [])])
    assert all(atom.is_fact for atom in ctl.symbolic_atoms)
    with ctl.solve(yield_=True) as handle:
        shown = {str(s) for s in next(iter(handle)).symbols(shown=True)}
    assert 'occurrence("InRoom",u,276)' in shown


def test_both_forms_give_the_same_matches(fig3):
    program, facts = fig3
    unrolled, compact = solve(program, facts), solve(program, facts, unrolled=False)
    assert [(m.chronicle, m.tick, m.points) for m in unrolled] == [
        ("InRoom", 276, {0: 123, 1: 124, 2: 202, 3: 203, 4: 246, 5: 276})
    ]
    assert compact == unrolled


# -------------------------------------------------------------------------- shown atoms


def test_shown_atoms_are_decoded_by_name():
    occ = Function("occurrence", [String("InRoom"), Function("u"), Number(276)])
    assert shown_atom(occ) == OccurrenceAtom("InRoom", (), 276)
    binding = Function("b", [String("doora"), String("rooma")])
    wit = Function("witness", [String("InRoomOf"), binding, Number(276), Number(4), Number(246)])
    assert shown_atom(wit) == WitnessAtom("InRoomOf", ("doora", "rooma"), 276, 4, 246)
    assert WitnessAtom.from_symbol(wit).key == ("InRoomOf", ("doora", "rooma"), 276)


@pytest.mark.parametrize(
    ("symbol", "message"),
    [
        (Function("occurrence", [String("C"), Function("u")]), "unexpected symbol"),
        (Function("seen", [Number(1)]), r"unexpected symbol seen\(1\)"),
        (Number(3), "expected an atom"),
        (Function("occurrence", [Number(1), Function("u"), Number(2)]), "chronicle of"),
        (Function("occurrence", [String("C"), Function("u"), String("2")]), "tick of"),
        (Function("occurrence", [String("C"), Function("v"), Number(2)]), "binding of"),
        (
            Function("occurrence", [String("C"), Function("b", [Number(1)]), Number(2)]),
            "binding value",
        ),
        (Function("occurrence", [String("C"), String("u"), Number(2)]), "binding of"),
    ],
)
def test_malformed_symbols_are_errors(symbol, message):
    with pytest.raises(SymbolError, match=message):
        shown_atom(symbol)


def test_from_symbol_checks_the_predicate():
    occ = Function("occurrence", [String("C"), Function("u"), Number(2)])
    with pytest.raises(SymbolError, match="expected a witness/5 atom"):
        WitnessAtom.from_symbol(occ)
    assert OccurrenceAtom.from_symbol(occ).tick == 2


def test_a_model_with_symbols_the_program_does_not_show_is_an_error(fig3):
    program, facts = fig3
    with pytest.raises(SymbolError, match="witness of no occurrence"):
        solve(program, facts + 'witness("InRoom",u,9,0,9).\n')
    with pytest.raises(SymbolError, match=r"unexpected symbol stray\(1\)"):
        solve(program, facts + "stray(1).\n#show stray/1.\n")
