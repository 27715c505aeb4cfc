"""The only package that talks to clingo.

`program` reads untrusted rule text, `solver` wraps clingo.Control, `batch` scores many rules on many
examples in one solve, `shape` tells the planner how a rule uses time, and `limits` bounds every
grounding and solving in time and size. Clingo symbols become plain Python data at this boundary.
"""

from nesyc_cli.asp import limits
from nesyc_cli.asp.batch import (
    BatchOutcome,
    Facts,
    add_wins_text,
    batch_facts,
    delete_to_aux,
    evaluate_batch,
    evaluate_one,
    evaluate_variants,
    example_facts,
)
from nesyc_cli.asp.limits import Limits
from nesyc_cli.asp.program import (
    ADD,
    BACKGROUND,
    DELETE,
    EXAMPLE_VAR,
    KIND_ORDER,
    PRECONDITION,
    Program,
    Rule,
    check_background,
    check_constraint,
    load_rule_file,
    load_rules,
)
from nesyc_cli.asp.shape import (
    Relaxed,
    RuleShape,
    Symbols,
    project_action,
    relax,
    rule_shape,
    rule_symbols,
    substitute,
    substitute_literal,
)
from nesyc_cli.asp.solver import Solver, SolveResult, solve_text, symbol_value

__all__ = [
    "ADD",
    "BACKGROUND",
    "DELETE",
    "EXAMPLE_VAR",
    "KIND_ORDER",
    "PRECONDITION",
    "BatchOutcome",
    "Facts",
    "Limits",
    "Program",
    "Relaxed",
    "Rule",
    "RuleShape",
    "Symbols",
    "SolveResult",
    "Solver",
    "add_wins_text",
    "check_background",
    "check_constraint",
    "batch_facts",
    "delete_to_aux",
    "evaluate_batch",
    "evaluate_one",
    "evaluate_variants",
    "example_facts",
    "load_rule_file",
    "limits",
    "load_rules",
    "project_action",
    "relax",
    "rule_symbols",
    "rule_shape",
    "solve_text",
    "substitute",
    "substitute_literal",
    "symbol_value",
]
