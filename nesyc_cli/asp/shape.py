"""Rule shapes for the planner: time references, signatures, substitution and grounding queries."""

from __future__ import annotations

import re
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from functools import lru_cache

import clingo
import clingo.ast as cast

from nesyc_cli.asp.program import Rule, function_of, parse_statements, positive_atom
from nesyc_cli.errors import RuleError

# ---- the parsed statements as plain data
# Every attribute read of a clingo AST crosses cffi; the analyses below read each node several times, so a
# statement is read through cffi once, into _Node and _Symbol, and then walked in Python.


class _Symbol:
    """A clingo.Symbol's type, name, arguments and number, read once."""

    __slots__ = ("type", "name", "arguments", "number", "_symbol")

    def __init__(self, symbol: clingo.Symbol):
        self.type = symbol.type
        self._symbol = symbol
        function = self.type == clingo.SymbolType.Function
        self.name = symbol.name if function else ""
        self.arguments = tuple(_Symbol(a) for a in symbol.arguments) if function else ()
        self.number = symbol.number if self.type == clingo.SymbolType.Number else 0

    def __str__(self) -> str:
        return str(self._symbol)


_KEYS: dict[object, list[str]] = {}


class _Node:
    """A clingo AST node's attributes as plain values (children as _Node, sequences as tuples); printed by
    clingo on demand."""

    __slots__ = ("ast_type", "children", "_fields", "_ast", "_text")

    def __init__(self, ast: cast.AST):
        self.ast_type = ast.ast_type
        if self.ast_type not in _KEYS:
            _KEYS[self.ast_type] = [k for k in ast.keys() if k != "location"]
        self._ast = ast
        self._text: str | None = None
        self._fields: dict[str, object] = {}
        self.children: list[_Node] = []  # in clingo's child order, as its Transformer visits them
        for key in _KEYS[self.ast_type]:
            value = getattr(ast, key)
            if isinstance(value, cast.AST):
                value = _Node(value)
                self.children.append(value)
            elif isinstance(value, cast.ASTSequence):
                value = tuple(_Node(v) for v in value)
                self.children.extend(value)
            elif isinstance(value, clingo.Symbol):
                value = _Symbol(value)
            self._fields[key] = value

    def __getattr__(self, name: str):
        if name.startswith("_"):  # a slot not yet set (as in a copy): not a field
            raise AttributeError(name)
        try:
            return self._fields[name]
        except KeyError:
            raise AttributeError(name) from None

    def __str__(self) -> str:
        if self._text is None:
            self._text = str(self._ast)
        return self._text


@lru_cache(maxsize=8192)
def _statements(text: str, origin: str) -> tuple[_Node, ...]:
    """The statements of `text` as plain data, without comments and #program parts."""
    skip = (cast.ASTType.Comment, cast.ASTType.Program)
    return tuple(_Node(s) for s in parse_statements(text, origin) if s.ast_type not in skip)


def _nodes(node: _Node, stop: frozenset = frozenset()) -> Iterator[_Node]:
    """The node and its descendants, parents first; not below a node whose type is in `stop`."""
    yield node
    if node.ast_type not in stop:
        for child in node.children:
            yield from _nodes(child, stop)


# ---- planner support
# Small helpers for nesyc_cli.planner: rule shapes as plain data, variable substitution, grounding queries.


@dataclass(frozen=True)
class RuleShape:
    """What the planner needs to know about one statement, as plain data.

    Time references are the second arguments of holds/2, -holds/2 and action/2, as (variable, offset).
    `necessary` is set for a precondition `:- action(a(X1,..,Xn),T), not L.` whose only other literal is
    one negated atom L, with distinct variables as the action's arguments: (name, variables, T, L, the
    variables of L outside arithmetic).
    """

    statement: str  # "rule", "show" or "other"
    time_refs: tuple[tuple[str | None, int], ...] = ()
    head_refs: tuple[tuple[str | None, int], ...] = ()
    action_refs: tuple[tuple[str | None, int], ...] = ()
    actions: tuple[tuple[str, int], ...] = ()
    fluents: tuple[tuple[str, int], ...] = ()
    necessary: tuple[str, tuple[str, ...], str, str, tuple[str, ...]] | None = None
    head_fluents: tuple[tuple[str, int], ...] = ()  # fluents of positive holds/2 atoms in the head


