"""DD&P's own PDDL reader: a domain and a problem to a checked ``Task``, errors located.

It accepts the language Fast Downward's translator accepts (and refuses what it refuses:
a problem for another domain, an object declared twice, an undeclared predicate), and
says what is wrong in the words of the file, at its position::

    problem.pddl:3:23: unknown predicate 'carying' (did you mean 'carrying'?)

It does not depend on unified-planning (which cannot read some IPC domains, and takes
seconds to import), so ``ddp plan`` can read, plan with Fast Downward and validate
(``ddp.planning.simulator``) without it.
"""

from __future__ import annotations

import difflib
from pathlib import Path

from ddp.errors import InputError
from ddp.planning.pddl_task import (
    Action,
    And,
    AndEffect,
    Atom,
    Axiom,
    Condition,
    Effect,
    Equal,
    ForallEffect,
    Imply,
    Increase,
    Literal,
    Not,
    Or,
    Param,
    Quantified,
    Task,
    When,
)
from ddp.planning.sexpr import Group, Node, Word, read_forms

_LOGIC = ("and", "or", "not", "imply", "forall", "exists")


def _suggest(name: str, known: object) -> str:
    close = difflib.get_close_matches(name, list(known), n=1, cutoff=0.6)  # type: ignore[arg-type]
    return f" (did you mean '{close[0]}'?)" if close else ""


class _Reader:
    """Reads one file's forms; every error names this file and a position in it."""

    def __init__(self, path: Path) -> None:
        self.path = path

    def error(self, node: Node, message: str) -> InputError:
        return InputError(self.path, message, node.line, node.col)

    def group(self, node: Node, what: str) -> Group:
        if not isinstance(node, Group):
            raise self.error(node, f"expected {what} in parentheses, found '{node.text}'")
        return node

    def word(self, node: Node, what: str) -> Word:
        if not isinstance(node, Word):
            raise self.error(node, f"expected {what}, found a parenthesized list")
        return node

    def define(self, kind: str) -> tuple[Word, list[Group]]:
        """The name and the sections of ``(define (KIND NAME) SECTION...)``."""
        forms = read_forms(self.path)
        top = forms[0]
        if not isinstance(top, Group) or top.head() != "define" or len(top.items) < 2:
            raise self.error(top, f"expected '(define ({kind} NAME) ...)'")
        if len(forms) > 1:
            raise self.error(forms[1], "text after the end of the '(define ...)'")
        header = self.group(top.items[1], f"({kind} NAME)")
        if header.head() != kind:
            found = header.head() or "?"
            raise self.error(header, f"expected '({kind} NAME)', found '({found} ...)'")
        if len(header.items) != 2 or not isinstance(header.items[1], Word):
            raise self.error(header, f"expected '({kind} NAME)' with one name")
        sections = [self.group(s, "a section like (:init ...)") for s in top.items[2:]]
        for section in sections:
            if not section.head().startswith(":"):
                raise self.error(
                    section,
                    f"expected a section like (:init ...), found '({section.head() or '...'}'",
                )
        return header.items[1], sections

    def typed_list(
        self, items: tuple[Node, ...], types: dict[str, set[str]] | None, *, variables: bool
    ) -> list[tuple[Word, tuple[str, ...]]]:
        """``a b - t ?c - (either t u) d``: (name, types) pairs, ``object`` by default;
        types checked against ``types`` (None: any name is a type, for ``:types``)."""
        out: list[tuple[Word, tuple[str, ...]]] = []
        pending: list[Word] = []
        index = 0
        while index < len(items):
            item = items[index]
            if isinstance(item, Word) and item.text == "-":
                if index + 1 == len(items):
                    raise self.error(item, "a type is missing after '-'")
                kind = self.type_names(items[index + 1], types)
                out.extend((name, kind) for name in pending)
                pending = []
                index += 2
                continue
            name = self.word(item, "a name")
            if variables and not name.text.startswith("?"):
                raise self.error(name, f"expected a variable (?name), found '{name.text}'")
            if not variables and name.text.startswith("?"):
                raise self.error(name, f"expected a name, found the variable '{name.text}'")
            pending.append(name)
            index += 1
        out.extend((name, ("object",)) for name in pending)
        return out

    def type_names(self, node: Node, types: dict[str, set[str]] | None) -> tuple[str, ...]:
        if isinstance(node, Group):
            if node.head() != "either" or len(node.items) < 2:
                raise self.error(node, "expected a type name or '(either TYPE ...)'")
            words = [self.word(n, "a type name") for n in node.items[1:]]
        else:
            words = [node]
        for word in words:
            if types is not None and word.text not in types:
                raise self.error(word, f"unknown type '{word.text}'{_suggest(word.text, types)}")
        return tuple(w.text for w in words)


