"""A grounded STRIPS simulator for PDDL domains parsed by the `pddl` library.

Supported: typing, negative preconditions, equality, and effects with `forall`/`when` over literals.
Action costs are ignored (with a note); derived predicates, numeric fluents, `oneof` and `either` are refused.
PDDL is case-insensitive, so names are read in lower case; sections in another order than the `pddl`
grammar's (`:goal` before `:init`) are put in its order first.
Names are mapped to ASP constants (lower case, `-` to `_`), so atoms read like `at(mug_1,countertop_1)`.
Predicates that no action changes are statics: they carry no time and are checked once, at grounding.
A state is a frozenset of fluent ids; every ground action is precomputed as id sets.
"""

from __future__ import annotations

import itertools
import re
from dataclasses import dataclass, field
from pathlib import Path

from nesyc_cli.errors import EnvError
from nesyc_cli.logic.terms import TermSyntaxError, parse_atom
from nesyc_cli.templates import to_constant

ROOT_TYPE = "object"
# the order of a define's sections that the `pddl` grammar expects; others keep their place after these
SECTION_ORDER = {
    "domain": ("domain", ":requirements", ":types", ":constants", ":predicates", ":functions"),
    "problem": (
        "problem",
        ":domain",
        ":requirements",
        ":objects",
        ":init",
        ":goal",
        ":constraints",
        ":metric",
    ),
}


@dataclass(frozen=True)
class Lit:
    """A literal over variables (`?x`) and constants; `=` is equality."""

    pred: str
    args: tuple[str, ...] = ()
    positive: bool = True

    def ground(self, binding: dict[str, str]) -> str:
        return atom_text(self.pred, tuple(binding.get(a, a) for a in self.args))


@dataclass(frozen=True)
class Effect:
    lit: Lit
    forall: tuple[tuple[str, str], ...] = ()
    when: tuple[Lit, ...] = ()


@dataclass(frozen=True)
class Schema:
    name: str
    params: tuple[tuple[str, str], ...]
    pre: tuple[Lit, ...]
    effects: tuple[Effect, ...]


@dataclass
class Domain:
    name: str
    types: dict[str, str]  # type -> parent type
    constants: dict[str, str]  # constant -> type
    predicates: dict[str, tuple[str, ...]]  # predicate -> argument types
    schemas: dict[str, Schema]
    pddl_names: dict[str, str] = field(default_factory=dict)  # ASP name -> PDDL name

    def fluent_predicates(self, schemas: list[str] | None = None) -> set[str]:
        chosen = self.schemas.values() if schemas is None else [self.schemas[s] for s in schemas]
        return {e.lit.pred for s in chosen for e in s.effects}

    def ancestors(self, type_name: str) -> list[str]:
        out, seen = [], set()
        while type_name and type_name != ROOT_TYPE and type_name not in seen:
            seen.add(type_name)
            out.append(type_name)
            type_name = self.types.get(type_name, ROOT_TYPE)
        return out


@dataclass
class Problem:
    name: str
    objects: dict[str, str]  # object -> type (domain constants excluded)
    init: set[str]  # ground atoms, statics and fluents
    goal: list[str]  # positive ground atoms
    goal_negative: list[str] = field(default_factory=list)


def atom_text(pred: str, args: tuple[str, ...]) -> str:
    return f"{pred}({','.join(args)})" if args else pred


def split_atom(atom: str) -> tuple[str, tuple[str, ...]]:
    try:
        term = parse_atom(atom)
    except TermSyntaxError as exc:
        raise EnvError(f"bad atom {atom!r}: {exc}") from None
    return term.name, tuple(str(a) for a in term.args)


# ---------------------------------------------------------------- reading PDDL through `pddl`


class _Names:
    def __init__(self):
        self.to_pddl: dict[str, str] = {}
        self.notes: set[str] = set()

    def __call__(self, name) -> str:
        raw = str(name)
        asp = to_constant(raw.replace("-", " ")) or "x"
        if self.to_pddl.setdefault(asp, raw) != raw:
            raise EnvError(f"PDDL names {self.to_pddl[asp]!r} and {raw!r} both map to {asp!r}")
        return asp


def _var(v) -> str:
    return "?" + to_constant(str(v.name).replace("-", " "))


def _term(t, names: _Names) -> str:
    from pddl.logic.terms import Variable

    return _var(t) if isinstance(t, Variable) else names(t.name)


