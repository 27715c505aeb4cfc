"""Batch evaluation: every rule against every example in one grounding and one solve."""

from __future__ import annotations

import time
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from functools import lru_cache

import clingo
import clingo.ast as cast

from nesyc_cli.asp.limits import Limits, current, run_in_child
from nesyc_cli.asp.program import (
    ADD,
    BACKGROUND,
    DELETE,
    EXAMPLE_VAR,
    PRECONDITION,
    Rule,
    function_of,
    load_rules,
    parse_statements,
)
from nesyc_cli.asp.solver import Solver, solve_text
from nesyc_cli.errors import RuleError
from nesyc_cli.logic.rules import Literal, parse_rule
from nesyc_cli.logic.terms import Term, TermSyntaxError


class _AddExampleArgument(cast.Transformer):
    """Give the atoms of example-dependent predicates an example argument, so one program evaluates all
    examples at once. Atoms of the other predicates mean the same in every example and stay as they are.
    Atoms of `scene` predicates (statics, stored once per scene) get the scene variable instead, under
    their scene name; `used_scene` says whether the statement needs the example's scene link."""

    def __init__(
        self,
        variable: cast.AST,
        dependent: frozenset[tuple[str, int]] | None,
        scene: frozenset[tuple[str, int]] = frozenset(),
    ):
        self.variable, self.dependent, self.scene = variable, dependent, scene
        self.scene_variable = variable.update(name=SCENE_VAR)
        self.used_scene = False

    def visit_SymbolicAtom(self, node: cast.AST) -> cast.AST:
        term = node.symbol
        if term.ast_type == cast.ASTType.UnaryOperation:
            inner = term.argument
            if inner.ast_type == cast.ASTType.Function and self._depends(inner.name, len(inner.arguments)):
                return node.update(symbol=term.update(argument=self._extend(inner)))
            return node
        if term.ast_type == cast.ASTType.Function and self._depends(term.name, len(term.arguments)):
            return node.update(symbol=self._extend(term))
        if (
            term.ast_type == cast.ASTType.SymbolicTerm
            and term.symbol.type == clingo.SymbolType.Function
            and self._depends(term.symbol.name, len(term.symbol.arguments))
        ):
            fn = cast.Function(term.location, term.symbol.name, [], 0)
            return node.update(symbol=self._extend(fn))
        return node

    def _depends(self, name: str, arity: int) -> bool:
        return self.dependent is None or (name, arity) in self.dependent

    def _extend(self, fn: cast.AST) -> cast.AST:
        if (fn.name, len(fn.arguments)) in self.scene:
            self.used_scene = True
            return fn.update(name=SCENE_PREFIX + fn.name, arguments=[self.scene_variable, *fn.arguments])
        return fn.update(arguments=[self.variable, *fn.arguments])


class _Signatures(cast.Transformer):
    """The (name, arity) of every predicate atom in a statement part."""

    def __init__(self) -> None:
        self.found: set[tuple[str, int]] = set()

    def visit_SymbolicAtom(self, node: cast.AST) -> cast.AST:
        fn, _ = function_of(node.symbol)
        if fn is not None:
            self.found.add((fn.name, len(fn.arguments)))
        elif node.symbol.ast_type == cast.ASTType.SymbolicTerm:
            symbol = node.symbol.symbol
            if symbol.type == clingo.SymbolType.Function:
                self.found.add((symbol.name, len(symbol.arguments)))
        return node


class Facts(str):
    """The facts text of a set of examples, knowing which predicates its statics use, and keeping the
    solvers that have grounded it (one per clingo option set), so each batch starts from them.

    Statics are stored once per scene (a distinct set of statics), as `__s_NAME(SCENE,...)`, and each
    example links to its scene with `__scene(EXAMPLE,SCENE)`."""

    signatures: frozenset[tuple[str, int]] = frozenset()
    solvers: dict[tuple[str, ...], Solver]
    size: int = 0  # examples


_EXAMPLE_PREDICATES = frozenset({("holds", 2), ("action", 2)})
SCENE_VAR = "NESYC_S"
SCENE_PREFIX = "__s_"


