"""The one module that talks to clingo.

It loads and validates rule text, runs solves, and turns clingo symbols into plain Python data at
its boundary. Rules from outside are untrusted: anything clingo would execute or read is refused.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path

import clingo
import clingo.ast as cast

from nesyc_cli.errors import InputError, NesycError, RuleError

PRECONDITION, ADD, DELETE, BACKGROUND = "precondition", "add", "delete", "background"
KIND_ORDER = {PRECONDITION: 0, ADD: 1, DELETE: 2, BACKGROUND: 3}
EXAMPLE_VAR = "NESYC_E"

_FORBIDDEN = {
    "include": "#include is not allowed: nesyc never reads other files from a rule file; paste the rules in",
    "script": "#script is not allowed: nesyc never runs code from a rule file; remove the block",
    "external": "#external is not allowed in rules: externals belong to the planner; remove the statement",
    "program": "#program is not allowed in rules: the planner places rules in its own parts; remove it",
    "theory": "#theory is not allowed in rules: theory atoms are not supported; remove it",
}
_COMMENT_OR_STRING = re.compile(r'%\*.*?\*%|%[^\n]*|"(?:[^"\\\n]|\\.)*"', re.S)
_DIRECTIVE = re.compile(r"#\s*(include|script|external|program|theory)\b|(@)\s*[a-z_]")
_MESSAGE = re.compile(r"^<(?:string|block)>:(\d+):(\d+)(?:-[\d:]+)?: (error|info|warning): (.*)$")


@dataclass(frozen=True)
class Rule:
    """One statement of a rule program, as plain data."""

    text: str
    kind: str
    action: str | None = None
    fluent: str | None = None
    line: int = 0
    origin: str = "<rules>"
    comment: str = ""

    @property
    def sort_key(self) -> tuple:
        return (self.action or "~", KIND_ORDER[self.kind], self.text)


@dataclass
class Program:
    rules: list[Rule] = field(default_factory=list)

    def of_kind(self, *kinds: str) -> list[Rule]:
        return [r for r in self.rules if r.kind in kinds]

    @property
    def text(self) -> str:
        return "\n".join(r.text for r in self.rules) + ("\n" if self.rules else "")


# ---------------------------------------------------------------- validation


def _blank_comments(text: str) -> str:
    """Replace comments and strings by spaces, keeping line and column positions."""
    return _COMMENT_OR_STRING.sub(lambda m: re.sub(r"[^\n]", " ", m.group(0)), text)


def _refuse_unsafe_constructs(text: str, origin: str) -> None:
    for match in _DIRECTIVE.finditer(_blank_comments(text)):
        line = text.count("\n", 0, match.start()) + 1
        if match.group(2):
            raise RuleError("@-terms are not allowed: they call script functions; use plain terms", origin, line)
        raise RuleError(_FORBIDDEN[match.group(1)], origin, line)


class _Log:
    def __init__(self) -> None:
        self.messages: list[str] = []

    def __call__(self, code: clingo.MessageCode, message: str) -> None:
        self.messages.append(message)

    def first_error(self, origin: str, line_offset: int = 0) -> RuleError | None:
        for message in self.messages:
            head, *rest = message.strip().splitlines()
            m = _MESSAGE.match(head)
            if not m or m.group(3) != "error":
                continue
            reason = m.group(4)
            if reason.startswith("unsafe variables"):
                names = sorted(set(re.findall(r"'([^']+)' is unsafe", message)))
                reason = (f"unsafe variable{'s' if len(names) > 1 else ''} {', '.join(names)}: each variable "
                          "must also occur in a positive body literal")
            elif rest and reason.endswith(":"):
                reason = f"{reason} {rest[0].strip()}"
            return RuleError(reason, origin, int(m.group(1)) + line_offset)
        return None


def _parse_statements(text: str, origin: str) -> list[cast.AST]:
    log = _Log()
    statements: list[cast.AST] = []
    try:
        cast.parse_string(text, statements.append, logger=log, message_limit=5)
    except RuntimeError:
        raise log.first_error(origin) or RuleError("syntax error", origin) from None
    return statements


def _check_grounds(text: str, origin: str) -> None:
    log = _Log()
    control = clingo.Control(["--warn=none"], logger=log, message_limit=5)
    try:
        control.add("base", [], text)
        control.ground([("base", [])])
    except RuntimeError as exc:
        raise log.first_error(origin) or RuleError(str(exc), origin) from None


def _function(term: cast.AST) -> tuple[cast.AST | None, bool]:
    """The function under a symbolic atom, and whether it is classically negated."""
    if term.ast_type == cast.ASTType.UnaryOperation and term.operator_type == cast.UnaryOperator.Minus:
        inner = term.argument
        return (inner, True) if inner.ast_type == cast.ASTType.Function else (None, True)
    return (term, False) if term.ast_type == cast.ASTType.Function else (None, False)


def _positive_atom(literal: cast.AST, name: str, arity: int) -> cast.AST | None:
    if literal.ast_type != cast.ASTType.Literal or literal.sign != cast.Sign.NoSign:
        return None
    if literal.atom.ast_type != cast.ASTType.SymbolicAtom:
        return None
    fn, negated = _function(literal.atom.symbol)
    if fn is None or negated or fn.name != name or len(fn.arguments) != arity:
        return None
    return fn


def _action_name(body: Sequence[cast.AST]) -> str | None:
    for literal in body:
        fn = _positive_atom(literal, "action", 2)
        if fn is not None:
            act = fn.arguments[0]
            if act.ast_type == cast.ASTType.Function:
                return act.name
            if act.ast_type == cast.ASTType.SymbolicTerm:
                return str(act.symbol)
    return None


def _classify(statement: cast.AST) -> tuple[str, str | None, str | None]:
    head, body = statement.head, statement.body
    action = _action_name(body)
    if head.ast_type == cast.ASTType.Literal and head.atom.ast_type == cast.ASTType.BooleanConstant:
        return (PRECONDITION, action, None) if action and not head.atom.value else (BACKGROUND, None, None)
    if head.ast_type == cast.ASTType.Literal and head.sign == cast.Sign.NoSign and \
            head.atom.ast_type == cast.ASTType.SymbolicAtom:
        fn, negated = _function(head.atom.symbol)
        if fn is not None and fn.name == "holds" and len(fn.arguments) == 2 and \
                fn.arguments[1].ast_type == cast.ASTType.BinaryOperation:
            return (DELETE if negated else ADD), action, str(fn.arguments[0])
    return BACKGROUND, None, None


def _source_slice(lines: list[str], loc: cast.Location) -> str:
    begin, end = loc.begin, loc.end
    if begin.line == end.line:
        return lines[begin.line - 1][begin.column - 1:end.column - 1]
    parts = [lines[begin.line - 1][begin.column - 1:]]
    parts += lines[begin.line:end.line - 1]
    parts.append(lines[end.line - 1][:end.column - 1])
    return "\n".join(parts)


def load_rules(text: str, origin: str = "<rules>") -> Program:
    """Validate untrusted rule text and split it into classified rules.

    Raises RuleError as ORIGIN:LINE: reason for forbidden constructs, syntax errors and unsafe variables.
    """
    _refuse_unsafe_constructs(text, origin)
    statements = _parse_statements(text, origin)
    _check_grounds(text, origin)
    lines = text.splitlines()
    program = Program()
    comments: dict[int, str] = {}
    for statement in statements:
        kind = statement.ast_type
        if kind == cast.ASTType.Comment:
            comments[statement.location.end.line] = str(statement.value).strip()
            continue
        if kind == cast.ASTType.Program:
            continue
        loc = statement.location
        line = loc.begin.line
        comment = comments.get(line - 1, "")
        if kind == cast.ASTType.Rule:
            rule_kind, action, fluent = _classify(statement)
        else:
            rule_kind, action, fluent = BACKGROUND, None, None
        program.rules.append(Rule(text=_source_slice(lines, loc).strip(), kind=rule_kind, action=action,
                                  fluent=fluent, line=line, origin=origin, comment=comment))
    return program


def load_rule_file(path: str) -> Program:
    if path == "-":
        import sys

        return load_rules(sys.stdin.read(), "<stdin>")
    try:
        text = Path(path).read_text(encoding="utf-8")
    except FileNotFoundError:
        raise InputError("no such rule file; check the path", path) from None
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"cannot read rule file: {exc}", path) from None
    return load_rules(text, path)


def check_syntax(text: str, origin: str = "<rule>") -> str | None:
    """The reason why `text` is not a valid, safe rule program, or None."""
    try:
        load_rules(text, origin)
    except RuleError as exc:
        return str(exc)
    return None


# ---------------------------------------------------------------- symbols to plain data


def symbol_value(symbol: clingo.Symbol):
    """A clingo symbol as plain data: int, str, or (name, args) tuples."""
    if symbol.type == clingo.SymbolType.Number:
        return symbol.number
    if symbol.type == clingo.SymbolType.String:
        return symbol.string
    if symbol.type == clingo.SymbolType.Function:
        if not symbol.arguments:
            return ("-" if symbol.negative else "") + symbol.name
        return (("-" if symbol.negative else "") + symbol.name,
                tuple(symbol_value(a) for a in symbol.arguments))
    return str(symbol)


# ---------------------------------------------------------------- solving


@dataclass
class SolveResult:
    satisfiable: bool | None
    models: list[list[str]]
    timed_out: bool = False
    statistics: dict = field(default_factory=dict)


class Solver:
    """A thin wrapper of clingo.Control for multi-shot solving with plain-data answers."""

    def __init__(self, options: Iterable[str] = ()):
        self._log = _Log()
        try:
            self._control = clingo.Control(["--warn=none", *options], logger=self._log, message_limit=5)
        except RuntimeError as exc:
            raise NesycError(f"bad clingo option in {' '.join(options)}: {exc}") from None

    def add(self, text: str, part: str = "base", params: Sequence[str] = (), origin: str = "<program>") -> None:
        try:
            self._control.add(part, list(params), text)
        except RuntimeError:
            raise self._log.first_error(origin) or RuleError("syntax error", origin) from None

    def ground(self, parts: Sequence[tuple[str, Sequence[int]]], origin: str = "<program>") -> None:
        try:
            self._control.ground([(name, [clingo.Number(a) for a in args]) for name, args in parts])
        except RuntimeError:
            raise self._log.first_error(origin) or RuleError("grounding failed", origin) from None

    def set_external(self, atom: str, value: bool | None) -> None:
        symbol = clingo.parse_term(atom)
        if value is None:
            self._control.release_external(symbol)
        else:
            self._control.assign_external(symbol, value)

    def solve(self, models: int = 1, timeout: float | None = None, shown_only: bool = True) -> SolveResult:
        self._control.configuration.solve.models = models
        found: list[list[str]] = []

        def on_model(model: clingo.Model) -> None:
            found.append(sorted(str(s) for s in model.symbols(shown=shown_only, atoms=not shown_only)))

        with self._control.solve(on_model=on_model, async_=True) as handle:
            finished = handle.wait(timeout) if timeout is not None else (handle.wait() or True)
            if not finished:
                handle.cancel()
                return SolveResult(None, found, timed_out=True)
            outcome = handle.get()
        return SolveResult(bool(outcome.satisfiable), found)

    def statistics(self) -> dict:
        return dict(self._control.statistics.get("summary", {}))


def solve_text(text: str, options: Iterable[str] = (), models: int = 1) -> SolveResult:
    solver = Solver(options)
    solver.add(text)
    solver.ground([("base", [])])
    return solver.solve(models=models)


# ---------------------------------------------------------------- batch evaluation


class _AddExampleArgument(cast.Transformer):
    """Give every predicate atom an example argument, so one program evaluates all examples at once."""

    def __init__(self, variable: cast.AST):
        self.variable = variable

    def visit_SymbolicAtom(self, node: cast.AST) -> cast.AST:
        term = node.symbol
        if term.ast_type == cast.ASTType.UnaryOperation:
            inner = term.argument
            if inner.ast_type == cast.ASTType.Function:
                return node.update(symbol=term.update(argument=self._extend(inner)))
            return node
        if term.ast_type == cast.ASTType.Function:
            return node.update(symbol=self._extend(term))
        if term.ast_type == cast.ASTType.SymbolicTerm and term.symbol.type == clingo.SymbolType.Function:
            return node.update(symbol=cast.Function(term.location, term.symbol.name, [self.variable], 0))
        return node

    def _extend(self, fn: cast.AST) -> cast.AST:
        return fn.update(arguments=[self.variable, *fn.arguments])


_INDEX = "__NESYC_INDEX__"


@lru_cache(maxsize=100_000)
def _batch_statements(text: str, origin: str, kind: str, fluent: str | None) -> tuple[str, ...]:
    """One rule rewritten for batch evaluation, with a placeholder for its index (cached by text)."""
    pos = cast.Position("<batch>", 1, 1)
    transformer = _AddExampleArgument(cast.Variable(cast.Location(pos, pos), EXAMPLE_VAR))
    out: list[str] = []
    for statement in _parse_statements(text, origin):
        if statement.ast_type != cast.ASTType.Rule:
            continue
        body = "; ".join([f"__ex({EXAMPLE_VAR})"] + [str(transformer(b)) for b in statement.body])
        if kind == PRECONDITION:
            out.append(f"__viol({EXAMPLE_VAR},{_INDEX}) :- {body}.")
        elif kind in (ADD, DELETE):
            out.append(f"__{kind}({EXAMPLE_VAR},{_INDEX},{fluent}) :- {body}.")
        else:
            head = statement.head
            if head.ast_type == cast.ASTType.Literal and head.atom.ast_type == cast.ASTType.BooleanConstant:
                out.append(f"__bgviol({EXAMPLE_VAR},{_INDEX}) :- {body}.")
            else:
                out.append(f"{transformer(head)} :- {body}.")
    return tuple(out)


def _batch_text(rules: Sequence[Rule]) -> str:
    """Rewrite rules so that violations and effects are reported per example and per rule index."""
    out = [statement.replace(_INDEX, str(index))
           for index, rule in enumerate(rules)
           for statement in _batch_statements(rule.text, rule.origin, rule.kind, rule.fluent)]
    out.append("#show __viol/2. #show __bgviol/2. #show __add/3. #show __delete/3.")
    return "\n".join(out)


def example_facts(index: int, state: Iterable[str], action: str | None, statics: Iterable[str]) -> str:
    """The interpretation of one transition, with the example argument added."""
    parts = [f"__ex({index})."]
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


def evaluate_batch(rules: Sequence[Rule], facts: str, options: Iterable[str] = ()) -> BatchOutcome:
    """Ground all rules against all examples' facts in one program and solve once."""
    solver = Solver(options)
    solver.add(facts, origin="<examples>")
    solver.add(_batch_text(rules), origin="<rules>")
    solver.ground([("base", [])])
    result = solver.solve(models=1, shown_only=True)
    outcome = BatchOutcome({i: set() for i in range(len(rules))}, {}, {}, set())
    if not result.models:
        raise RuleError("the background knowledge has no answer set on these examples; check its constraints")
    for text in result.models[0]:
        value = clingo.parse_term(text)
        args = value.arguments
        if value.name == "__viol":
            outcome.violations[args[1].number].add(args[0].number)
        elif value.name == "__bgviol":
            outcome.background_violations.add(args[0].number)
        else:
            target = outcome.adds if value.name == "__add" else outcome.deletes
            target.setdefault(args[1].number, {}).setdefault(args[0].number, set()).add(str(args[2]))
    return outcome