class _DomainReader(_Reader):
    def __init__(self, path: Path) -> None:
        super().__init__(path)
        name, sections = self.define("domain")
        self.name = name.text
        self.types: dict[str, set[str]] = {"object": set()}
        self.type_words: dict[str, Word] = {}
        self.constants: dict[str, tuple[str, ...]] = {}
        self.constant_words: dict[str, Word] = {}
        self.predicates: dict[str, int] = {"=": 2}
        self.predicate_words: dict[str, Word] = {}
        self.functions: dict[str, int] = {}
        self.derived: set[str] = set()
        bodies: list[Group] = []
        for section in sections:
            head = section.head()
            if head == ":types":
                self.read_types(section)
            elif head == ":constants":
                for word, kind in self.typed_list(section.items[1:], self.types, variables=False):
                    self.declare(self.constants, self.constant_words, word, kind, "constant")
            elif head == ":predicates":
                for entry in section.items[1:]:
                    self.declare_predicate(self.group(entry, "a predicate (name ?x ...)"))
            elif head == ":functions":
                self.read_functions(section)
            elif head == ":derived":
                if len(section.items) != 3:
                    raise self.error(section, "expected '(:derived (pred ?x ...) CONDITION)'")
                head_group = self.group(section.items[1], "the derived predicate (pred ?x ...)")
                self.derived.add(self.declare_predicate(head_group, derived=True))
                bodies.append(section)
            elif head == ":action":
                bodies.append(section)
            elif head != ":requirements":
                raise self.error(section, f"unknown section '{head}' in a domain")
        self.supertypes = self.type_closure()
        self.actions: dict[str, Action] = {}
        self.axioms: list[Axiom] = []
        action_words: dict[str, Word] = {}
        for body in bodies:
            if body.head() == ":action":
                action = self.read_action(body)
                word = body.items[1]
                if action.name in self.actions:
                    first = action_words[action.name]
                    raise self.error(
                        word,
                        f"action '{action.name}' defined twice (first at {first.line}:{first.col})",
                    )
                self.actions[action.name] = action
                action_words[action.name] = word  # type: ignore[assignment]
            else:
                self.axioms.append(self.read_axiom(body))

    def declare(
        self, table: dict, words: dict[str, Word], word: Word, value: object, kind: str
    ) -> None:
        if word.text in table:
            first = words.get(word.text)
            where = f" (first at {first.line}:{first.col})" if first else ""
            raise self.error(word, f"{kind} '{word.text}' declared twice{where}")
        table[word.text] = value
        words[word.text] = word

    def read_types(self, section: Group) -> None:
        for word, parents in self.typed_list(section.items[1:], None, variables=False):
            if word.text == "object" and parents == ("object",):
                continue
            self.types.setdefault(word.text, set()).update(parents)
            self.type_words.setdefault(word.text, word)
            for parent in parents:
                self.types.setdefault(parent, set() if parent == "object" else {"object"})
        for name, parents in self.types.items():
            if name != "object" and not parents:
                parents.add("object")

    def type_closure(self) -> dict[str, frozenset[str]]:
        """Each type with all its ancestors; ``InputError`` at a type that is its own ancestor."""
        closure: dict[str, frozenset[str]] = {}

        def visit(name: str, path: list[str]) -> frozenset[str]:
            if name in closure:
                return closure[name]
            if name in path:
                cycle = " - ".join([*path[path.index(name) :], name])
                raise self.error(self.type_words[name], f"type cycle: {cycle}")
            ancestors = {name, "object"}
            for parent in self.types[name]:
                ancestors |= visit(parent, [*path, name])
            closure[name] = frozenset(ancestors)
            return closure[name]

        for name in self.types:
            visit(name, [])
        return closure

    def declare_predicate(self, entry: Group, derived: bool = False) -> str:
        if not entry.items:
            raise self.error(entry, "a predicate needs a name")
        word = self.word(entry.items[0], "a predicate name")
        params = self.typed_list(entry.items[1:], self.types, variables=True)
        if derived and word.text in self.predicates:
            if self.predicates[word.text] != len(params):
                raise self.error(word, f"derived predicate '{word.text}' with another arity")
            return word.text
        if word.text == "=":
            raise self.error(word, "'=' is built in (equality), not a predicate to declare")
        self.declare(self.predicates, self.predicate_words, word, len(params), "predicate")
        return word.text

    def read_functions(self, section: Group) -> None:
        items = list(section.items[1:])
        index = 0
        while index < len(items):
            entry = self.group(items[index], "a function (name ?x ...)")
            index += 1
            if index < len(items) and isinstance(items[index], Word) and items[index].text == "-":
                if index + 1 >= len(items):
                    raise self.error(items[index], "a type is missing after '-'")
                kind = self.word(items[index + 1], "a function type")
                if kind.text not in ("number", "int"):
                    raise self.error(
                        kind, f"unsupported function type '{kind.text}' (only 'number')"
                    )
                index += 2
            if not entry.items:
                raise self.error(entry, "a function needs a name")
            word = self.word(entry.items[0], "a function name")
            params = self.typed_list(entry.items[1:], self.types, variables=True)
            self.declare(self.functions, {}, word, len(params), "function")

    def params(self, node: Node) -> tuple[Param, ...]:
        group = self.group(node, "parameters (?x - type ...)")
        seen: dict[str, Word] = {}
        params = []
        for word, kind in self.typed_list(group.items, self.types, variables=True):
            if word.text in seen:
                raise self.error(word, f"parameter '{word.text}' declared twice")
            seen[word.text] = word
            params.append(Param(word.text, kind))
        return tuple(params)

    def read_action(self, section: Group) -> Action:
        items = section.items
        if len(items) < 2:
            raise self.error(section, "an action needs a name")
        name = self.word(items[1], "an action name")
        fields: dict[str, Node] = {}
        index = 2
        while index < len(items):
            key = self.word(items[index], "a key (:parameters, :precondition, :effect)")
            if key.text not in (":parameters", ":precondition", ":effect"):
                raise self.error(key, f"unknown key '{key.text}' in action '{name.text}'")
            if index + 1 >= len(items):
                raise self.error(key, f"'{key.text}' has no value")
            fields[key.text] = items[index + 1]
            index += 2
        params = self.params(fields[":parameters"]) if ":parameters" in fields else ()
        terms = Terms(self, self.constants, {p.name for p in params})
        precondition: Condition = And(())
        if ":precondition" in fields:
            precondition = terms.condition(self.group(fields[":precondition"], "a precondition"))
        effect: Effect = AndEffect(())
        if ":effect" in fields:
            effect = terms.effect(self.group(fields[":effect"], "an effect"))
        return Action(name.text, params, precondition, effect)

    def read_axiom(self, section: Group) -> Axiom:
        head = section.items[1]
        assert isinstance(head, Group)
        pred = head.items[0].text  # type: ignore[union-attr]
        params = self.params(Group(head.items[1:], head.line, head.col))
        terms = Terms(self, self.constants, {p.name for p in params})
        return Axiom(pred, params, terms.condition(self.group(section.items[2], "a condition")))