def _literals(formula, names: _Names, where: str) -> list[Lit]:
    from pddl.logic.base import And, Not, OneOf
    from pddl.logic.functions import FunctionExpression
    from pddl.logic.predicates import EqualTo, Predicate

    if formula is None:
        return []
    if isinstance(formula, And):
        return [lit for op in formula.operands for lit in _literals(op, names, where)]
    positive = True
    if isinstance(formula, Not):
        positive, formula = False, formula.argument
    if isinstance(formula, Predicate):
        return [Lit(names(formula.name), tuple(_term(t, names) for t in formula.terms), positive)]
    if isinstance(formula, EqualTo):
        return [Lit("=", (_term(formula.left, names), _term(formula.right, names)), positive)]
    if isinstance(formula, FunctionExpression):
        raise EnvError(f"{where}: numeric fluents are not supported ({formula}); use predicates")
    if isinstance(formula, OneOf):
        raise EnvError(f"{where}: non-deterministic effects are not supported ({formula}); pick one outcome")
    raise EnvError(f"{where}: unsupported PDDL construct {formula}; use conjunctions of literals")


def _effects(effect, names: _Names, where: str, forall=(), when=()) -> list[Effect]:
    from pddl.logic.base import And
    from pddl.logic.effects import Forall, When
    from pddl.logic.functions import Decrease, Increase

    if isinstance(effect, And):
        return [e for op in effect.operands for e in _effects(op, names, where, forall, when)]
    if isinstance(effect, Increase | Decrease) and _is_cost(effect):
        names.notes.add("action costs are ignored")
        return []
    if isinstance(effect, Forall):
        new = tuple(sorted((_var(v), _type_of(v, names, where)) for v in effect.variables))
        return _effects(effect.effect, names, where, forall + new, when)
    if isinstance(effect, When):
        return _effects(
            effect.effect, names, where, forall, when + tuple(_literals(effect.condition, names, where))
        )
    return [Effect(lit, forall, when) for lit in _literals(effect, names, where)]


def _is_cost(effect) -> bool:
    from pddl.logic.functions import NumericFunction

    target = effect.operands[0] if getattr(effect, "operands", None) else None
    return isinstance(target, NumericFunction) and str(target.name) == "total-cost"


def _type_of(thing, names: _Names, where: str) -> str:
    tags = sorted(getattr(thing, "type_tags", ()) or ())
    if len(tags) > 1:
        raise EnvError(f"{where}: 'either' types are not supported ({thing}); declare a common supertype")
    return names(tags[0]) if tags else ROOT_TYPE


def _blank_comments(text: str) -> str:
    return re.sub(r";[^\n]*", lambda m: " " * len(m.group()), text)


def _sections(text: str) -> tuple[int, list[tuple[int, int]]] | None:
    """The span of the `(define ...)` body's top-level parenthesised sections, or None when unbalanced."""
    start = text.find("(")
    depth, spans, opened = 0, [], 0
    for i in range(start, len(text)):
        if text[i] == "(":
            depth += 1
            if depth == 2:
                opened = i
        elif text[i] == ")":
            depth -= 1
            if depth == 1:
                spans.append((opened, i + 1))
            elif depth == 0:
                return i, spans
    return None


def _section_key(section: str) -> str:
    return section[1:].split(None, 1)[0] if section[1:].strip() else ""


def normalized_pddl(text: str, what: str) -> str:
    """PDDL text as the `pddl` grammar wants it: no comments, lower case (PDDL is case-insensitive),
    sections in the grammar's order, a problem name that starts with a letter, and a precondition in
    every action. Line numbers are kept unless sections had to move."""
    text = _blank_comments(text).lower()
    if what == "problem":
        text = re.sub(r"(\(\s*problem\s+)(?=[0-9_-])", r"\1p", text, count=1)
    found = _sections(text)
    if found is None:
        return text
    if what == "domain":
        for a, b in reversed(found[1]):
            section = text[a:b]
            if _section_key(section) == ":action" and ":precondition" not in section:
                # the `pddl` parser fails on an action without one; an empty conjunction means the same
                text = text[:a] + section.replace(":effect", ":precondition (and) :effect", 1) + text[b:]
        found = _sections(text)
        assert found is not None
    end, spans = found
    sections = [text[a:b] for a, b in spans]
    order = SECTION_ORDER[what]
    rank = {k: i for i, k in enumerate(order)}
    ranked = sorted(range(len(sections)), key=lambda i: (rank.get(_section_key(sections[i]), len(order)), i))
    if ranked == list(range(len(sections))):
        return text
    return text[: spans[0][0]] + "\n".join(sections[i] for i in ranked) + text[end:]