def evaluate_one(rules_text: str, state: Iterable[str], action: str, statics: Iterable[str],
                 options: Iterable[str] = ()) -> tuple[bool, set[str], set[str]]:
    """Reference semantics: one solve of the rule text on one transition's interpretation.

    Returns (admitted, fluents added at time 1, fluents deleted at time 1).
    """
    facts = " ".join([f"holds({f},0)." for f in state] + [f"action({action},0)."] + [f"{s}." for s in statics])
    result = solve_text(rules_text + "\n" + facts + "\n#show holds/2. #show -holds/2.", options)
    admitted = bool(result.satisfiable)
    if not admitted:
        effect_text = "\n".join(line for line in _strip_constraints(rules_text))
        result = solve_text(effect_text + "\n" + facts + "\n#show holds/2. #show -holds/2.", options)
    adds, deletes = set(), set()
    for text in result.models[0] if result.models else []:
        value = clingo.parse_term(text)
        if value.name == "holds" and value.arguments[1].number == 1:
            (deletes if value.negative else adds).add(str(value.arguments[0]))
    return admitted, adds, deletes


def _strip_constraints(rules_text: str) -> list[str]:
    program = load_rules(rules_text)
    return [r.text for r in program.rules if r.kind != PRECONDITION and not r.text.startswith(":-")]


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
    if term.ast_type == cast.ASTType.BinaryOperation and term.left.ast_type == cast.ASTType.Variable and \
            term.right.ast_type == cast.ASTType.SymbolicTerm and \
            term.right.symbol.type == clingo.SymbolType.Number:
        sign = {cast.BinaryOperator.Plus: 1, cast.BinaryOperator.Minus: -1}.get(term.operator_type)
        if sign is not None:
            return term.left.name, sign * term.right.symbol.number
    return None