class Terms:
    """Conditions and effects in a scope: the variables bound there and the known objects."""

    def __init__(self, reader: _Reader, objects: dict, variables: set[str]) -> None:
        self.reader = reader
        self.objects = objects
        self.variables = variables
        self.domain: _DomainReader = reader if isinstance(reader, _DomainReader) else reader.domain  # type: ignore[attr-defined]

    def within(self, params: tuple[Param, ...]) -> Terms:
        return Terms(self.reader, self.objects, self.variables | {p.name for p in params})

    def term(self, node: Node) -> str:
        word = self.reader.word(node, "a variable or an object")
        if word.text.startswith("?"):
            if word.text not in self.variables:
                hint = _suggest(word.text, self.variables)
                raise self.reader.error(word, f"unknown variable '{word.text}'{hint}")
        elif word.text not in self.objects:
            raise self.reader.error(
                word, f"unknown object '{word.text}'{_suggest(word.text, self.objects)}"
            )
        return word.text

    def atom(self, group: Group, in_effect: bool = False) -> Atom:
        if not group.items:
            raise self.reader.error(group, "an empty '()' where an atom was expected")
        word = self.reader.word(group.items[0], "a predicate name")
        name, domain = word.text, self.domain
        args = tuple(self.term(n) for n in group.items[1:])
        if name in domain.predicates:
            arity = domain.predicates[name]
            if in_effect and (name in domain.derived or name == "="):
                raise self.reader.error(word, f"'{name}' cannot be changed by an effect (derived)")
            if arity != len(args):
                raise self.reader.error(
                    group, f"predicate '{name}' takes {arity} arguments, not {len(args)}"
                )
            return Atom(name, args)
        if name in domain.types and not in_effect and len(args) == 1:
            return Atom(name, args, is_type=True)
        known = [p for p in domain.predicates if p != "="]
        raise self.reader.error(word, f"unknown predicate '{name}'{_suggest(name, known)}")

    def condition(self, group: Group) -> Condition:
        if not group.items:
            return And(())
        head = group.head()
        args = group.items[1:]
        if head in ("and", "or"):
            parts = tuple(self.condition(self.reader.group(a, "a condition")) for a in args)
            return And(parts) if head == "and" else Or(parts)
        if head in ("not", "imply"):
            count = 1 if head == "not" else 2
            if len(args) != count:
                raise self.reader.error(
                    group, f"'{head}' takes {count} argument(s), not {len(args)}"
                )
            parts = tuple(self.condition(self.reader.group(a, "a condition")) for a in args)
            return Not(parts[0]) if head == "not" else Imply(parts[0], parts[1])
        if head in ("forall", "exists"):
            if len(args) != 2:
                raise self.reader.error(group, f"'{head}' takes (VARIABLES) and a condition")
            params = self.domain.params(args[0])
            body = self.within(params).condition(self.reader.group(args[1], "a condition"))
            return Quantified(head == "forall", params, body)
        if head == "=":
            if len(args) != 2:
                raise self.reader.error(group, f"'=' takes 2 arguments, not {len(args)}")
            if any(isinstance(a, Group) for a in args):
                raise self.reader.error(
                    group, "numeric conditions are not supported (Fast Downward has none)"
                )
            return Equal(self.term(args[0]), self.term(args[1]))
        if head in ("<", ">", "<=", ">="):
            raise self.reader.error(
                group, "numeric conditions are not supported (Fast Downward has none)"
            )
        return self.atom(group)

    def effect(self, group: Group) -> Effect:
        head = group.head()
        args = group.items[1:]
        if not group.items or head == "and":
            return AndEffect(tuple(self.effect(self.reader.group(a, "an effect")) for a in args))
        if head == "forall":
            if len(args) != 2:
                raise self.reader.error(group, "'forall' takes (VARIABLES) and an effect")
            params = self.domain.params(args[0])
            return ForallEffect(
                params, self.within(params).effect(self.reader.group(args[1], "an effect"))
            )
        if head == "when":
            if len(args) != 2:
                raise self.reader.error(group, "'when' takes a condition and an effect")
            condition = self.condition(self.reader.group(args[0], "a condition"))
            return When(condition, self.effect(self.reader.group(args[1], "an effect")))
        if head == "not":
            if len(args) != 1:
                raise self.reader.error(group, f"'not' takes 1 argument, not {len(args)}")
            return Literal(self.atom(self.reader.group(args[0], "an atom"), in_effect=True), False)
        if head in ("increase", "decrease", "assign", "scale-up", "scale-down"):
            return self.increase(group)
        return Literal(self.atom(group, in_effect=True), True)

    def increase(self, group: Group) -> Increase:
        head = group.head()
        args = group.items[1:]
        target = args[0] if args else group
        if (
            head != "increase"
            or len(args) != 2
            or not (
                isinstance(target, Group)
                and target.head() == "total-cost"
                and len(target.items) == 1
            )
        ):
            raise self.reader.error(
                group,
                f"'({head} ...)' is not supported: numeric effects are only "
                "(increase (total-cost) N) (action costs)",
            )
        if "total-cost" not in self.domain.functions:
            raise self.reader.error(target, "'total-cost' is not declared in (:functions ...)")
        amount = args[1]
        if isinstance(amount, Word):
            if not amount.text.isdigit():
                raise self.reader.error(
                    amount, f"a cost must be a natural number, not '{amount.text}'"
                )
            return Increase(int(amount.text))
        return Increase(self.function_term(amount))

    def function_term(self, group: Group) -> tuple[str, ...]:
        if not group.items:
            raise self.reader.error(group, "an empty '()' where a function was expected")
        word = self.reader.word(group.items[0], "a function name")
        functions = self.domain.functions
        if word.text not in functions:
            raise self.reader.error(
                word, f"unknown function '{word.text}'{_suggest(word.text, functions)}"
            )
        args = tuple(self.term(n) for n in group.items[1:])
        if functions[word.text] != len(args):
            raise self.reader.error(
                group,
                f"function '{word.text}' takes {functions[word.text]} arguments, not {len(args)}",
            )
        return (word.text, *args)