def _time_ref(term: cast.AST) -> tuple[str | None, int] | None:
    """(variable, offset) of a time argument T, T+k or T-k; (None, n) for a number; None otherwise."""
    if term.ast_type == cast.ASTType.Variable:
        return term.name, 0
    if term.ast_type == cast.ASTType.SymbolicTerm and term.symbol.type == clingo.SymbolType.Number:
        return None, term.symbol.number
    if (
        term.ast_type == cast.ASTType.BinaryOperation
        and term.left.ast_type == cast.ASTType.Variable
        and term.right.ast_type == cast.ASTType.SymbolicTerm
        and term.right.symbol.type == clingo.SymbolType.Number
    ):
        sign = {cast.BinaryOperator.Plus: 1, cast.BinaryOperator.Minus: -1}.get(term.operator_type)
        if sign is not None:
            return term.left.name, sign * term.right.symbol.number
    return None


class _Collect:
    def __init__(self) -> None:
        self.refs: list[tuple[str | None, int]] = []
        self.actions: list[tuple[tuple[str, int] | None, tuple[str | None, int]]] = []
        self.fluents: set[tuple[str, int]] = set()
        self.positive: set[tuple[str, int]] = set()
        self.bad: list[str] = []

    def __call__(self, node: _Node) -> None:
        for atom in _nodes(node, _ATOM):
            if atom.ast_type == cast.ASTType.SymbolicAtom:
                self.atom(atom)

    def atom(self, node: _Node) -> None:
        fn, negated = function_of(node.symbol)
        if fn is None or fn.name not in ("holds", "action") or len(fn.arguments) != 2:
            return
        ref = _time_ref(fn.arguments[1])
        if ref is None:
            self.bad.append(str(fn.arguments[1]))
            return
        self.refs.append(ref)
        first = fn.arguments[0]
        signature = None
        if first.ast_type == cast.ASTType.Function and first.name:
            signature = (first.name, len(first.arguments))
        elif first.ast_type == cast.ASTType.SymbolicTerm and first.symbol.type == clingo.SymbolType.Function:
            signature = (first.symbol.name, len(first.symbol.arguments))
        if fn.name == "holds" and signature:
            self.fluents.add(signature)
            if not negated:
                self.positive.add(signature)
        elif fn.name == "action":
            self.actions.append((signature, ref))


_ATOM = frozenset({cast.ASTType.SymbolicAtom})


def _binding_variables(node: cast.AST) -> list[str]:
    """Variables of a term that a positive literal binds (not those inside arithmetic)."""
    if node.ast_type == cast.ASTType.Variable:
        return [] if node.name == "_" else [node.name]
    if node.ast_type in (cast.ASTType.Function, cast.ASTType.Pool):
        items = node.arguments
        return [v for a in items for v in _binding_variables(a)]
    if node.ast_type == cast.ASTType.UnaryOperation and node.operator_type == cast.UnaryOperator.Minus:
        return _binding_variables(node.argument)
    if node.ast_type == cast.ASTType.SymbolicAtom:
        return _binding_variables(node.symbol)
    return []


def _necessary(body: Sequence[cast.AST]) -> tuple | None:
    if len(body) != 2:
        return None
    for first, second in ((body[0], body[1]), (body[1], body[0])):
        fn = positive_atom(first, "action", 2)
        if (
            fn is None
            or second.ast_type != cast.ASTType.Literal
            or second.sign != cast.Sign.Negation
            or second.atom.ast_type != cast.ASTType.SymbolicAtom
        ):
            continue
        act, time = fn.arguments
        if act.ast_type != cast.ASTType.Function or time.ast_type != cast.ASTType.Variable or not act.name:
            return None
        names = [a.name if a.ast_type == cast.ASTType.Variable else None for a in act.arguments]
        if None in names or "_" in names or len(set(names)) != len(names) or time.name in names:
            return None
        return (act.name, tuple(names), time.name, str(second.atom), tuple(_binding_variables(second.atom)))
    return None


def rule_shape(rule: Rule) -> RuleShape:
    """Time references, action signatures, fluent signatures and a necessary precondition of one rule."""
    statements = _statements(rule.text, rule.origin)
    if len(statements) != 1:
        raise RuleError("expected one statement", rule.origin, rule.line)
    statement = statements[0]
    if statement.ast_type in (cast.ASTType.ShowSignature, cast.ASTType.ShowTerm):
        return RuleShape("show")
    if statement.ast_type != cast.ASTType.Rule:
        return RuleShape("other")
    head, body = _Collect(), _Collect()
    head(statement.head)
    for literal in statement.body:
        body(literal)
    if head.bad or body.bad:
        raise RuleError(
            f"unsupported time argument {(head.bad or body.bad)[0]}: use T, T+1 or a number",
            rule.origin,
            rule.line,
        )
    actions = tuple(sorted({s for s, _ in head.actions + body.actions if s}))
    return RuleShape(
        "rule",
        tuple(head.refs + body.refs),
        tuple(head.refs),
        tuple(r for _, r in body.actions),
        actions,
        tuple(sorted(head.fluents | body.fluents)),
        _necessary(statement.body),
        tuple(sorted(head.positive)),
    )


