"""Rules as data: literals, bodies and heads, and the one printer of rule text.

The learner builds its rules here and prints them; it never re-reads its own text. Text from outside
(a rule file, a model's reply) is validated by `nesyc_cli.asp` first and read with `parse_rule`, without
clingo. The printer writes what the rule files hold: `:- action(open(R),T), not openable(R).`,
`-holds(at(O,L),T+1) :- action(pick_up(O,L),T).`, `holds(robot_at(Y1),T), Y1 != L`.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

from nesyc_cli.logic.terms import INFIX, Term, TermSyntaxError, rename, variables

COMPARISONS = ("==", "!=", "<=", ">=", "=", "<", ">")
TIME = Term("T")
NEXT_TIME = Term("+", (TIME, 1))

_TOKEN = re.compile(
    r'\s*(?:(\d+)|("(?:[^"\\]|\\.)*")|([A-Za-z_][A-Za-z0-9_\']*)|(:-|==|!=|<=|>=|\*\*|\.\.|\S))'
)


class RuleSyntaxError(TermSyntaxError):
    """Rule text outside the plain subset read here: aggregates, choices, conditional literals..."""


@dataclass(frozen=True)
class Literal:
    """An atom, possibly under `not`; a comparison is the atom Term(operator, (left, right))."""

    atom: Term
    negated: bool = False

    def __str__(self) -> str:
        if self.is_comparison:
            left, right = self.atom.args
            text = f"{left} {self.atom.name} {right}"
        else:
            text = str(self.atom)
        return f"not {text}" if self.negated else text

    @property
    def is_comparison(self) -> bool:
        return self.atom.name in COMPARISONS and len(self.atom.args) == 2

    @property
    def fluent(self) -> Term | None:
        """F of `holds(F,T)`, else None."""
        if self.atom.name == "holds" and len(self.atom.args) == 2 and isinstance(self.atom.args[0], Term):
            return self.atom.args[0]
        return None

    @property
    def action(self) -> Term | None:
        """A of a positive `action(A,T)`, else None."""
        if self.negated or self.atom.name != "action" or len(self.atom.args) != 2:
            return None
        action = self.atom.args[0]
        return action if isinstance(action, Term) else None

    @property
    def variables(self) -> set[str]:
        return variables(self.atom)

    def renamed(self, mapping: dict[str, Term | int]) -> Literal:
        renamed = rename(self.atom, mapping)
        assert isinstance(renamed, Term)
        return Literal(renamed, self.negated)


def holds(fluent: Term, time: Term = TIME, negated: bool = False) -> Literal:
    return Literal(Term("holds", (fluent, time)), negated)


def comparison(left: Term | int, operator: str, right: Term | int) -> Literal:
    return Literal(Term(operator, (left, right)))


def action_literal(action: Term) -> Literal:
    return Literal(Term("action", (action, TIME)))


def effect_head(fluent: Term, deletes: bool) -> Literal:
    """`holds(F,T+1)`, or `-holds(F,T+1)` for a delete."""
    atom = Term("holds", (fluent, NEXT_TIME))
    return Literal(Term("-", (atom,)) if deletes else atom)


def print_body(literals: Iterable[Literal]) -> str:
    return ", ".join(str(literal) for literal in literals)


@dataclass(frozen=True)
class Rule:
    """A normal rule or a constraint (no head)."""

    head: Literal | None
    body: tuple[Literal, ...]

    def __str__(self) -> str:
        body = print_body(self.body)
        return f"{self.head} :- {body}." if self.head is not None else f":- {body}."

    @property
    def action(self) -> Term | None:
        """The action of the first positive `action(A,T)` literal."""
        return next((a for a in (literal.action for literal in self.body) if a is not None), None)

    @property
    def conditions(self) -> tuple[Literal, ...]:
        """The body without its action literals."""
        return tuple(literal for literal in self.body if literal.action is None)

    @property
    def deletes(self) -> bool:
        return self.head is not None and self.head.atom.name == "-" and len(self.head.atom.args) == 1


def constraint(action: Term, conditions: Sequence[Literal]) -> Rule:
    return Rule(None, (action_literal(action), *conditions))


def effect(action: Term, fluent: Term, deletes: bool, conditions: Sequence[Literal]) -> Rule:
    return Rule(effect_head(fluent, deletes), (action_literal(action), *conditions))


# ---------------------------------------------------------------- reading text from outside


def parse_rule(text: str) -> Rule:
    """Read one rule or constraint; raise RuleSyntaxError where the text leaves the subset."""
    return _Parser(text).rule()


def canonical(text: str) -> str:
    """The printer's form of a rule, so that two spellings of one rule compare equal."""
    try:
        return str(parse_rule(text))
    except RuleSyntaxError:
        return "".join(text.split())


