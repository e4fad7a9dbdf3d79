"""The clingo side of the belief base: rules grounded once, beliefs as externals.

Every atom of the vocabulary is a fact ``atom(F)`` with two externals, ``believed(F)``
and ``candidate(F)``. A change assigns externals and solves once (multi-shot: nothing is
re-grounded). Only a change that mentions an atom outside the vocabulary grounds again,
with the vocabulary grown by that atom; declaring the domain's atoms up front
(``declare``) avoids even that.

The work is bounded (:class:`Limits`): each grounding runs in a forked child with a time
and a memory limit first (clingo cannot interrupt a grounding), and every solve is asynchronous with a time limit; rules that exceed them
are an :class:`~ddp.errors.InputError` on the rules file ("too large: ... after 20 s").
The rules must have one answer set (they are stratified); a second one is refused.
"""

from __future__ import annotations

import os
import re
import select
import signal
from collections.abc import Iterable
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path

import clingo

from ddp.beliefbase.atoms import Atom, pddl_to_camel
from ddp.beliefbase.shown import Accepted, Clash, Displaced, Infer, Rejected, decode
from ddp.beliefbase.signature import rules_arities
from ddp.errors import InputError

GENERIC_RULES = "beliefs.lp"
_CLINGO_POS = re.compile(
    r"^(?P<path>.*?):(?P<line>\d+):(?P<col>\d+)(?:-[\d:]+)?: (?P<msg>.*)$", re.S
)


@dataclass(frozen=True)
class Limits:
    """Bounds on the clingo work of a belief base: wall-clock seconds and bytes."""

    ground_s: float = 20.0  # each grounding of the rules files
    solve_s: float = 10.0  # each solve
    memory_bytes: int = 2 << 30  # what the probe grounding may add to this process


def generic_rules_path() -> Path:
    """The domain-independent policy file shipped with the package."""
    return Path(str(resources.files("ddp.beliefbase") / "rules" / GENERIC_RULES))


def domain_rules(domain: str | Path) -> list[Path]:
    """A domain's rules files: ``beliefs.lp`` next to its ``domain.pddl`` (or in its folder)."""
    path = Path(domain)
    folder = path if path.is_dir() else path.parent
    rules = folder / "beliefs.lp"
    return [rules] if rules.is_file() else []


def to_symbol(atom: Atom) -> clingo.Symbol:
    if not atom.args:
        return clingo.Function(atom.asp_name)
    return clingo.Function(atom.asp_name, [clingo.String(a) for a in atom.args])


def to_atom(symbol: clingo.Symbol) -> Atom:
    args = []
    for arg in symbol.arguments:
        args.append(arg.string if arg.type == clingo.SymbolType.String else str(arg))
    return Atom(pddl_to_camel(symbol.name), tuple(args))


def _premises(symbol: clingo.Symbol) -> tuple[Atom, ...]:
    if symbol.type == clingo.SymbolType.Function and symbol.name == "":
        return tuple(to_atom(s) for s in symbol.arguments)
    return (to_atom(symbol),)


@dataclass
class Decision:
    """What one solve concluded."""

    accepted: bool = False
    reasons: list[tuple[Atom | None, str]] = field(default_factory=list)  # why rejected
    displaced: list[Atom] = field(default_factory=list)
    inferred: dict[Atom, tuple[Atom, ...]] = field(default_factory=dict)
    satisfiable: bool = True
    # believed facts that cannot hold together: (fact, the other fact or "group K")
    clashes: list[tuple[Atom, Atom | str]] = field(default_factory=list)