# a string literal (kept as it is) or a variable name, in clingo's printing of a statement
_STRING_OR_VARIABLE = re.compile(r'"(?:[^"\\]|\\.)*"|(?<![A-Za-z0-9_\'])_*[A-Z][A-Za-z0-9_\']*')
_TERMS: dict[str, str] = {}


def _term_text(text: str) -> str:
    """A term as clingo prints it (`t-1` as `(t-1)`), as the substituted statement would show it."""
    if text not in _TERMS:
        statements = parse_statements(f"__t({text}).", "<term>")
        _TERMS[text] = str(statements[-1].head.atom.symbol.arguments[0])
    return _TERMS[text]


def _replace_variables(printed: str, mapping: dict[str, str]) -> str:
    """Clingo's printing is compositional, so replacing the variables in the printed statement gives the
    printing of the substituted one, without walking the AST (each step through it crosses cffi)."""
    terms = {k: _term_text(v) for k, v in mapping.items()}
    return _STRING_OR_VARIABLE.sub(lambda m: terms.get(m[0], m[0]), printed)


def substitute(text: str, mapping: dict[str, str], origin: str = "<rule>") -> str:
    """Rule text with variables replaced by terms, e.g. T -> t-1 (clingo prints the result)."""
    return "\n".join(_replace_variables(str(statement), mapping) for statement in _statements(text, origin))


def substitute_literal(text: str, mapping: dict[str, str]) -> str:
    """One body literal (e.g. `holds(on(X,Y),T)`) with variables replaced by terms."""
    statement = [s for s in _statements(f":- {text}.", "<literal>") if s.ast_type == cast.ASTType.Rule][0]
    return _replace_variables(str(statement.body[0]), mapping)


# ---- the delete relaxation of a rule (the planner's reachability and relevance analysis)


@dataclass(frozen=True)
class Relaxed:
    """A rule read without time and without its negative fluent literals.

    `action` is the action term of `action(A,T)` in the body, `head` the fluent of a `holds`/`-holds` head
    (`deletes` for `-holds`), `body` the positive literals with `holds(F,_)` written `<atom>(F)`, every other
    literal kept except those on fluents, `positive` and `negative` the fluents of the body's `holds` and
    `not holds` literals.
    """

    action: str | None
    head: str | None
    deletes: bool
    body: tuple[str, ...]
    positive: tuple[str, ...]
    negative: tuple[str, ...]


def relax(rule: Rule, atom: str) -> Relaxed | None:
    """The relaxation of one rule, with `atom(F)` for `holds(F,_)`; None when a literal does not fit it."""
    statements = [s for s in _statements(rule.text, rule.origin) if s.ast_type == cast.ASTType.Rule]
    if len(statements) != 1:
        return None
    statement = statements[0]
    head, deletes = None, False
    if (
        statement.head.ast_type == cast.ASTType.Literal
        and statement.head.atom.ast_type == cast.ASTType.SymbolicAtom
    ):
        fn, deletes = function_of(statement.head.atom.symbol)
        if fn is None or fn.name != "holds" or len(fn.arguments) != 2:
            return None
        head = str(fn.arguments[0])
    elif not (
        statement.head.ast_type == cast.ASTType.Literal
        and statement.head.atom.ast_type == cast.ASTType.BooleanConstant
    ):
        return None
    action, body, positive, negative = None, [], [], []
    times: set[str] = set()
    for literal in statement.body:
        if literal.ast_type != cast.ASTType.Literal:
            return None
        fn = None
        if literal.atom.ast_type == cast.ASTType.SymbolicAtom:
            fn, negated = function_of(literal.atom.symbol)
        if fn is None or fn.name not in ("holds", "action") or len(fn.arguments) != 2:
            body.append(str(literal))
            continue
        times.update(v for v, _ in [_time_ref(fn.arguments[1]) or (None, 0)] if v)
        if fn.name == "action":
            if literal.sign != cast.Sign.NoSign or negated or action is not None:
                return None
            action = str(fn.arguments[0])
            continue
        if negated:  # -holds: a positive one may be all that binds a variable; none fits the relaxation
            return None
        if literal.sign == cast.Sign.NoSign:
            positive.append(str(fn.arguments[0]))
            body.append(f"{atom}({fn.arguments[0]})")
        else:
            negative.append(str(fn.arguments[0]))
    if any(re.search(rf"\b{v}\b", text) for v in times for text in body if not text.startswith(f"{atom}(")):
        return None  # time reaches into another predicate: its relaxation is not this rule's
    return Relaxed(action, head, deletes, tuple(body), tuple(positive), tuple(negative))