def batch_facts(examples: Iterable[tuple[Iterable[str], str | None, Iterable[str]]]) -> Facts:
    """The facts of (state, action, statics) transitions, example i with example argument i and a link to
    the scene of its statics."""
    scenes: dict[frozenset[str], int] = {}
    parts = []
    for i, (state, action, statics) in enumerate(examples):
        key = frozenset(statics)
        if key not in scenes:
            scenes[key] = len(scenes)
            parts.append(scene_facts(scenes[key], sorted(key)))
        parts.append(example_facts(i, state, action, scene=scenes[key]))
    facts = Facts("\n".join(parts))
    facts.size = len(parts) - len(scenes)
    signatures = set()
    for text in set().union(*scenes):
        symbol = clingo.parse_term(text)
        signatures.add((symbol.name, len(symbol.arguments)))
    facts.signatures = frozenset(signatures)
    facts.solvers = {}
    return facts


def scene_facts(scene: int, statics: Iterable[str]) -> str:
    """The statics of one scene, with the scene argument added."""
    parts = []
    for s in statics:
        sign, name = ("-", s[1:]) if s.startswith("-") else ("", s)
        name, _, rest = name.partition("(")
        parts.append(
            f"{sign}{SCENE_PREFIX}{name}({scene},{rest}." if rest else f"{sign}{SCENE_PREFIX}{name}({scene})."
        )
    return " ".join(parts)


@lru_cache(maxsize=1024)
def _rule_signatures(text: str, origin: str) -> tuple[frozenset, frozenset]:
    """Predicates in the heads and in the bodies of a rule's statements."""
    heads, bodies = _Signatures(), _Signatures()
    for statement in parse_statements(text, origin):
        if statement.ast_type == cast.ASTType.Rule:
            heads(statement.head)
            for literal in statement.body:
                bodies(literal)
    return frozenset(heads.found), frozenset(bodies.found)


def dependent_predicates(rules: Sequence[Rule], facts: str) -> frozenset[tuple[str, int]] | None:
    """Predicates whose atoms may differ between examples: holds/2, action/2, the examples' statics, and
    whatever a rule derives from them. None when the facts do not say which statics they hold."""
    if not isinstance(facts, Facts):
        return None
    dependent = set(_EXAMPLE_PREDICATES | facts.signatures)
    # preconditions and effects only derive holds/2 or violations: only background rules define predicates
    signatures = [_rule_signatures(rule.text, rule.origin) for rule in rules if rule.kind == BACKGROUND]
    changed = True
    while changed:
        changed = False
        for heads, bodies in signatures:
            if not heads <= dependent and (bodies & dependent or heads & dependent):
                dependent |= heads
                changed = True
    return frozenset(dependent)


_INDEX = "__NESYC_INDEX__"


def _scene_layout(
    rules: Sequence[Rule], facts: str
) -> tuple[frozenset[tuple[str, int]], list[tuple[str, int, int]]]:
    """The static predicates read from the scene facts, and (name, arity, rule index) of those that
    background rules also derive: they stay per example, copied from the scene by a bridge rule."""
    if not isinstance(facts, Facts):
        return frozenset(), []
    derived: dict[tuple[str, int], int] = {}
    for index, rule in enumerate(rules):
        if rule.kind == BACKGROUND:
            for signature in _rule_signatures(rule.text, rule.origin)[0] & facts.signatures:
                derived.setdefault(signature, index)
    bridges = [(name, arity, index) for (name, arity), index in sorted(derived.items())]
    return frozenset(facts.signatures - derived.keys()), bridges


def _bridge(name: str, arity: int) -> str:
    """The rule that copies a scene's static into each of its examples."""
    args = "".join(f",NESYC_X{i}" for i in range(arity))
    return (
        f"{name}({EXAMPLE_VAR}{args}) :- __ex({EXAMPLE_VAR}); __scene({EXAMPLE_VAR},{SCENE_VAR}); "
        f"{SCENE_PREFIX}{name}({SCENE_VAR}{args})."
    )


_INDEX = "__NESYC_INDEX__"