class RuleSolver:
    """Rules files grounded over a vocabulary; ``decide`` is one solve."""

    def __init__(self, rules: Iterable[str | Path] = (), limits: Limits | None = None) -> None:
        self.rule_paths = [generic_rules_path(), *(Path(p) for p in rules)]
        self.limits = limits or Limits()
        for path in self.rule_paths:
            if not path.is_file():
                raise InputError(path, "rules file not found")
        self._vocabulary: dict[Atom, clingo.Symbol] = {}
        self._atoms_of: dict[clingo.Symbol, Atom] = {}
        self._believed: set[Atom] = set()
        self._control: clingo.Control | None = None
        self._candidate: clingo.Symbol | None = None  # candidate(F) left true after a solve
        self.groundings = 0
        self._probed = -1  # vocabulary size at the last probe (-1: never probed)
        self._ground()
        self.arities = rules_arities(self.rule_paths)  # parses: only once the rules ground

    # -- vocabulary -------------------------------------------------------------------
    def knows(self, atom: Atom) -> bool:
        return atom in self._vocabulary

    def declare(self, atoms: Iterable[Atom]) -> None:
        """Add atoms to the vocabulary (grounds again once if any is new)."""
        new = [a for a in atoms if a not in self._vocabulary]
        if new:
            for atom in new:
                symbol = to_symbol(atom)
                self._vocabulary[atom] = symbol
                self._atoms_of[symbol] = atom
            self._ground()

    def _ground(self) -> None:
        messages: list[str] = []

        def logger(_code: clingo.MessageCode, message: str) -> None:
            messages.append(message)

        facts = "".join(f"atom({s}).\n" for s in self._vocabulary.values())
        control = clingo.Control(["--warn=none", "--models=2"], logger=logger, message_limit=5)
        try:
            for path in self.rule_paths:
                control.load(str(path))
            control.add("vocabulary", [], facts)
            # probe the first grounding, and again once the vocabulary has doubled since the
            # last probe (a rules file whose grounding grows with the atoms is caught while
            # it is still small; each probe forks, which costs tens of ms in a big process)
            size = len(self._vocabulary)
            if self._probed < 0 or size > 2 * max(self._probed, 16):
                self._probe(facts)
                self._probed = size
            control.ground([("base", []), ("vocabulary", [])])
        except RuntimeError as exc:
            raise self._rules_error(messages, exc) from None
        for atom in self._believed:
            control.assign_external(clingo.Function("believed", [self._vocabulary[atom]]), True)
        self._control = control
        self._candidate = None
        self.groundings += 1

    def _probe(self, facts: str) -> None:
        """Ground in a forked child within the limits first; InputError if it does not finish."""
        if not hasattr(os, "fork"):
            return
        limits = self.limits
        read_end, write_end = os.pipe()
        pid = os.fork()
        if pid == 0:  # the child: ground, say how it went, exit without any clean-up
            code = 0
            try:
                os.close(read_end)
                _limit_memory(limits.memory_bytes)
                control = clingo.Control(["--warn=none"], logger=lambda _c, _m: None)
                for path in self.rule_paths:
                    control.load(str(path))
                control.add("vocabulary", [], facts)
                control.ground([("base", []), ("vocabulary", [])])
            except MemoryError:
                code = 3
            except BaseException as exc:  # noqa: BLE001 (the parent reports real errors)
                code = 3 if "bad_alloc" in str(exc) else 0
            finally:
                os.write(write_end, bytes([code]))
                os._exit(0)
        os.close(write_end)
        try:
            ready, _, _ = select.select([read_end], [], [], limits.ground_s)
            answer = os.read(read_end, 1) if ready else b""
        finally:
            os.close(read_end)
            if not ready:
                os.kill(pid, signal.SIGKILL)
            os.waitpid(pid, 0)
        if ready and not answer:
            raise self._too_large("grounding them crashed")
        if not ready:
            raise self._too_large(f"grounding them did not finish within {limits.ground_s:g} s")
        if answer == b"\x03":
            gib = limits.memory_bytes / 2**30
            raise self._too_large(f"grounding them needs more than {gib:g} GiB")

    def _too_large(self, what: str) -> InputError:
        """Blamed on the first domain rules file (the others named)."""
        domain = self.rule_paths[1:] or self.rule_paths
        others = ", ".join(map(str, domain[1:]))
        rules = f"the belief rules (with {others})" if others else "the belief rules"
        return InputError(domain[0], f"{rules} are too large: {what}")

    def _rules_error(self, messages: list[str], exc: Exception) -> InputError:
        for message in messages:
            match = _CLINGO_POS.match(message.strip())
            if match:
                first = match.group("msg").strip().splitlines()[0]
                return InputError(
                    match.group("path"), first, int(match.group("line")), int(match.group("col"))
                )
        return InputError(self.rule_paths[-1], f"rules cannot be grounded: {exc}")

    # -- externals and solving ---------------------------------------------------------
    def set_believed(self, atom: Atom, value: bool) -> None:
        if value:
            self._believed.add(atom)
        else:
            self._believed.discard(atom)
        assert self._control is not None
        symbol = clingo.Function("believed", [self._vocabulary[atom]])
        self._control.assign_external(symbol, value)

    def decide(self, candidate: Atom | None = None) -> Decision:
        """Solve with ``candidate`` as the new evidence (or none: just recompute)."""
        assert self._control is not None
        control = self._control
        # The previous candidate is switched off only now, together with the new one and
        # the belief updates made since: one program update per change instead of two.
        if self._candidate is not None and self._candidate != candidate:
            control.assign_external(clingo.Function("candidate", [self._candidate]), False)
            self._candidate = None
        if candidate is not None and self._candidate is None:
            self._candidate = self._vocabulary[candidate]
            control.assign_external(clingo.Function("candidate", [self._candidate]), True)
        decision = Decision()
        shown: list[clingo.Symbol] = []
        models = [0]

        def on_model(model: clingo.Model) -> None:
            models[0] += 1
            if models[0] == 1:
                shown.extend(model.symbols(shown=True))

        with control.solve(on_model=on_model, async_=True) as handle:
            if not handle.wait(self.limits.solve_s):
                handle.cancel()
                raise self._too_large(f"a solve did not finish within {self.limits.solve_s:g} s")
            result = handle.get()
        if models[0] > 1:
            domain = self.rule_paths[1:] or self.rule_paths
            raise InputError(
                domain[0],
                "the belief rules have more than one answer set: they must be stratified "
                "(no choice rules, no cycles through negation)",
            )
        if not result.satisfiable:
            decision.satisfiable = False
            decision.reasons.append((None, "it violates an integrity constraint"))
            return decision
        atom_of = self._atom_of
        for symbol in shown:
            match decode(symbol):
                case Accepted():
                    decision.accepted = True
                case Rejected(obstacle=obstacle, reason=reason):
                    decision.reasons.append((atom_of(obstacle), reason))
                case Displaced(atom=atom):
                    decision.displaced.append(atom_of(atom))
                case Infer(atom=atom, premises=premises):
                    decision.inferred[atom_of(atom)] = _premises(premises)
                case Clash(atom=atom, other=other):
                    if other.type == clingo.SymbolType.Function and other.name == "group":
                        decision.clashes.append((atom_of(atom), f"group {other.arguments[0]}"))
                    else:
                        decision.clashes.append((atom_of(atom), atom_of(other)))
        return decision

    def _atom_of(self, symbol: clingo.Symbol) -> Atom:
        atom = self._atoms_of.get(symbol)
        if atom is None:
            atom = to_atom(symbol)
            self._atoms_of[symbol] = atom
        return atom


def _limit_memory(extra_bytes: int) -> None:
    """Limit this (child) process's address space to what it has plus ``extra_bytes``."""
    try:
        import resource

        with open("/proc/self/statm") as f:
            pages = int(f.read().split()[0])
        limit = pages * os.sysconf("SC_PAGE_SIZE") + extra_bytes
        resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
    except (ImportError, OSError, ValueError):
        pass