# ---- projecting an action's own variables out of an effect (the planner's step grounding)


def _variables(node: _Node) -> list[str]:
    return [n.name for n in _nodes(node) if n.ast_type == cast.ASTType.Variable]


def project_action(text: str, origin: str = "<rule>") -> list[str]:
    """An effect rule whose action atom has variables no other literal names, while the head names
    variables the action does not (a go_to's delete of wherever the robot was), as two rules: the action
    projected onto its other arguments, and the rule over that projection; so the step grounds actions
    plus fluents, not their product. The rule's text alone when it has no such shape."""
    statements = [s for s in _statements(text, origin) if s.ast_type == cast.ASTType.Rule]
    if len(statements) != 1:
        return [text]
    rule = statements[0]
    actions = [i for i, lit in enumerate(rule.body) if positive_atom(lit, "action", 2) is not None]
    if len(actions) != 1:
        return [text]
    index = actions[0]
    fn = positive_atom(rule.body[index], "action", 2)
    assert fn is not None
    act, time = fn.arguments
    if act.ast_type != cast.ASTType.Function or not act.arguments:
        return [text]
    names = [a.name if a.ast_type == cast.ASTType.Variable else None for a in act.arguments]
    if None in names or "_" in names or len(set(names)) != len(names):
        return [text]
    others = set(_variables(rule.head))
    for i, literal in enumerate(rule.body):
        if i != index:
            others.update(_variables(literal))
    local = [n for n in names if n not in others]
    if not local or set(_variables(rule.head)) <= set(names):
        return [text]
    kept = [n for n in names if n in others]
    name = f"__pa_{act.name}_{len(names)}_" + "".join(str(i) for i, n in enumerate(names) if n in others)
    arguments = ", ".join([*kept, str(time)])
    projection = f"{name}({arguments}) :- {rule.body[index]}."
    body = [str(lit) for i, lit in enumerate(rule.body) if i != index]
    return [projection, f"{rule.head} :- {'; '.join([f'{name}({arguments})', *body])}."]


# ---- what keeps objects from being interchangeable (the planner's symmetry reduction)


@dataclass(frozen=True)
class Symbols:
    """The constants a rule names (names of zero-arity terms and strings) and whether it orders terms
    (`<`, `>=`, #min, #max), which a permutation of objects does not preserve."""

    constants: frozenset[str]
    ordered: bool


_ORDERED_AGGREGATES = {cast.AggregateFunction.Min, cast.AggregateFunction.Max}


class _Symbols:
    def __init__(self) -> None:
        self.constants: set[str] = set()
        self.ordered = False

    def _symbol(self, symbol: _Symbol) -> None:
        if symbol.type == clingo.SymbolType.Function:
            if not symbol.arguments:
                self.constants.add(symbol.name)
            for argument in symbol.arguments:
                self._symbol(argument)
        elif symbol.type == clingo.SymbolType.String:
            self.constants.add(str(symbol))

    def __call__(self, statement: _Node) -> None:
        for node in _nodes(statement):
            kind = node.ast_type
            if kind == cast.ASTType.SymbolicTerm:
                self._symbol(node.symbol)
            elif kind == cast.ASTType.Function and not node.arguments:
                self.constants.add(node.name)
            elif kind == cast.ASTType.Guard:
                self.ordered |= node.comparison not in (
                    cast.ComparisonOperator.Equal,
                    cast.ComparisonOperator.NotEqual,
                )
            elif kind in (cast.ASTType.BodyAggregate, cast.ASTType.HeadAggregate):
                self.ordered |= node.function in _ORDERED_AGGREGATES


def rule_symbols(rule: Rule) -> Symbols:
    """The constants of a rule and whether it compares terms by order."""
    visitor = _Symbols()
    for statement in _statements(rule.text, rule.origin):
        visitor(statement)
    return Symbols(frozenset(visitor.constants), visitor.ordered)