class _ProblemReader(_Reader):
    def __init__(self, path: Path, domain: _DomainReader) -> None:
        super().__init__(path)
        self.domain = domain
        name, sections = self.define("problem")
        self.name = name.text
        objects = dict(domain.constants)
        words = dict(domain.constant_words)
        by_head = {}
        for section in sections:
            head = section.head()
            if head not in (":domain", ":requirements", ":objects", ":init", ":goal", ":metric"):
                raise self.error(section, f"unknown section '{head}' in a problem")
            by_head[head] = section
        named = by_head.get(":domain")
        if named is not None:
            word = self.word(named.items[1] if len(named.items) == 2 else named, "(:domain NAME)")
            if word.text != domain.name:
                raise self.error(
                    word,
                    f"the problem is for domain '{word.text}', the domain file defines '{domain.name}'",
                )
        if ":objects" in by_head:
            for word, kind in self.typed_list(
                by_head[":objects"].items[1:], domain.types, variables=False
            ):
                if len(kind) > 1:
                    raise self.error(word, "an object has one type, not '(either ...)'")
                if word.text in objects:
                    first = words[word.text]
                    where = f"{first.line}:{first.col}"
                    if word.text in domain.constants:
                        where = f"as a constant of the domain, {domain.path}:{where}"
                    raise self.error(
                        word, f"object '{word.text}' declared twice (first at {where})"
                    )
                objects[word.text] = kind
                words[word.text] = word
        self.objects = objects
        self.terms = Terms(self, objects, set())
        self.init, self.numbers = self.read_init(by_head.get(":init"))
        if ":goal" not in by_head or len(by_head[":goal"].items) != 2:
            where = by_head.get(":goal", Group((), 1, 1))
            raise self.error(where, "a problem needs one '(:goal CONDITION)'")
        self.goal = self.terms.condition(self.group(by_head[":goal"].items[1], "a goal condition"))
        metric = by_head.get(":metric")
        self.uses_costs = metric is not None and [
            i.text if isinstance(i, Word) else i.head() for i in metric.items[1:]
        ] == ["minimize", "total-cost"]

    def read_init(self, section: Group | None) -> tuple[frozenset, dict]:
        true: set[tuple[str, ...]] = set()
        numbers: dict[tuple[str, ...], int] = {}
        for node in section.items[1:] if section is not None else ():
            fact = self.group(node, "an initial fact (pred obj ...)")
            if fact.head() == "=":
                if len(fact.items) != 3:
                    raise self.error(fact, "expected '(= (function obj ...) N)'")
                value = self.word(fact.items[2], "a number")
                if not value.text.isdigit():
                    raise self.error(
                        value, f"an initial value must be a natural number, not '{value.text}'"
                    )
                numbers[
                    self.terms.function_term(self.group(fact.items[1], "(function obj ...)"))
                ] = int(value.text)
                continue
            if fact.head() == "not":
                if len(fact.items) != 2:
                    raise self.error(fact, "expected '(not (pred obj ...))'")
                atom = self.terms.atom(self.group(fact.items[1], "an atom"), in_effect=True)
                true.discard((atom.pred, *atom.args))
                continue
            atom = self.terms.atom(fact, in_effect=True)
            true.add((atom.pred, *atom.args))
        return frozenset(true), numbers


