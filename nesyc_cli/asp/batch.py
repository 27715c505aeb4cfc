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
    positive_atom,
)
from nesyc_cli.asp.solver import Solver, solve_text
from nesyc_cli.errors import RuleError
from nesyc_cli.logic.rules import Literal, parse_rule
from nesyc_cli.logic.terms import Term, TermSyntaxError


class _AddExampleArgument(cast.Transformer):
    """Give the atoms of example-dependent predicates an example argument, so one program evaluates all
    examples at once. Atoms of the other predicates mean the same in every example and stay as they are.
    Atoms of `shared` predicates (statics, stored once per scene; fluents, once per state) get the
    variable of their scene or state instead, under their stored name; `links` collects the links of the
    example to them that the statement needs."""

    def __init__(
        self,
        variable: cast.AST,
        dependent: frozenset[tuple[str, int]] | None,
        shared: Shared = frozenset(),
    ):
        self.variable, self.dependent, self.shared = variable, dependent, dict(shared)
        self.links: set[str] = set()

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
        link = self.shared.get((fn.name, len(fn.arguments)))
        if link is not None:
            self.links.add(link)
            prefix, variable, _ = _LINKS[link]
            return fn.update(
                name=prefix + fn.name, arguments=[self.variable.update(name=variable), *fn.arguments]
            )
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

    Statics are stored once per scene (a distinct set of statics), as `__s_NAME(SCENE,...)`, and fluents
    once per state (a distinct set of fluents), as `__t_holds(STATE,F,0)`; each example links to its
    scene with `__scene(EXAMPLE,SCENE)` and to its state with `__state(EXAMPLE,STATE)`."""

    signatures: frozenset[tuple[str, int]] = frozenset()
    solvers: dict[tuple[str, ...], Solver]
    size: int = 0  # examples
    links: list[tuple[int, int]]  # per example, its state and its scene


_EXAMPLE_PREDICATES = frozenset({("holds", 2), ("action", 2)})
_FLUENTS = ("holds", 2)
SCENE_VAR = "NESYC_S"
SCENE_PREFIX = "__s_"
STATE_VAR = "NESYC_ST"
STATE_PREFIX = "__t_"
# per kind of shared facts: the prefix of their stored name, the variable of the scene or state, the link
_LINKS = {"scene": (SCENE_PREFIX, SCENE_VAR, "__scene"), "state": (STATE_PREFIX, STATE_VAR, "__state")}
Shared = frozenset[tuple[tuple[str, int], str]]  # (name, arity) of a predicate stored shared, its kind


def batch_facts(examples: Iterable[tuple[Iterable[str], str | None, Iterable[str]]]) -> Facts:
    """The facts of (state, action, statics) transitions, example i with example argument i and links to
    the scene of its statics and to its state."""
    scenes: dict[frozenset[str], int] = {}
    states: dict[frozenset[str], int] = {}
    parts = []
    links = []
    for i, (state, action, statics) in enumerate(examples):
        key, fluents = frozenset(statics), frozenset(state)
        if key not in scenes:
            scenes[key] = len(scenes)
            parts.append(scene_facts(scenes[key], sorted(key)))
        if fluents not in states:
            states[fluents] = len(states)
            parts.append(state_facts(states[fluents], sorted(fluents)))
        parts.append(example_facts(i, (), action, scene=scenes[key], state_id=states[fluents]))
        links.append((states[fluents], scenes[key]))
    facts = Facts("\n".join(parts))
    facts.size, facts.links = len(links), links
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


def state_facts(state: int, fluents: Iterable[str]) -> str:
    """The fluents of one state at time 0, with the state argument added."""
    return " ".join(f"{STATE_PREFIX}holds({state},{f},0)." for f in fluents)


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


def _shared_layout(rules: Sequence[Rule], facts: str) -> tuple[Shared, list[tuple[str, int, str, int]]]:
    """The predicates read from the shared facts (statics per scene, fluents per state), and (name, arity,
    kind, rule index) of those that background rules also derive: they stay per example, copied from the
    scene or state by a bridge rule."""
    if not isinstance(facts, Facts):
        return frozenset(), []
    stored = {signature: "scene" for signature in facts.signatures}
    stored[_FLUENTS] = "state"
    derived: dict[tuple[str, int], int] = {}
    for index, rule in enumerate(rules):
        if rule.kind == BACKGROUND:
            for signature in _rule_signatures(rule.text, rule.origin)[0] & stored.keys():
                derived.setdefault(signature, index)
    bridges = [(name, arity, stored[name, arity], index) for (name, arity), index in sorted(derived.items())]
    return frozenset((sig, kind) for sig, kind in stored.items() if sig not in derived), bridges


_ACTION_SIGNATURE = ("action", 2)


def _derived(rules: Sequence[Rule], signature: tuple[str, int]) -> bool:
    """Whether a background rule derives atoms of this predicate."""
    return any(signature in _rule_signatures(r.text, r.origin)[0] for r in rules if r.kind == BACKGROUND)


def _bridge(name: str, arity: int, kind: str) -> str:
    """The rule that copies a scene's static or a state's fluent into each of its examples."""
    prefix, variable, link = _LINKS[kind]
    args = "".join(f",NESYC_X{i}" for i in range(arity))
    return (
        f"{name}({EXAMPLE_VAR}{args}) :- __ex({EXAMPLE_VAR}); {link}({EXAMPLE_VAR},{variable}); "
        f"{prefix}{name}({variable}{args})."
    )


_INDEX = "__NESYC_INDEX__"


def _link_literals(links: Iterable[str]) -> list[str]:
    return [f"{_LINKS[k][2]}({EXAMPLE_VAR},{_LINKS[k][1]})" for k in sorted(links)]


@lru_cache(maxsize=100_000)
def _batch_statements(
    text: str,
    origin: str,
    kind: str,
    fluent: str | None,
    dependent: frozenset[tuple[str, int]] | None,
    shared: Shared,
    linked_action: bool,
) -> tuple[str, ...]:
    """One rule rewritten for batch evaluation, with a placeholder for its index (cached by text)."""
    if kind != BACKGROUND:
        body = _plain_body(text, dependent, shared, linked_action)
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
        transformer = _AddExampleArgument(variable, dependent, shared)
        body_asts = [transformer(b) for b in statement.body]
        actions = [i for i, b in enumerate(body_asts) if positive_atom(b, "action", 3) is not None]
        new_head = None if constraint or kind != BACKGROUND else str(transformer(head))
        body = _joined(
            [str(b) for b in body_asts],
            transformer.links,
            actions[0] if actions and linked_action else None,
        )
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
    text: str, dependent: frozenset[tuple[str, int]] | None, shared: Shared, linked_action: bool
) -> str | None:
    """The batch body of a rule in the plain subset (the learner's rules: atoms, `not`, comparisons),
    rewritten as data, ten times faster than through clingo's AST; None for any other rule."""
    try:
        rule = parse_rule(text)
    except TermSyntaxError:
        return None
    stored = dict(shared)
    links: set[str] = set()
    literals: list[str] = []
    action_at = None
    for literal in rule.body:
        if not literal.is_comparison:
            atom, link = _with_example(literal.atom, dependent, stored)
            literal = Literal(atom, literal.negated)
            if link is not None:
                links.add(link)
            if action_at is None and not literal.negated and atom.name == "action" and len(atom.args) == 3:
                action_at = len(literals)
        literals.append(str(literal))
    return _joined(literals, links, action_at if linked_action else None)


_ACTION = f"action({EXAMPLE_VAR},"
LINKED_ACTION = "__act"  # __act(EXAMPLE,STATE,SCENE,ACTION,0): an example's action with its links


def _joined(literals: list[str], links: set[str], action_at: int | None) -> str:
    """A batch body: the example, the links it needs to its scene and state, then its literals. The
    example's action atom, where the body has one, carries both links: one join fewer, and the grounder
    starts from the action rather than from a state's fluents shared by many examples."""
    if action_at is None:
        return "; ".join([f"__ex({EXAMPLE_VAR})", *_link_literals(links), *literals])
    action = literals[action_at]
    assert action.startswith(_ACTION), action
    linked = f"{LINKED_ACTION}({EXAMPLE_VAR},{STATE_VAR},{SCENE_VAR},{action[len(_ACTION) :]}"
    return "; ".join([f"__ex({EXAMPLE_VAR})", linked, *literals[:action_at], *literals[action_at + 1 :]])


def _with_example(
    atom: Term, dependent: frozenset[tuple[str, int]] | None, stored: dict[tuple[str, int], str]
) -> tuple[Term, str | None]:
    """The atom as _AddExampleArgument rewrites it, and the kind of shared facts it reads, if any."""
    negated = atom.name == "-" and len(atom.args) == 1 and isinstance(atom.args[0], Term)
    fn = atom.args[0] if negated else atom
    if dependent is not None and fn.signature not in dependent:
        return atom, None
    link = stored.get(fn.signature)
    if link is not None:
        prefix, variable, _ = _LINKS[link]
        fn = Term(prefix + fn.name, (Term(variable), *fn.args))
    else:
        fn = Term(fn.name, (Term(EXAMPLE_VAR), *fn.args))
    return (Term("-", (fn,)) if negated else fn), link


def _batch_text(rules: Sequence[Rule], facts: str) -> tuple[str, list[int]]:
    """Rules rewritten so that violations and effects are reported per example and per rule index, and
    for each line of the text, the index of its rule."""
    dependent = dependent_predicates(rules, facts)
    shared, bridges = _shared_layout(rules, facts)
    linked_action = bool(shared) and not _derived(rules, _ACTION_SIGNATURE)
    out: list[str] = []
    owners: list[int] = []
    for index, rule in enumerate(rules):
        for statement in _batch_statements(
            rule.text, rule.origin, rule.kind, rule.fluent, dependent, shared, linked_action
        ):
            out.append(statement.replace(_INDEX, str(index)))
            owners.append(index)
    for name, arity, kind, index in bridges:
        out.append(_bridge(name, arity, kind))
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
    state_id: int | None = None,
) -> str:
    """The interpretation of one transition, with the example argument added: its fluents and statics
    inline, or links to its state and scene."""
    parts = [f"__ex({index})."]
    if scene is not None:
        parts.append(f"__scene({index},{scene}).")
    if state_id is not None:
        parts.append(f"__state({index},{state_id}).")
    parts += [f"holds({index},{f},0)." for f in state]
    if action is not None:
        parts.append(f"action({index},{action},0).")
        if scene is not None and state_id is not None:
            parts.append(f"{LINKED_ACTION}({index},{state_id},{scene},{action},0).")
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
        .replace(f"{LINKED_ACTION}({EXAMPLE_VAR},", f"__variant({VARIANT_VAR},{EXAMPLE_VAR},")
        .replace(_ACTION, f"__variant({VARIANT_VAR},{EXAMPLE_VAR},_,_,")
        .replace(f"__viol({EXAMPLE_VAR},", f"__viol({VARIANT_VAR},")
        for line in text.split("\n")[: len(owners)]
    ]
    shown = (
        f"#show. #show NESYC_I*{stride}+{VARIANT_VAR} : __viol({VARIANT_VAR},NESYC_I)."
        if len(rules) * stride < 2**31
        else "#show __viol/2."
    )
    links = " ".join(
        f"__variant({v},{e},{facts.links[e][0]},{facts.links[e][1]},{a},0)."
        for v, (e, a) in enumerate(variants)
    )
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
        # hidden: each batch shows its own answers, so solving the facts alone reads no symbols
        solver.add_facts(facts + "\n#show.", origin="<examples>")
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