@lru_cache(maxsize=100_000)
def _batch_statements(
    text: str,
    origin: str,
    kind: str,
    fluent: str | None,
    dependent: frozenset[tuple[str, int]] | None,
    scene: frozenset[tuple[str, int]],
) -> tuple[str, ...]:
    """One rule rewritten for batch evaluation, with a placeholder for its index (cached by text)."""
    if kind != BACKGROUND:
        body = _plain_body(text, dependent, scene)
        if body is not None:
            head = f"__viol({EXAMPLE_VAR},{_INDEX})" if kind == PRECONDITION else _effect_head(kind, fluent)
            return (f"{head} :- {body}.",)
    pos = cast.Position("<batch>", 1, 1)
    variable = cast.Variable(cast.Location(pos, pos), EXAMPLE_VAR)
    example_free = False
    if dependent is not None and kind == BACKGROUND:
        heads, bodies = _rule_signatures(text, origin)
        example_free = not (heads | bodies) & dependent
    out: list[str] = []
    for statement in parse_statements(text, origin):
        if statement.ast_type != cast.ASTType.Rule:
            continue
        head = statement.head
        constraint = (
            head.ast_type == cast.ASTType.Literal and head.atom.ast_type == cast.ASTType.BooleanConstant
        )
        if example_free:  # the same in every example: grounded once, not once per example
            body = "; ".join(str(b) for b in statement.body)
            out.append(f"__global_viol({_INDEX}) :- {body}." if constraint else str(statement))
            continue
        transformer = _AddExampleArgument(variable, dependent, scene)
        literals = [str(transformer(b)) for b in statement.body]
        new_head = None if constraint or kind != BACKGROUND else str(transformer(head))
        link = [f"__scene({EXAMPLE_VAR},{SCENE_VAR})"] if transformer.used_scene else []
        body = "; ".join([f"__ex({EXAMPLE_VAR})", *link, *literals])
        if kind == PRECONDITION:
            out.append(f"__viol({EXAMPLE_VAR},{_INDEX}) :- {body}.")
        elif kind in (ADD, DELETE):
            out.append(f"{_effect_head(kind, fluent)} :- {body}.")
        elif constraint:
            out.append(f"__bgviol({EXAMPLE_VAR},{_INDEX}) :- {body}.")
        else:
            out.append(f"{new_head} :- {body}.")
    return tuple(out)


def _effect_head(kind: str, fluent: str | None) -> str:
    return f"__{kind}({EXAMPLE_VAR},{_INDEX},{fluent})"


def _plain_body(
    text: str, dependent: frozenset[tuple[str, int]] | None, scene: frozenset[tuple[str, int]]
) -> str | None:
    """The batch body of a rule in the plain subset (the learner's rules: atoms, `not`, comparisons),
    rewritten as data, ten times faster than through clingo's AST; None for any other rule."""
    try:
        rule = parse_rule(text)
    except TermSyntaxError:
        return None
    linked = False
    literals = []
    for literal in rule.body:
        if not literal.is_comparison:
            atom, in_scene = _with_example(literal.atom, dependent, scene)
            literal = Literal(atom, literal.negated)
            linked |= in_scene
        literals.append(str(literal))
    link = [f"__scene({EXAMPLE_VAR},{SCENE_VAR})"] if linked else []
    return "; ".join([f"__ex({EXAMPLE_VAR})", *link, *literals])


def _with_example(
    atom: Term, dependent: frozenset[tuple[str, int]] | None, scene: frozenset[tuple[str, int]]
) -> tuple[Term, bool]:
    """The atom as _AddExampleArgument rewrites it, and whether it reads a scene."""
    negated = atom.name == "-" and len(atom.args) == 1 and isinstance(atom.args[0], Term)
    fn = atom.args[0] if negated else atom
    if dependent is not None and fn.signature not in dependent:
        return atom, False
    in_scene = fn.signature in scene
    if in_scene:
        fn = Term(SCENE_PREFIX + fn.name, (Term(SCENE_VAR), *fn.args))
    else:
        fn = Term(fn.name, (Term(EXAMPLE_VAR), *fn.args))
    return (Term("-", (fn,)) if negated else fn), in_scene


def _batch_text(rules: Sequence[Rule], facts: str) -> tuple[str, list[int]]:
    """Rules rewritten so that violations and effects are reported per example and per rule index, and
    for each line of the text, the index of its rule."""
    dependent = dependent_predicates(rules, facts)
    scene, bridges = _scene_layout(rules, facts)
    out: list[str] = []
    owners: list[int] = []
    for index, rule in enumerate(rules):
        for statement in _batch_statements(rule.text, rule.origin, rule.kind, rule.fluent, dependent, scene):
            out.append(statement.replace(_INDEX, str(index)))
            owners.append(index)
    for name, arity, index in bridges:
        out.append(_bridge(name, arity))
        owners.append(index)
    out.append(f"{_show_violations(len(rules), facts)} #show __bgviol/2. #show __add/3. #show __delete/3.")
    out.append("#show __global_viol/1.")
    return "\n".join(out), owners