class _Collect(cast.Transformer):
    def __init__(self) -> None:
        self.refs: list[tuple[str | None, int]] = []
        self.actions: list[tuple[tuple[str, int] | None, tuple[str | None, int]]] = []
        self.fluents: set[tuple[str, int]] = set()
        self.positive: set[tuple[str, int]] = set()
        self.bad: list[str] = []

    def visit_SymbolicAtom(self, node: cast.AST) -> cast.AST:
        fn, negated = _function(node.symbol)
        if fn is None or fn.name not in ("holds", "action") or len(fn.arguments) != 2:
            return node
        ref = _time_ref(fn.arguments[1])
        if ref is None:
            self.bad.append(str(fn.arguments[1]))
            return node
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
        return node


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
        fn = _positive_atom(first, "action", 2)
        if fn is None or second.ast_type != cast.ASTType.Literal or second.sign != cast.Sign.Negation or \
                second.atom.ast_type != cast.ASTType.SymbolicAtom:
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
    statements = [s for s in _parse_statements(rule.text, rule.origin)
                  if s.ast_type not in (cast.ASTType.Comment, cast.ASTType.Program)]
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
        raise RuleError(f"unsupported time argument {(head.bad or body.bad)[0]}: use T, T+1 or a number",
                        rule.origin, rule.line)
    actions = tuple(sorted({s for s, _ in head.actions + body.actions if s}))
    return RuleShape("rule", tuple(head.refs + body.refs), tuple(head.refs),
                     tuple(r for _, r in body.actions), actions,
                     tuple(sorted(head.fluents | body.fluents)), _necessary(statement.body),
                     tuple(sorted(head.positive)))