class _Parser:
    def __init__(self, text: str):
        self.text = text
        self.tokens = [m.group(0).strip() for m in _TOKEN.finditer(text) if m.group(0).strip()]
        self.pos = 0

    def fail(self, reason: str) -> RuleSyntaxError:
        return RuleSyntaxError(f"{reason} in rule {self.text.strip()!r}")

    def peek(self) -> str:
        return self.tokens[self.pos] if self.pos < len(self.tokens) else ""

    def take(self, expected: str | None = None) -> str:
        token = self.peek()
        if not token or (expected is not None and token != expected):
            raise self.fail(f"expected {expected!r}" if expected else "unexpected end")
        self.pos += 1
        return token

    def rule(self) -> Rule:
        head = None if self.peek() == ":-" else self.literal()
        body: list[Literal] = []
        if self.peek() == ":-":
            self.take()
            body.append(self.literal())
            while self.peek() in (",", ";"):
                self.take()
                body.append(self.literal())
        self.take(".")
        if self.peek():
            raise self.fail(f"unexpected {self.peek()!r}")
        if head is not None and (head.negated or head.is_comparison):
            raise self.fail("unsupported head")
        return Rule(head, tuple(body))

    def literal(self) -> Literal:
        negated = self.peek() == "not"
        if negated:
            self.take()
        left = self.term()
        if self.peek() in COMPARISONS:
            operator = self.take()
            return Literal(Term(operator, (left, self.term())), negated)
        if isinstance(left, int) or left.is_variable or left.name in INFIX and len(left.args) == 2:
            raise self.fail(f"{left} is not an atom")
        return Literal(left, negated)

    def term(self, level: int = 1) -> Term | int:
        left = self.operand()
        while self.peek() in INFIX and INFIX[self.peek()] >= level:
            operator = self.take()
            left = Term(operator, (left, self.term(INFIX[operator] + 1)))
        return left

    def operand(self) -> Term | int:
        token = self.take()
        if token == "-":
            inner = self.operand()
            return -inner if isinstance(inner, int) else Term("-", (inner,))
        if token == "(":
            inner = self.term()
            self.take(")")
            return inner
        if token.isdigit():
            return int(token)
        if not (token[0].isalpha() or token[0] in '_"'):
            raise self.fail(f"unsupported {token!r}")
        if token[0] != '"' and self.peek() == "(":
            self.take()
            args = [self.term()]
            while self.peek() == ",":
                self.take()
                args.append(self.term())
            self.take(")")
            return Term(token, tuple(args))
        return Term(token)


# ---------------------------------------------------------------- provenance comments


def comment_fields(comment: str) -> dict[str, str]:
    """The `key=value` words of a provenance comment, and its flags with an empty value:
    `% hi=0.50 rejects=3 kept` -> {"hi": "0.50", "rejects": "3", "kept": ""}."""
    words = comment.strip().removeprefix("%").split()
    return {key: value for key, _, value in (word.partition("=") for word in words)}


def print_comment(fields: dict[str, str]) -> str:
    return "% " + " ".join(f"{key}={value}" if value else key for key, value in fields.items())