def _show_violations(rules: int, facts: str) -> str:
    """Violations shown as one number, rule index x examples + example, where it fits in clingo's
    integers: reading a number costs a third of reading a function's name and arguments."""
    stride = facts.size if isinstance(facts, Facts) else 0
    if not stride or rules * stride >= 2**31:
        return "#show __viol/2."
    return f"#show NESYC_I*{stride}+{EXAMPLE_VAR} : __viol({EXAMPLE_VAR},NESYC_I)."


def example_facts(
    index: int,
    state: Iterable[str],
    action: str | None,
    statics: Iterable[str] = (),
    scene: int | None = None,
) -> str:
    """The interpretation of one transition, with the example argument added: its statics inline, or a
    link to its scene."""
    parts = [f"__ex({index})."]
    if scene is not None:
        parts.append(f"__scene({index},{scene}).")
    parts += [f"holds({index},{f},0)." for f in state]
    if action is not None:
        parts.append(f"action({index},{action},0).")
    for s in statics:
        name, _, rest = s.partition("(")
        parts.append(f"{name}({index},{rest}." if rest else f"{name}({index}).")
    return " ".join(parts)


@dataclass
class BatchOutcome:
    """Per rule, the examples it fires on; per example, the effects predicted."""

    violations: dict[int, set[int]]
    adds: dict[int, dict[int, set[str]]]
    deletes: dict[int, dict[int, set[str]]]
    background_violations: set[int]


def evaluate_batch(
    rules: Sequence[Rule], facts: str, options: Iterable[str] = (), only: Iterable[int] | None = None
) -> BatchOutcome:
    """Ground all rules against all examples' facts (or only the examples numbered in `only`) in one
    program and solve once.

    The work runs in a child process that starts from the examples' facts, grounded once per fact set, and
    that ends at the time limit or on Ctrl-C. Raises RuleError when a constraint that no example can change
    is violated or when no answer set exists, and LimitError past the limits.
    """
    text, owners = _batch_text(rules, facts)
    if only is not None:  # the other examples' atoms are grounded but no rule is instantiated for them
        text = text.replace(f"__ex({EXAMPLE_VAR})", f"__only({EXAMPLE_VAR})")
        text += "\n" + " ".join(f"__only({i})." for i in sorted(set(only)))
    return _in_child(
        rules, facts, tuple(options), text, owners, facts.size if isinstance(facts, Facts) else 0
    )


VARIANT_VAR = "NESYC_V"


def evaluate_variants(
    rules: Sequence[Rule], facts: Facts, variants: Sequence[tuple[int, str]], options: Iterable[str] = ()
) -> dict[int, set[int]]:
    """Per precondition rule, the variants it blocks. Variant v = (example, action) is that example's
    state and statics with another action: it is read from the example set's grounding, so hypothetical
    groundings (induction/evidence.py) cost no second example set. Raises ValueError for other rules:
    a variant defines no atoms of its own, and only a precondition's action literal binds it."""
    if any(rule.kind != PRECONDITION for rule in rules):
        raise ValueError("variants are evaluated with precondition rules only")
    text, owners = _batch_text(rules, facts)
    stride = len(variants)
    # a variant's action and its example in one atom: a join of two atoms per rule grounds 30 times slower
    body = [
        line.replace(f"__ex({EXAMPLE_VAR}); ", "")
        .replace(f"action({EXAMPLE_VAR},", f"__variant({VARIANT_VAR},{EXAMPLE_VAR},")
        .replace(f"__viol({EXAMPLE_VAR},", f"__viol({VARIANT_VAR},")
        for line in text.split("\n")[: len(owners)]
    ]
    shown = (
        f"#show. #show NESYC_I*{stride}+{VARIANT_VAR} : __viol({VARIANT_VAR},NESYC_I)."
        if len(rules) * stride < 2**31
        else "#show __viol/2."
    )
    links = " ".join(f"__variant({v},{e},{a},0)." for v, (e, a) in enumerate(variants))
    text = "\n".join([*body, shown, links])
    return _in_child(rules, facts, tuple(options), text, owners, stride).violations


def _in_child(
    rules: Sequence[Rule], facts: str, options: tuple[str, ...], text: str, owners: list[int], stride: int
) -> BatchOutcome:
    """The outcome of the rules' batch text, grounded in a forked child on top of the facts' grounding."""
    limits = current()
    template = _template(facts, options)

    def describe(line: int) -> tuple[str, str]:
        rule = rules[owners[line - 1]]
        return (f"{rule.origin}:{rule.line}" if rule.line else rule.origin), rule.text

    def work() -> BatchOutcome:
        template.restart(limits)
        template.add(text, origin="<rules>", describe=describe)
        template.ground([("base", [])])
        return _outcome(rules, template.symbols(models=1), stride)

    deadline = None if limits.seconds is None else time.monotonic() + limits.seconds
    return run_in_child(work, deadline, limits)


