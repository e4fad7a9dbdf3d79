"""Chronicles -> ASP: the generated part of the program clingo runs.

The static rules live in ``asp/qualitative.lp`` and ``asp/chronicles.lp``. For each
chronicle this module writes what is particular to it: which segments each point may sit
in (``adm``), which segment boundaries a pair of consecutive points may straddle
(``same``), the metric bounds (``within``) and the bindings of its variables (``bind``).
``docs/asp-encoding.md`` explains the encoding and why it grounds in linear size.

Gestalts are first reduced to conditions on single points and on consecutive pairs:
``hi(b)[pi, pj]`` puts every point from ``pi`` to ``pj`` in one valid H run of ``b``, so it
is the same as "``pk`` and ``pk+1`` share an H run of ``b``" for ``i <= k < j``; likewise
``rise(b)[pi, pj]`` puts ``pi`` in the L run a rising edge leaves, ``pj`` in the H run it
reaches, and every point between in that edge's span.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from functools import cache
from pathlib import Path

from ddp.recognizer.language import Chronicle, ChronicleSet
from ddp.recognizer.qualitative import TickParams

ASP_DIR = Path(__file__).with_name("asp")
STATIC_FILES = ("qualitative.lp", "chronicles.lp")


@cache
def static_program() -> str:
    """The chronicle-independent rules."""
    return "\n".join((ASP_DIR / name).read_text() for name in STATIC_FILES)


@cache
def generic_step_rules() -> str:
    """The step rules once, with the point index as a variable (``K`` to ``J = K + 1``).

    Fewer rules to ground than the written-out blocks, but recursive through negation
    and aggregates at the predicate level, so clingo's solver (not the grounder alone)
    settles the model. Cheaper for the small windows of online recognition.
    """
    text = (ASP_DIR / "step.lp").read_text()
    text = re.sub(r"\b(\w+)@K\(C, B, ", r"\1(C, B, K, ", text)
    text = re.sub(r"\b(\w+)@J\(C, B, ", r"\1(C, B, J, ", text)
    text = text.replace("@K", "K").replace("@J", "J")
    rules = []
    for chunk in re.split(r"(?<=\.)\n", text):
        lines = [ln for ln in chunk.splitlines() if ln.strip() and not ln.lstrip().startswith("%")]
        rule = "\n".join(lines).rstrip()
        if ":-" in rule:
            rules.append(rule[:-1] + ", step(C, K, J).")
    return "step(C, K, K+1) :- last(C, N), K = 0..N-1.\n" + "\n".join(rules) + "\n"


@cache
def step_rules(k: int) -> str:
    """The rules taking point ``k``'s pieces to point ``k + 1``'s (``asp/step.lp``, written out)."""
    return (ASP_DIR / "step.lp").read_text().replace("@K", str(k)).replace("@J", str(k + 1))


@dataclass(frozen=True)
class Channel:
    """A signal under one parameter set: what qualitative extraction runs on."""

    name: str
    signal: str
    params: TickParams


@dataclass(frozen=True)
class CompiledChronicle:
    chronicle: Chronicle
    channels: dict[str, Channel]  # signal -> channel
    bounds: tuple[tuple[int, int, int], ...]  # (i, j, D ticks): p_j - p_i <= D
    variables: tuple[str, ...]  # the binding's variables, in order (b(...) arguments)
    rules: str

    @property
    def name(self) -> str:
        return self.chronicle.name

    @property
    def points(self) -> tuple[str, ...]:
        return self.chronicle.points

    @property
    def max_min_duration(self) -> int:
        return max((ch.params.max_min for ch in self.channels.values()), default=1)


@dataclass(frozen=True)
class Program:
    """The compiled chronicles for one tick period."""

    dt_s: float
    chronicles: tuple[CompiledChronicle, ...]
    channels: tuple[Channel, ...]

    def generated(self) -> str:
        return "\n".join(c.rules for c in self.chronicles)

    def text(self, unrolled: bool = True) -> str:
        """Static rules plus the generated ones: run it with the facts of ``ddp qa --asp``.

        ``unrolled``: the step rules written out per point (stratified, linear grounding);
        otherwise once with the point as a variable (fewer rules, for small windows).
        """
        if not unrolled:
            static = static_program().replace(
                "piece0(C, B, S, E, Y) :-", "piece(C, B, 0, S, E, Y) :-"
            )
            static = static.replace("#defined form0/6.", "#defined form/7.")
            # small windows: plain joins of the intervals, no bucket index
            static = re.sub(r"^(ivb|indexed)\(.*$", "", static, flags=re.MULTILINE)
            generated = _drop_literals(self.generated(), ", ivb(")
            generated = re.sub(r"^indexed(_fact)?\(.*$", "", generated, flags=re.MULTILINE)
            return "\n".join([static, generic_step_rules(), generated])
        steps = max((len(c.points) for c in self.chronicles), default=1) - 1
        return "\n".join(
            [static_program(), *(step_rules(k) for k in range(steps)), self.generated()]
        )

    def channel_names(self) -> dict[tuple[str, TickParams], str]:
        return {(ch.signal, ch.params): ch.name for ch in self.channels}

    def by_name(self, name: str) -> CompiledChronicle:
        for c in self.chronicles:
            if c.name == name:
                return c
        raise KeyError(name)


def _drop_literals(text: str, opening: str) -> str:
    """``text`` without the literals that start with ``opening`` (balanced parentheses)."""
    out, i = [], 0
    while (j := text.find(opening, i)) >= 0:
        out.append(text[i:j])
        depth, k = 0, j + len(opening) - 1
        while True:
            depth += {"(": 1, ")": -1}.get(text[k], 0)
            k += 1
            if depth == 0:
                break
        i = k
    out.append(text[i:])
    return "".join(out)


def q(text: str) -> str:
    """An ASP string constant."""
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'


def channels_for(chronicles: ChronicleSet, dt_s: float) -> dict[tuple[str, TickParams], Channel]:
    """One channel per (signal, parameters) in use; named after the signal, numbered if needed."""
    keys: dict[tuple[str, TickParams], None] = {}
    for c in chronicles:
        for s in c.signals:
            keys.setdefault((s, c.tick_params(s, dt_s)), None)
    count: dict[str, int] = {}
    out = {}
    for signal, params in keys:
        count[signal] = count.get(signal, 0) + 1
        name = signal if count[signal] == 1 else f"{signal}/{count[signal]}"
        out[(signal, params)] = Channel(name, signal, params)
    return out


def compile_chronicles(chronicles: ChronicleSet, dt_s: float) -> Program:
    """Compile every chronicle for logs of period ``dt_s``."""
    chans = channels_for(chronicles, dt_s)
    compiled = tuple(_compile_one(c, chans, dt_s) for c in chronicles)
    return Program(dt_s, compiled, tuple(chans.values()))


def reduce_gestalts(
    c: Chronicle,
) -> tuple[list[dict[tuple[str, str], None]], list[dict[tuple[str, str], None]]]:
    """Per point the unary conditions ``(signal, kind)``; per pair (k, k+1) the shared keys."""
    order = {p: i for i, p in enumerate(c.points)}
    unary: list[dict[tuple[str, str], None]] = [{} for _ in c.points]
    pair: list[dict[tuple[str, str], None]] = [{} for _ in c.points[:-1]]
    for g in c.gestalts:
        i, j = order[g.start], order[g.end]
        for it in g.items:
            s = it.signal
            if it.kind in ("hi", "lo"):
                key = "h" if it.kind == "hi" else "l"
                for k in range(i, j + 1):
                    unary[k][(s, key)] = None
            else:
                span, first, second = (
                    ("rs", "rl", "rh") if it.kind == "rise" else ("fs", "fh", "fl")
                )
                key = span
                unary[i][(s, first)] = None
                unary[j][(s, second)] = None
                for k in range(i + 1, j):
                    unary[k][(s, span)] = None
            for k in range(i, j):
                pair[k][(s, key)] = None
    return unary, pair


_FAMILY_ORDER = {"rl": 0, "rh": 0, "fh": 0, "fl": 0, "rs": 1, "fs": 1, "h": 2, "l": 2}
# The unary kinds whose interval ids a pair key (signal, key) is read from.
KEY_OF = {
    "h": "h",
    "l": "l",
    "rs": "rs",
    "rl": "rs",
    "rh": "rs",
    "fs": "fs",
    "fh": "fs",
    "fl": "fs",
}


def _compile_one(
    c: Chronicle, chans: dict[tuple[str, TickParams], Channel], dt_s: float
) -> CompiledChronicle:
    name = q(c.name)
    used = {s: chans[(s, c.tick_params(s, dt_s))] for s in c.signals}
    order = {p: i for i, p in enumerate(c.points)}
    unary, pair = reduce_gestalts(c)
    variables = tuple(dict.fromkeys(v for h in c.holds for v in h.variables))
    bterm = f"b({', '.join(_var(v) for v in variables)})" if variables else "u"
    bounds = tuple((order[b.start], order[b.end], b.ticks(dt_s)) for b in c.bounds)

    lines = [
        f"% --- chronicle {c.name}: points "
        + " < ".join(f"{p}={i}" for i, p in enumerate(c.points))
    ]
    for g in c.gestalts:
        lines.append(f"%   [{g.start}, {g.end}] " + ", ".join(str(it) for it in g.items))
    for b in c.bounds:
        lines.append(f"%   within {b.end} - {b.start} <= {b.seconds:g}s")
    lines.append(f"last({name}, {len(c.points) - 1}).")
    for i, j, d in bounds:
        lines.append(
            f"within({name}, {i}, {j}, {d}).   % {c.points[j]} - {c.points[i]} <= {d} ticks"
        )
    if c.holds:
        body = ", ".join(f"fint(_, {q(h.predicate)}, {_args(h.args)}, _, _)" for h in c.holds)
        lines.append(f"bind({name}, {bterm}) :- {body}.")
    else:
        lines.append(f"bind({name}, u).")
    lines.append("% where each point may lie: the intersection of one interval per condition")
    indexed: dict[str, None] = {}
    for k, p in enumerate(c.points):
        conds = sorted(unary[k], key=lambda sk: _FAMILY_ORDER[sk[1]])
        fams = [f"{kind}({q(used[s].name)})" for s, kind in conds]
        ids: dict[tuple[str, str], str] = {}
        for n, (s, kind) in enumerate(conds):
            ids.setdefault((s, KEY_OF[kind]), f"R{n}")
        for h in c.holds:
            if order[h.point] == k:
                fams.append(f"fact({q(h.predicate)}, {_args(h.args)})")
        if not fams:
            fams = ["all"]
        xin = [ids[key] for key in pair[k - 1]] if k > 0 else []
        xout = [ids[key] for key in pair[k]] if k < len(c.points) - 1 else []
        body = [f"bind({name}, {bterm})"]
        for n, fam in enumerate(fams):
            # the first interval binds the bucket; the others are looked up in it
            if n > 0:
                body.append(f"ivb({fam}, R{n}, Bk)")
            body.append(f"ivl({fam}, R{n}, S{n}, E{n})")
            if n == 0 and len(fams) > 1:
                body.append(f"ivb({fam}, R{n}, Bk)")
            if len(fams) > 1:
                indexed[fam] = None
        lo, hi = "S0", "E0"
        for n in range(1, len(fams)):
            body.append(f"S{n}x = ({lo}+S{n}+|{lo}-S{n}|)/2, E{n}x = ({hi}+E{n}-|{hi}-E{n}|)/2")
            lo, hi = f"S{n}x", f"E{n}x"
        if len(fams) > 1:
            body.append(f"{lo} <= {hi}")
        head = f"adm({name}, {bterm}, {k}, {lo}, {hi}, x({', '.join(xin)}), x({', '.join(xout)}))"
        lines.append(f"% {p}: " + (", ".join(fams)))
        lines.append(f"{head} :-\n    " + ", ".join(body) + ".")
    for fam in indexed:
        if fam.startswith("fact("):
            lines.append(f"indexed_fact({fam[5:].split(',')[0]}).")
        else:
            lines.append(f"indexed({fam}).")
    return CompiledChronicle(c, used, bounds, variables, "\n".join(lines) + "\n")


def _var(v: str) -> str:
    return "V_" + v[1:]


def _args(args: tuple[str, ...]) -> str:
    terms = [_var(a) if a.startswith("?") else q(a) for a in args]
    return "(" + ", ".join(terms) + ("," if len(terms) == 1 else "") + ")"