class _Substitute(cast.Transformer):
    def __init__(self, mapping: dict[str, cast.AST]):
        self.mapping = mapping

    def visit_Variable(self, node: cast.AST) -> cast.AST:
        return self.mapping.get(node.name, node)


_TERMS: dict[str, cast.AST] = {}


def _term_ast(text: str) -> cast.AST:
    if text not in _TERMS:
        statements = _parse_statements(f"__t({text}).", "<term>")
        _TERMS[text] = statements[-1].head.atom.symbol.arguments[0]
    return _TERMS[text]


def substitute(text: str, mapping: dict[str, str], origin: str = "<rule>") -> str:
    """Rule text with variables replaced by terms, e.g. T -> t-1 (clingo prints the result)."""
    transformer = _Substitute({k: _term_ast(v) for k, v in mapping.items()})
    out = []
    for statement in _parse_statements(text, origin):
        if statement.ast_type == cast.ASTType.Rule:
            out.append(str(transformer(statement)))
        elif statement.ast_type != cast.ASTType.Program and statement.ast_type != cast.ASTType.Comment:
            out.append(str(transformer(statement)))
    return "\n".join(out)


def substitute_literal(text: str, mapping: dict[str, str]) -> str:
    """One body literal (e.g. `holds(on(X,Y),T)`) with variables replaced by terms."""
    statement = [s for s in _parse_statements(f":- {text}.", "<literal>") if s.ast_type == cast.ASTType.Rule][0]
    transformer = _Substitute({k: _term_ast(v) for k, v in mapping.items()})
    return str(transformer(statement.body[0]))


def grounded_count(solver: Solver) -> int:
    """How many atoms the grounding holds so far."""
    return len(solver._control.symbolic_atoms)


def grounded_atoms(solver: Solver, atoms: Iterable[str]) -> list[bool]:
    """For each ground atom text, whether the grounder produced it (it may be true in some answer)."""
    symbolic = solver._control.symbolic_atoms
    return [clingo.parse_term(a) in symbolic for a in atoms]


def grounded_at(solver: Solver, name: str, arity: int, time: int, positive: bool = True) -> set[str]:
    """First arguments of the ground atoms name(X,...,time) (classically negated with positive=False)."""
    out = set()
    for atom in solver._control.symbolic_atoms.by_signature(name, arity, positive):
        args = atom.symbol.arguments
        if args[-1].type == clingo.SymbolType.Number and args[-1].number == time:
            out.add(str(args[0]))
    return out
