"""Rule programs from text: validation of untrusted input and classification into rules.

Rules from outside are untrusted: anything clingo would execute or read is refused.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import dataclass, field

import clingo
import clingo.ast as cast

from nesyc_cli.errors import RuleError
from nesyc_cli.formats.records import read_text, source_name
from nesyc_cli.logic.terms import MAX_DEPTH, too_deep_line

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
            raise RuleError(
                "@-terms are not allowed: they call script functions; use plain terms", origin, line
            )
        raise RuleError(_FORBIDDEN[match.group(1)], origin, line)


class Log:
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
                reason = (
                    f"unsafe variable{'s' if len(names) > 1 else ''} {', '.join(names)}: each variable "
                    "must also occur in a positive body literal"
                )
            elif rest and reason.endswith(":"):
                reason = f"{reason} {rest[0].strip()}"
            return RuleError(reason, origin, int(m.group(1)) + line_offset)
        return None


def refuse_non_ascii(text: str, origin: str) -> None:
    """Clingo's names are ASCII, and its messages about other bytes crash its logger: refuse them first."""
    if text.isascii():
        return
    for number, line in enumerate(_blank_comments(text).splitlines(), start=1):
        for column, char in enumerate(line, start=1):
            if not char.isascii():
                raise RuleError(
                    f"non-ASCII character {char!r} in column {column}: clingo names are ASCII; "
                    'rename it (e.g. cafe) or quote it as a string ("café")',
                    origin,
                    number,
                )


def parse_statements(text: str, origin: str) -> list[cast.AST]:
    refuse_non_ascii(text, origin)
    log = Log()
    statements: list[cast.AST] = []
    try:
        cast.parse_string(text, statements.append, logger=log, message_limit=5)
    except RuntimeError:
        raise log.first_error(origin) or RuleError("syntax error", origin) from None
    return statements


def _check_safe(text: str, rule_ends: Sequence[tuple[int, int, bool]], origin: str) -> None:
    """Clingo's safety check, without instantiating anything: every rule gets a body atom that is never true.

    `rule_ends` are the (line, column just past the final '.', has a body) of the rules in `text`.
    """
    log = Log()
    control = clingo.Control(["--warn=none"], logger=log, message_limit=5)
    try:
        control.add("base", [], _never_fire(text, rule_ends))
        control.ground([("base", [])])
    except RuntimeError as exc:
        raise log.first_error(origin) or RuleError(str(exc), origin) from None


def _never_fire(text: str, rule_ends: Sequence[tuple[int, int, bool]]) -> str:
    """The text with `__nesyc_never` added to the body of every rule, on the same lines."""
    lines = text.encode().split(b"\n")
    edits: dict[int, list[tuple[int, bytes]]] = {}
    for line, column, has_body in rule_ends:
        extra = b"; __nesyc_never" if has_body else b" :- __nesyc_never"
        edits.setdefault(line - 1, []).append((column - 2, extra))
    for number, inserts in edits.items():
        edited = lines[number]
        for column, extra in sorted(inserts, reverse=True):
            edited = edited[:column] + extra + edited[column:]
        lines[number] = edited
    return b"\n".join(lines).decode()


def function_of(term: cast.AST) -> tuple[cast.AST | None, bool]:
    """The function under a symbolic atom, and whether it is classically negated."""
    if term.ast_type == cast.ASTType.UnaryOperation and term.operator_type == cast.UnaryOperator.Minus:
        inner = term.argument
        return (inner, True) if inner.ast_type == cast.ASTType.Function else (None, True)
    return (term, False) if term.ast_type == cast.ASTType.Function else (None, False)


def positive_atom(literal: cast.AST, name: str, arity: int) -> cast.AST | None:
    if literal.ast_type != cast.ASTType.Literal or literal.sign != cast.Sign.NoSign:
        return None
    if literal.atom.ast_type != cast.ASTType.SymbolicAtom:
        return None
    fn, negated = function_of(literal.atom.symbol)
    if fn is None or negated or fn.name != name or len(fn.arguments) != arity:
        return None
    return fn


def _action_name(body: Sequence[cast.AST]) -> str | None:
    for literal in body:
        fn = positive_atom(literal, "action", 2)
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
    if (
        head.ast_type == cast.ASTType.Literal
        and head.sign == cast.Sign.NoSign
        and head.atom.ast_type == cast.ASTType.SymbolicAtom
    ):
        fn, negated = function_of(head.atom.symbol)
        if (
            fn is not None
            and fn.name == "holds"
            and len(fn.arguments) == 2
            and fn.arguments[1].ast_type == cast.ASTType.BinaryOperation
        ):
            return (DELETE if negated else ADD), action, str(fn.arguments[0])
    return BACKGROUND, None, None


def _source_slice(lines: list[bytes], loc: cast.Location) -> str:
    begin, end = loc.begin, loc.end
    if begin.line == end.line:
        return lines[begin.line - 1][begin.column - 1 : end.column - 1].decode()
    parts = [lines[begin.line - 1][begin.column - 1 :]]
    parts += lines[begin.line : end.line - 1]
    parts.append(lines[end.line - 1][: end.column - 1])
    return b"\n".join(parts).decode()


