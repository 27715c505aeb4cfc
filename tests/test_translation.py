"""The planner's translation of rules reads each statement through cffi once (asp/shape.py's plain data) and
substitutes variables in clingo's printing: its output is the text it was when it walked clingo's AST."""

from __future__ import annotations

from conftest import GOLDEN, ROOT

from nesyc_cli import asp
from nesyc_cli.planning import planner

PARTS = (
    "base",
    "step",
    "first_use",
    "landmark_part",
    "mutex_part",
    "restore_part",
    "restored_base",
    "quick_base",
    "plain_base",
)


def test_the_translation_of_gripper_and_household_is_the_golden_text():
    out = []
    for name in ("tests/data/planner/gripper.lp", "rules/household.lp"):
        translation = planner.translate(asp.load_rules((ROOT / name).read_text(encoding="utf-8"), name))
        out += [f"%%%% {name} {part}\n{getattr(translation, part)}" for part in PARTS]
    assert "".join(out) == (GOLDEN / "translation.txt").read_text(encoding="utf-8")


def test_substitution_keeps_strings_and_longer_names_and_prints_terms_as_clingo_does():
    rule = ':- holds(on(X,"A T"),T+1), -holds(X,-T), action(go(X_1,T_),T), X<Y, #count{ Z : q(Z,T) } >= 2.'
    assert asp.substitute(rule, {"T": "t-1", "X": "0"}) == (
        '#false :- holds(on(0,"A T"),((t-1)+1)); -holds(0,-(t-1)); action(go(X_1,T_),(t-1)); 0 < Y; '
        "2 <= #count { Z: q(Z,(t-1)) }."
    )
    assert asp.substitute_literal("-holds(on(X,-T),T)", {"X": "NESYC_A0", "T": "-1"}) == (
        "-holds(on(NESYC_A0,--1),-1)"
    )


def test_rule_symbols_reads_constants_strings_and_orderings_from_every_part_of_a_rule():
    symbols = asp.rule_symbols(
        asp.load_rules('p(X) :- q(X,a,"s t"), #sum { N,Y : r(Y,f(b),N) } = 1.').rules[0]
    )
    assert symbols == asp.Symbols(frozenset({"a", "b", '"s t"'}), False)
    ordered = asp.rule_symbols(asp.load_rules(":- action(go(X),T), d(X,Y), X < Y.").rules[0])
    assert ordered == asp.Symbols(frozenset(), True)
    assert asp.rule_symbols(asp.load_rules("m(M) :- M = #max { X : d(X) }.").rules[0]).ordered
