"""Chronicles -> ASP: the generated part of the program clingo runs.

The static rules live in ``asp/*.lp`` as clingo program parts (:mod:`asp_parts`): ``base``,
one part per interval family, the bucket ``index`` and ``step(k, j)``. For each chronicle
this module writes what is particular to it: where each point may lie (``adm``: the
intersection of one interval per condition, tagged with the runs and edges it shares with
its neighbours), the metric bounds (``within``) and the bindings of its variables
(``bind``); :meth:`Program.parts` says which parts, with which arguments, complete it.
``docs/asp-encoding.md`` explains the encoding and why it grounds in linear size.

Gestalts are first reduced to conditions on single points and on consecutive pairs:
``hi(b)[pi, pj]`` puts every point from ``pi`` to ``pj`` in one valid H run of ``b``, so it
is the same as "``pk`` and ``pk+1`` share an H run of ``b``" for ``i <= k < j``; likewise
``rise(b)[pi, pj]`` puts ``pi`` in the L run a rising edge leaves, ``pj`` in the H run it
reaches, and every point between in that edge's span.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

from ddp.recognizer import asp_parts
from ddp.recognizer.asp_parts import Instance, number, variable
from ddp.recognizer.language import Chronicle, ChronicleSet, occurs_predicate
from ddp.recognizer.qualitative import TickParams

# The interval families (program parts of asp/qualitative.lp), in the order they are loaded.
FAMILIES = ("h", "l", "rs", "rl", "rh", "fs", "fh", "fl", "nh", "nl", "nr", "nf", "fact", "all")
# The family of an absence ``no K(S)``: the gaps between K's runs (hi, lo) or edges (rise,
# fall; an edge counts at the tick it reaches its new level), as intervals.
ABSENCE = {"hi": "nh", "lo": "nl", "rise": "nr", "fall": "nf"}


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
    rules: str  # its generated rules, intersections joined through the bucket index
    direct_rules: str  # the same rules, intersections joined directly (small windows)
    families: frozenset[str]  # the interval families its points lie in
    gaps: tuple[int, ...] = ()  # per step k -> k+1 the least p_k+1 - p_k (ticks)
    # with choices (``or``): its conjunctive variants, each compiled under its own ASP name
    # ``"NAME|i"`` (rules included in ``rules``); () for a conjunctive chronicle
    variants: tuple[CompiledChronicle, ...] = ()

    @property
    def name(self) -> str:
        return self.chronicle.name

    @property
    def conjunctive(self) -> tuple[CompiledChronicle, ...]:
        """The conjunctive chronicles it stands for: its variants, or itself."""
        return self.variants or (self,)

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

    def generated(self, indexed: bool = True) -> str:
        """The chronicle-specific rules (``indexed``: joined through the bucket index)."""
        return "\n".join(c.rules if indexed else c.direct_rules for c in self.chronicles)

    def parts(self, unrolled: bool = True) -> list[Instance]:
        """The program parts of ``asp/*.lp`` the program is made of, with their arguments.

        ``unrolled``: the step part once per step, with the point indices as numbers
        (stratified: clingo's grounder computes the model, in time linear in the log), and
        the bucket index; for long logs. Otherwise the step part once with variables and no
        index: fewer rules to ground, for the small windows of online recognition.
        """
        used = {f for c in self.chronicles for f in c.families}
        out: list[Instance] = [("base", ()), *((f, ()) for f in FAMILIES if f in used)]
        if unrolled:
            out.append(("index", ()))
            out += [("step", (number(k), number(k + 1))) for k in range(self.steps)]
        else:
            out.append(("step", (variable("K"), variable("J"))))
        return out

    @property
    def steps(self) -> int:
        """The number of steps of its longest chronicle."""
        return max((len(c.points) for c in self.chronicles), default=1) - 1

    def text(self, unrolled: bool = True) -> str:
        """The program as text, all in ``base``: run it with the facts of ``ddp qa --asp``.

        For plain clingo it also has what ddp does in Python: with alternatives, the part
        ``merge`` (``asp/merge.lp``: the variants' pieces merged into ``occurrence`` and
        ``witness``) and ``dated``; with ``occurs NAME``, the rules that make NAME's
        occurrences the one-tick fact intervals ``occurs NAME`` (:meth:`plain_rules`)."""
        instances = self.parts(unrolled)
        if any(c.variants for c in self.chronicles):
            instances.append(("merge", ()))
        text = asp_parts.text(instances) + "\n" + self.generated(indexed=unrolled)
        return text + self.plain_rules()

    def plain_rules(self) -> str:
        """``dated(C, P)`` for the chronicles with alternatives, and for every chronicle
        an ``occurs NAME`` names, ``fint(occ(NAME, R), "occurs NAME", (), R, R)`` at each of
        its recognition ticks ``R`` (the layers ddp recognizes in turn, in one program)."""
        lines = []
        for c in self.chronicles:
            if c.variants:
                dated = c.points.index(c.chronicle.dated_at)
                lines.append(f"dated({q(c.name)}, {dated}).   % {c.chronicle.dated_at}")
        named = {h.occurs for c in self.chronicles for h in c.chronicle.occurs}
        for c in self.chronicles:
            if c.name in named:
                pred = q(occurs_predicate(c.name))
                lines.append(
                    f"fint(occ({q(c.name)}, R), {pred}, (), R, R) :- occurrence({q(c.name)}, _, R)."
                )
        if not lines:
            return ""
        head = "% --- for plain clingo: what ddp does in Python (dates of merged variants, occurs)"
        return "\n".join([head, *lines]) + "\n"

    @cached_property
    def absences(self) -> dict[str, frozenset[str]]:
        """Per channel name the gap families (``nh``, ``nl``, ``nr``, ``nf``) its absences
        use: the facts ``nohi`` … ``nofall`` the program needs."""
        out: dict[str, set[str]] = {}
        for cc in self.chronicles:
            for it in cc.chronicle.all_items:
                if it.negated:
                    out.setdefault(cc.channels[it.signal].name, set()).add(ABSENCE[it.kind])
        return {k: frozenset(v) for k, v in out.items()}

    def channel_names(self) -> dict[tuple[str, TickParams], str]:
        return {(ch.signal, ch.params): ch.name for ch in self.channels}

    def by_name(self, name: str) -> CompiledChronicle:
        for c in self.chronicles:
            if c.name == name:
                return c
        raise KeyError(name)


def q(text: str) -> str:
    """An ASP string constant (backslash, quote and newline escaped as clingo reads them).

    >>> print(q('a "b"\\nc'))
    "a \\"b\\"\\nc"
    """
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'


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
            if it.negated:  # every point from i to j in one gap, like hi
                key = ABSENCE[it.kind]
                for k in range(i, j + 1):
                    unary[k][(s, key)] = None
            elif it.kind in ("hi", "lo"):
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


FAMILY_ORDER = {"rl": 0, "rh": 0, "fh": 0, "fl": 0, "rs": 1, "fs": 1, "h": 2, "l": 2}
FAMILY_ORDER.update({"nh": 3, "nl": 3, "nr": 3, "nf": 3})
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
    "nh": "nh",
    "nl": "nl",
    "nr": "nr",
    "nf": "nf",
}


def variant_name(name: str, i: int) -> str:
    """The ASP name of variant ``i`` (from 1) of chronicle ``name``: ``"NAME|i"`` (no
    chronicle name has a ``|``)."""
    return f"{name}|{i}"


def _compile_one(
    c: Chronicle, chans: dict[tuple[str, TickParams], Channel], dt_s: float
) -> CompiledChronicle:
    """A chronicle; with choices, one conjunctive variant each, under its own ASP name,
    and ``variant(V, C, I)`` facts saying whose variant ``V`` is (``asp/chronicles.lp``)."""
    if not c.choices:
        return _compile_conjunctive(c, chans, dt_s, c.name)
    variants = tuple(
        _compile_conjunctive(v, chans, dt_s, variant_name(c.name, i))
        for i, v in enumerate(c.variants(), 1)
    )
    head = [
        f"% === chronicle {c.name}: {len(variants)} conjunctive variants, one per pick of "
        "an alternative of each choice ("
        + "; ".join(f"[{ch.start}, {ch.end}] {ch}" for ch in c.choices)
        + "); ddp merges their recognition pieces (vpiece) into occurrences"
    ]
    head += [
        f"variant({q(variant_name(c.name, i))}, {q(c.name)}, {i})."
        for i in range(1, len(variants) + 1)
    ]
    text = "\n".join(head) + "\n"
    channels = {s: chans[(s, c.tick_params(s, dt_s))] for s in c.signals}
    return CompiledChronicle(
        c,
        channels,
        variants[0].bounds,
        variants[0].variables,
        text + "".join(v.rules for v in variants),
        text + "".join(v.direct_rules for v in variants),
        frozenset(f for v in variants for f in v.families),
        c.gaps(dt_s),
        variants,
    )


def _compile_conjunctive(
    c: Chronicle, chans: dict[tuple[str, TickParams], Channel], dt_s: float, asp_name: str
) -> CompiledChronicle:
    name = q(asp_name)
    used = {s: chans[(s, c.tick_params(s, dt_s))] for s in c.signals}
    order = {p: i for i, p in enumerate(c.points)}
    unary, pair = reduce_gestalts(c)
    variables = tuple(dict.fromkeys(v for h in c.holds for v in h.variables))
    bterm = f"b({', '.join(_var(v) for v in variables)})" if variables else "u"
    bounds = tuple((order[b.start], order[b.end], b.ticks(dt_s)) for b in c.bounds)

    lines = [
        f"% --- chronicle {asp_name}: points "
        + " < ".join(f"{p}={i}" for i, p in enumerate(c.points))
    ]
    for g in c.gestalts:
        lines.append(f"%   [{g.start}, {g.end}] " + ", ".join(str(it) for it in g.items))
    for b in c.bounds:
        lines.append(f"%   within {b.end} - {b.start} <= {b.seconds:g}s")
    for b in c.lower_bounds:
        lines.append(f"%   within {b.seconds:g}s <= {b.end} - {b.start}")
    lines.append(f"last({name}, {len(c.points) - 1}).")
    for k, g in enumerate(c.gaps(dt_s)):
        lines.append(f"gap({name}, {k}, {g}).   % {c.points[k + 1]} - {c.points[k]} >= {g}")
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
    indexed_lines, direct_lines = list(lines), list(lines)
    indexed: dict[str, str] = {}  # family -> its indexed(...) or indexed_fact(...) fact
    families: set[str] = set()
    for k, p in enumerate(c.points):
        conds = sorted(unary[k], key=lambda sk: FAMILY_ORDER[sk[1]])
        fams = [f"{kind}({q(used[s].name)})" for s, kind in conds]
        index_facts = [f"indexed({fam})." for fam in fams]
        families.update(kind for _, kind in conds)
        ids: dict[tuple[str, str], str] = {}
        for n, (s, kind) in enumerate(conds):
            ids.setdefault((s, KEY_OF[kind]), f"R{n}")
        for h in c.holds:
            if order[h.point] == k:
                fams.append(f"fact({q(h.predicate)}, {_args(h.args)})")
                index_facts.append(f"indexed_fact({q(h.predicate)}).")
                families.add("fact")
        if not fams:
            fams = ["all"]
            families.add("all")
        xin = [ids[key] for key in pair[k - 1]] if k > 0 else []
        xout = [ids[key] for key in pair[k]] if k < len(c.points) - 1 else []
        for rules, index in ((indexed_lines, True), (direct_lines, False)):
            rules.append(f"% {p}: " + (", ".join(fams)))
            lo, hi, body = _intersection(fams, index)
            head = (
                f"adm({name}, {bterm}, {k}, {lo}, {hi}, x({', '.join(xin)}), x({', '.join(xout)}))"
            )
            rules.append(f"{head} :-\n    " + ", ".join([f"bind({name}, {bterm})", *body]) + ".")
        if len(fams) > 1:
            indexed.update(zip(fams, index_facts, strict=True))
    indexed_lines += indexed.values()
    return CompiledChronicle(
        c,
        used,
        bounds,
        variables,
        "\n".join(indexed_lines) + "\n",
        "\n".join(direct_lines) + "\n",
        frozenset(families),
        c.gaps(dt_s),
    )


def _intersection(fams: list[str], indexed: bool) -> tuple[str, str, list[str]]:
    """The body literals taking one interval of each family and their intersection's first
    and last tick; ``indexed``: the first interval binds a bucket and the others are looked
    up in it (``ivb``, part ``index`` of ``asp/qualitative.lp``)."""
    body = []
    for n, fam in enumerate(fams):
        if indexed and n > 0:
            body.append(f"ivb({fam}, R{n}, Bk)")
        body.append(f"ivl({fam}, R{n}, S{n}, E{n})")
        if indexed and n == 0 and len(fams) > 1:
            body.append(f"ivb({fam}, R{n}, Bk)")
    lo, hi = "S0", "E0"
    for n in range(1, len(fams)):
        body.append(f"S{n}x = ({lo}+S{n}+|{lo}-S{n}|)/2, E{n}x = ({hi}+E{n}-|{hi}-E{n}|)/2")
        lo, hi = f"S{n}x", f"E{n}x"
    if len(fams) > 1:
        body.append(f"{lo} <= {hi}")
    return lo, hi, body


def _var(v: str) -> str:
    return "V_" + v[1:]


def _args(args: tuple[str, ...]) -> str:
    terms = [_var(a) if a.startswith("?") else q(a) for a in args]
    return "(" + ", ".join(terms) + ("," if len(terms) == 1 else "") + ")"