def _template(facts: str, options: tuple[str, ...]) -> Solver:
    """A solver with the examples' facts grounded; kept with a Facts object, so each batch starts there."""
    templates = facts.solvers if isinstance(facts, Facts) else {}
    if options not in templates:
        solver = Solver(options, Limits(seconds=None, ground_rules=None))
        solver.add_facts(facts, origin="<examples>")
        solver.symbols(models=1)
        templates[options] = solver
    return templates[options]


def _outcome(rules: Sequence[Rule], models: list[list[clingo.Symbol]], stride: int) -> BatchOutcome:
    if not models:
        raise RuleError("the rules have no answer set on these examples; check their constraints and choices")
    outcome = BatchOutcome({i: set() for i in range(len(rules))}, {}, {}, set())
    violations = outcome.violations
    for value in models[0]:
        if value.type == _NUMBER:  # a violation, see _show_violations
            index, example = divmod(value.number, stride)
            violations[index].add(example)
            continue
        args = value.arguments
        if value.name == "__viol":
            outcome.violations[args[1].number].add(args[0].number)
        elif value.name == "__bgviol":
            outcome.background_violations.add(args[0].number)
        elif value.name == "__global_viol":
            rule = rules[args[0].number]
            raise RuleError(
                f"the constraint `{rule.text}` is violated whatever the example, so the program has no "
                "answer set; fix or remove it",
                rule.origin,
                rule.line or None,
            )
        else:
            target = outcome.adds if value.name == "__add" else outcome.deletes
            target.setdefault(args[1].number, {}).setdefault(args[0].number, set()).add(str(args[2]))
    return outcome


_NUMBER = clingo.SymbolType.Number
ADD_WINS = "-holds(F,T) :- __del(F,T), not holds(F,T)."


def delete_to_aux(text: str, origin: str = "<rules>") -> str:
    """A delete rule with its head `-holds(F,T+1)` sent to `__del(F,T+1)`, for ADD_WINS to resolve."""
    out = []
    for statement in parse_statements(text, origin):
        if statement.ast_type != cast.ASTType.Rule:
            continue
        head = statement.head
        negated = head.atom.symbol
        fn = negated.argument.update(name="__del")
        out.append(str(statement.update(head=head.update(atom=head.atom.update(symbol=fn)))))
    return "\n".join(out)


@lru_cache(maxsize=256)
def add_wins_text(rules_text: str) -> str:
    """Rule text under PDDL semantics: deletes apply before adds, so a fluent both deleted and added
    stays true."""
    program = load_rules(rules_text)
    lines = [delete_to_aux(r.text, r.origin) if r.kind == DELETE else r.text for r in program.rules]
    return "\n".join([*lines, ADD_WINS])


def evaluate_one(
    rules_text: str, state: Iterable[str], action: str, statics: Iterable[str], options: Iterable[str] = ()
) -> tuple[bool, set[str], set[str]]:
    """Reference semantics: one solve of the rule text on one transition's interpretation.

    Returns (admitted, fluents added at time 1, fluents deleted at time 1); a fluent both added and
    deleted is added (PDDL applies deletes first).
    """
    facts = " ".join(
        [f"holds({f},0)." for f in state] + [f"action({action},0)."] + [f"{s}." for s in statics]
    )
    shown = "\n#show holds/2. #show -holds/2."
    result = solve_text(add_wins_text(rules_text) + "\n" + facts + shown, options)
    admitted = bool(result.satisfiable)
    if not admitted:
        effect_text = add_wins_text("\n".join(_strip_constraints(rules_text)))
        result = solve_text(effect_text + "\n" + facts + shown, options)
    adds: set[str] = set()
    deletes: set[str] = set()
    for text in result.models[0] if result.models else []:
        value = clingo.parse_term(text)
        if value.name == "holds" and value.arguments[1].number == 1:
            (deletes if value.negative else adds).add(str(value.arguments[0]))
    return admitted, adds, deletes


def _strip_constraints(rules_text: str) -> list[str]:
    program = load_rules(rules_text)
    return [r.text for r in program.rules if r.kind != PRECONDITION and not r.text.startswith(":-")]
