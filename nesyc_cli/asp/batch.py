"""Batch evaluation: every rule against every example in one grounding and one solve."""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from functools import lru_cache

import clingo
import clingo.ast as cast

from nesyc_cli.asp.program import ADD, DELETE, EXAMPLE_VAR, PRECONDITION, Rule, load_rules, parse_statements
from nesyc_cli.asp.solver import Solver, solve_text
from nesyc_cli.errors import RuleError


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
    for statement in parse_statements(text, origin):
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
    out = [
        statement.replace(_INDEX, str(index))
        for index, rule in enumerate(rules)
        for statement in _batch_statements(rule.text, rule.origin, rule.kind, rule.fluent)
    ]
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
    adds, deletes = set(), set()
    for text in result.models[0] if result.models else []:
        value = clingo.parse_term(text)
        if value.name == "holds" and value.arguments[1].number == 1:
            (deletes if value.negative else adds).add(str(value.arguments[0]))
    return admitted, adds, deletes


def _strip_constraints(rules_text: str) -> list[str]:
    program = load_rules(rules_text)
    return [r.text for r in program.rules if r.kind != PRECONDITION and not r.text.startswith(":-")]