def load_rules(text: str, origin: str = "<rules>") -> Program:
    """Validate untrusted rule text and split it into classified rules.

    Raises RuleError as ORIGIN:LINE: reason for forbidden constructs, syntax errors and unsafe variables.
    """
    text = text.removeprefix("\ufeff")  # a byte-order mark from some editors is not part of the program
    _refuse_unsafe_constructs(text, origin)
    deep = too_deep_line(text)
    if deep is not None:
        raise RuleError(f"terms nested deeper than {MAX_DEPTH} levels", origin, deep)
    statements = parse_statements(text, origin)
    lines = text.encode().splitlines()  # clingo's columns count bytes
    program = Program()
    comments: dict[int, str] = {}
    rule_ends: list[tuple[int, int, bool]] = []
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
            rule_ends.append((loc.end.line, loc.end.column, bool(statement.body)))
        else:
            rule_kind, action, fluent = BACKGROUND, None, None
        program.rules.append(
            Rule(
                text=_source_slice(lines, loc).strip(),
                kind=rule_kind,
                action=action,
                fluent=fluent,
                line=line,
                origin=origin,
                comment=comment,
            )
        )
    _check_safe(text, rule_ends, origin)
    return program


def load_rule_file(path: str) -> Program:
    return load_rules(read_text(path), source_name(path))


MAX_INTERVAL_ELEMENTS = 10_000


def _interval_elements(node: object) -> int:
    """How many values the intervals in `node` range over together (their product); -1 when unbounded."""
    if isinstance(node, cast.AST):
        total = 1
        if node.ast_type == cast.ASTType.Interval:
            bounds = [node.left, node.right]
            if not all(b.ast_type == cast.ASTType.SymbolicTerm for b in bounds):
                return -1
            low, high = (b.symbol for b in bounds)
            if low.type != clingo.SymbolType.Number or high.type != clingo.SymbolType.Number:
                return -1
            total = max(0, high.number - low.number + 1)
        for key in node.child_keys:
            inner = _interval_elements(getattr(node, key))
            if inner < 0:
                return -1
            total *= max(1, inner)
        return total
    if isinstance(node, Sequence) and not isinstance(node, str):
        total = 1
        for item in node:
            inner = _interval_elements(item)
            if inner < 0:
                return -1
            total *= max(1, inner)
        return total
    return 1


def check_constraint(
    text: str, action: str, origin: str = "<rule>", kinds: tuple[str, ...] = (PRECONDITION,)
) -> str | None:
    """Why untrusted `text` is not one safe rule of `action` of one of `kinds` (by default a precondition
    constraint; pass (PRECONDITION, ADD, DELETE) to take effect rules too), or None.

    The statement is classified from clingo's parser before anything is grounded, so a fact such as
    `p(1..30000000).` is refused unseen, and safety is checked without instantiating anything.
    Intervals are capped too: a kept constraint is grounded with every example when it is scored.
    """
    statement, reason = _one_rule(text, origin)
    if statement is None or _classify(statement)[0] not in kinds or _classify(statement)[1] != action:
        return reason or (
            f"not a precondition constraint of {action}"
            if kinds == (PRECONDITION,)
            else f"not a precondition or effect rule of {action}"
        )
    return _bounded_and_safe(text, statement, origin)


def check_background(text: str, reserved: set[str], origin: str = "<rule>") -> str | None:
    """Why untrusted `text` is not one safe background rule, or None. A background rule may only define
    a new static predicate (its head's name is not in `reserved`, nor holds or action) from statics,
    with no time, so adding it can change no fact the examples or the planner already have."""
    statement, reason = _one_rule(text, origin)
    if statement is None:
        return reason or "not one rule"
    head = statement.head
    fn = None
    if head.ast_type == cast.ASTType.Literal and head.sign == cast.Sign.NoSign:
        if head.atom.ast_type == cast.ASTType.SymbolicAtom:
            fn, negated = function_of(head.atom.symbol)
            fn = None if negated else fn
    if fn is None:
        return "not a rule with one plain head atom"
    if fn.name in reserved | {"holds", "action"}:
        return f"redefines {fn.name}, which the examples already give; define a new predicate instead"
    for literal in statement.body:
        atom = getattr(literal, "atom", None)
        symbol = getattr(atom, "symbol", None) if atom is not None else None
        inner, _ = function_of(symbol) if symbol is not None else (None, False)
        if inner is not None and inner.name in ("holds", "action"):
            return f"uses {inner.name}/2: background rules may only use static predicates"
    return _bounded_and_safe(text, statement, origin)


def _one_rule(text: str, origin: str) -> tuple[cast.AST | None, str | None]:
    try:
        _refuse_unsafe_constructs(text, origin)
        statements = [
            s
            for s in parse_statements(text, origin)
            if s.ast_type not in (cast.ASTType.Comment, cast.ASTType.Program)
        ]
    except RuleError as exc:
        return None, exc.reason
    if len(statements) != 1 or statements[0].ast_type != cast.ASTType.Rule:
        return None, None
    return statements[0], None


def _bounded_and_safe(text: str, statement: cast.AST, origin: str) -> str | None:
    elements = _interval_elements(statement)
    if elements < 0 or elements > MAX_INTERVAL_ELEMENTS:
        size = "unbounded intervals" if elements < 0 else f"intervals over {elements} values"
        return f"{size}; a rule may range over at most {MAX_INTERVAL_ELEMENTS} values with constant bounds"
    end = statement.location.end
    try:
        _check_safe(text, [(end.line, end.column, bool(statement.body))], origin)
    except RuleError as exc:
        return exc.reason
    return None