def _read(path: str | Path, what: str):
    from pddl.parser.domain import DomainParser
    from pddl.parser.problem import ProblemParser

    path = Path(path)
    if not path.is_file():
        raise EnvError(f"{path}: no such {what} file")
    parse = DomainParser() if what == "domain" else ProblemParser()
    try:
        return parse(normalized_pddl(path.read_text(encoding="utf-8"), what))
    except Exception as exc:  # the library raises lark and its own errors alike
        first = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
        raise EnvError(f"{path}: cannot parse PDDL {what}: {first}") from None


def load_domain(path: str | Path) -> Domain:
    raw = _read(path, "domain")
    if raw.derived_predicates:
        derived = sorted(str(d.predicate.name) for d in raw.derived_predicates)
        raise EnvError(
            f"{path}: derived predicates (:derived {', '.join(derived)}) are not supported; "
            "write their definitions into the preconditions and goals that use them"
        )
    names = _Names()
    where = f"{path}: domain"
    types = {names(t): (names(p) if p else ROOT_TYPE) for t, p in raw.types.items()}
    constants = {names(c.name): _type_of(c, names, where) for c in raw.constants}
    predicates = {
        names(p.name): tuple(_type_of(t, names, f"{path}: predicate {p.name}") for t in p.terms)
        for p in raw.predicates
    }
    schemas = {}
    for action in sorted(raw.actions, key=lambda a: str(a.name)):
        name = names(action.name)
        where = f"{path}: action {action.name}"
        params = tuple((_var(v), _type_of(v, names, where)) for v in action.parameters)
        schemas[name] = Schema(
            name,
            params,
            tuple(_literals(action.precondition, names, where)),
            tuple(_effects(action.effect, names, where)),
        )
    for note in sorted(names.notes):
        from nesyc_cli.console import info

        info(f"{path}: note: {note}")
    return Domain(names(raw.name), types, constants, predicates, schemas, names.to_pddl)


def _initial_facts(raw, names: _Names, where: str) -> set[str]:
    from pddl.logic.functions import EqualTo, NumericFunction

    init: set[str] = set()
    for fact in raw.init:
        if isinstance(fact, EqualTo) and isinstance(fact.operands[0], NumericFunction):
            if str(fact.operands[0].name) == "total-cost":
                continue  # action costs are ignored
        lits = _literals(fact, names, where)
        init.update(lit.ground({}) for lit in lits if lit.positive)
    return init


def load_problem(path: str | Path, domain: Domain) -> Problem:
    raw = _read(path, "problem")
    names = _Names()
    names.to_pddl.update(domain.pddl_names)
    name = names(raw.name)
    objects = {names(o.name): _type_of(o, names, f"{path}: objects") for o in raw.objects}
    init = _initial_facts(raw, names, f"{path}: init")
    goal = _literals(raw.goal, names, f"{path}: goal")
    domain.pddl_names.update(names.to_pddl)
    return Problem(
        name,
        objects,
        init,
        [g.ground({}) for g in goal if g.positive],
        [g.ground({}) for g in goal if not g.positive],
    )


# ---------------------------------------------------------------- grounding


@dataclass(frozen=True)
class CondEffect:
    pos: frozenset[int]
    neg: frozenset[int]
    add: frozenset[int]
    delete: frozenset[int]


@dataclass(frozen=True)
class GroundAction:
    atom: str
    name: str
    args: tuple[str, ...]
    pos: frozenset[int]
    neg: frozenset[int]
    add: frozenset[int]
    delete: frozenset[int]
    cond: tuple[CondEffect, ...] = ()