def read_domain_file(path: str | Path) -> _DomainReader:
    """A domain file, read and checked (``InputError`` at the first problem)."""
    return _DomainReader(Path(path))


def read_task(domain: str | Path, problem: str | Path) -> Task:
    """A domain and a problem file, read and checked; ``InputError`` (FILE:LINE:COL) at the
    first problem, blaming the file it is in."""
    dom = _DomainReader(Path(domain))
    prob = _ProblemReader(Path(problem), dom)
    object_types = {
        name: frozenset().union(*(dom.supertypes[t] for t in kind))
        for name, kind in prob.objects.items()
    }
    objects_of: dict[str, list[str]] = {t: [] for t in dom.supertypes}
    for name, types in object_types.items():
        for t in types:
            objects_of[t].append(name)
    return Task(
        domain_name=dom.name,
        problem_name=prob.name,
        supertypes=dom.supertypes,
        object_types=object_types,
        predicates={k: v for k, v in dom.predicates.items() if k != "="},
        derived=frozenset(dom.derived),
        actions=dom.actions,
        axioms=dom.axioms,
        init=prob.init,
        numbers=prob.numbers,
        goal=prob.goal,
        uses_costs=prob.uses_costs,
        objects_of={t: tuple(v) for t, v in objects_of.items()},
    )