class Task:
    """A domain grounded over one problem's objects: ground actions, fluent ids, the initial state."""

    def __init__(
        self,
        domain: Domain,
        problem: Problem,
        agent_actions: list[str] | None = None,
        type_names: dict[str, str] | None = None,
    ):
        self.domain, self.problem = domain, problem
        self.type_names = type_names or {}
        self.objects = dict(domain.constants) | problem.objects
        self.agent_actions = sorted(agent_actions if agent_actions is not None else domain.schemas)
        self.fluent_preds = domain.fluent_predicates()
        self.statics = frozenset(self._statics())
        self.atoms: list[str] = []
        self.ids: dict[str, int] = {}
        self._by_type = self._objects_by_type()
        self.actions: dict[str, GroundAction] = {}
        for name in self.agent_actions:
            for ga in self._ground(domain.schemas[name]):
                self.actions[ga.atom] = ga
        self.action_list = [self.actions[a] for a in sorted(self.actions)]
        self._events: dict[str, GroundAction] | None = None
        fluents = sorted(a for a in problem.init if split_atom(a)[0] in self.fluent_preds)
        self.init = frozenset(self.fid(a) for a in fluents)
        self.goal_ids = frozenset(self.fid(g) for g in problem.goal if split_atom(g)[0] in self.fluent_preds)
        self.goal_neg_ids = frozenset(self.fid(g) for g in problem.goal_negative)

    # ---- facts

    def fid(self, atom: str) -> int:
        i = self.ids.get(atom)
        if i is None:
            i = self.ids[atom] = len(self.atoms)
            self.atoms.append(atom)
        return i

    def facts(self, state: frozenset[int]) -> list[str]:
        return sorted(self.atoms[i] for i in state)

    def state_of(self, atoms) -> frozenset[int]:
        return frozenset(self.fid(a) for a in atoms)

    def _statics(self) -> set[str]:
        out = {a for a in self.problem.init if split_atom(a)[0] not in self.fluent_preds}
        for obj, type_name in self.objects.items():
            out.update(f"{self.type_names.get(t, t)}({obj})" for t in self.domain.ancestors(type_name))
        return out

    def _objects_by_type(self) -> dict[str, list[str]]:
        by_type: dict[str, list[str]] = {ROOT_TYPE: sorted(self.objects)}
        for obj in sorted(self.objects):
            for t in self.domain.ancestors(self.objects[obj]):
                by_type.setdefault(t, []).append(obj)
        return by_type

    def objects_of(self, type_name: str) -> list[str]:
        return list(self._by_type.get(type_name, []))

    # ---- grounding

    def holds_static(self, lit: Lit, binding: dict[str, str]) -> bool:
        if lit.pred == "=":
            a, b = (binding.get(x, x) for x in lit.args)
            return (a == b) == lit.positive
        return (lit.ground(binding) in self.statics) == lit.positive

    def is_static(self, lit: Lit) -> bool:
        return lit.pred == "=" or lit.pred not in self.fluent_preds

    def _candidates(self, schema: Schema) -> list[list[str]]:
        out = []
        for var, type_name in schema.params:
            unary = [lit for lit in schema.pre if lit.args == (var,) and self.is_static(lit)]
            out.append(
                [
                    o
                    for o in self._by_type.get(type_name, [])
                    if all(self.holds_static(lit, {var: o}) for lit in unary)
                ]
            )
        return out

    def _ground(self, schema: Schema):
        static = [lit for lit in schema.pre if self.is_static(lit)]
        fluent = [lit for lit in schema.pre if not self.is_static(lit)]
        variables = [v for v, _ in schema.params]
        for values in itertools.product(*self._candidates(schema)):
            binding = dict(zip(variables, values, strict=True))
            if not all(self.holds_static(lit, binding) for lit in static):
                continue
            yield self._ground_action(schema, binding, values, fluent)

    def _ground_action(self, schema, binding, values, fluent) -> GroundAction:
        add: set[int] = set()
        delete: set[int] = set()
        cond: list[CondEffect] = []
        for eff in schema.effects:
            for b in self._forall(eff, binding):
                if not all(self.holds_static(lit, b) for lit in eff.when if self.is_static(lit)):
                    continue
                dynamic = [lit for lit in eff.when if not self.is_static(lit)]
                target = self.fid(eff.lit.ground(b))
                if not dynamic or (
                    len(dynamic) == 1
                    and not eff.lit.positive
                    and dynamic[0].positive
                    and self.fid(dynamic[0].ground(b)) == target
                ):
                    # "delete f when f" is an unconditional delete
                    (add if eff.lit.positive else delete).add(target)
                    continue
                pos = frozenset(self.fid(lit.ground(b)) for lit in dynamic if lit.positive)
                neg = frozenset(self.fid(lit.ground(b)) for lit in dynamic if not lit.positive)
                one = frozenset([target])
                cond.append(
                    CondEffect(
                        pos,
                        neg,
                        one if eff.lit.positive else frozenset(),
                        frozenset() if eff.lit.positive else one,
                    )
                )
        return GroundAction(
            atom=atom_text(schema.name, tuple(values)),
            name=schema.name,
            args=tuple(values),
            pos=frozenset(self.fid(lit.ground(binding)) for lit in fluent if lit.positive),
            neg=frozenset(self.fid(lit.ground(binding)) for lit in fluent if not lit.positive),
            add=frozenset(add),
            delete=frozenset(delete),
            cond=tuple(cond),
        )

    def _forall(self, eff: Effect, binding: dict[str, str]):
        if not eff.forall:
            yield binding
            return
        pools = [self._by_type.get(t, []) for _, t in eff.forall]
        for values in itertools.product(*pools):
            yield binding | dict(zip((v for v, _ in eff.forall), values, strict=True))

    # ---- simulation

    @staticmethod
    def applicable(ga: GroundAction, state: frozenset[int]) -> bool:
        return ga.pos <= state and not (ga.neg & state)

    @staticmethod
    def apply(ga: GroundAction, state: frozenset[int]) -> frozenset[int]:
        if not ga.cond:
            return (state - ga.delete) | ga.add
        add, delete = set(ga.add), set(ga.delete)
        for ce in ga.cond:
            if ce.pos <= state and not (ce.neg & state):
                add |= ce.add
                delete |= ce.delete
        return (state - delete) | add

    def applicable_actions(self, state: frozenset[int]) -> list[GroundAction]:
        return [ga for ga in self.action_list if ga.pos <= state and not (ga.neg & state)]

    @property
    def events(self) -> dict[str, GroundAction]:
        """Ground exogenous events (schemas that are not agent actions), grounded on first use."""
        if self._events is None:
            self._events = {}
            for name in sorted(set(self.domain.schemas) - set(self.agent_actions)):
                for ga in self._ground(self.domain.schemas[name]):
                    self._events[ga.atom] = ga
            self._triggers: dict[int, list[GroundAction]] = {}
            self._untriggered: list[GroundAction] = []
            for ga in sorted(self._events.values(), key=lambda g: g.atom):
                if ga.pos:
                    self._triggers.setdefault(min(ga.pos), []).append(ga)
                else:
                    self._untriggered.append(ga)
        return self._events

    def applicable_events(self, state: frozenset[int]) -> list[GroundAction]:
        """Exogenous events that can happen in `state`, sorted by atom."""
        if not self.events:
            return []
        candidates = list(self._untriggered)
        for f in state:
            candidates.extend(self._triggers.get(f, ()))
        return sorted(
            (ga for ga in candidates if ga.pos <= state and not (ga.neg & state)), key=lambda ga: ga.atom
        )

    def goal_met(
        self,
        state: frozenset[int],
        goal: frozenset[int] | None = None,
        goal_neg: frozenset[int] | None = None,
    ) -> bool:
        goal = self.goal_ids if goal is None else goal
        goal_neg = self.goal_neg_ids if goal_neg is None else goal_neg
        return goal <= state and not (goal_neg & state)


# ---------------------------------------------------------------- writing PDDL (for other tools)


def problem_to_pddl(domain: Domain, problem: Problem) -> str:
    """The problem as PDDL text in the domain's own names, so other planners can read it."""
    back = domain.pddl_names

    def name(x: str) -> str:
        return back.get(x, x)

    def atom(a: str) -> str:
        pred, args = split_atom(a)
        return "(" + " ".join([name(pred), *map(name, args)]) + ")"

    objects = " ".join(f"{name(o)} - {name(t)}" for o, t in sorted(problem.objects.items()))
    init = " ".join(atom(a) for a in sorted(problem.init) if split_atom(a)[0] in domain.predicates)
    goals = [atom(g) for g in problem.goal] + [f"(not {atom(g)})" for g in problem.goal_negative]
    return (
        f"(define (problem {name(problem.name)}) (:domain {name(domain.name)})\n"
        f"  (:objects {objects})\n  (:init {init})\n  (:goal (and {' '.join(goals)})))\n"
    )
