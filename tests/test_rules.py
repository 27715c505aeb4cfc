import pytest

from nesyc_cli import asp
from nesyc_cli.compare import diff as rulediff
from nesyc_cli.formats.records import read_examples
from nesyc_cli.induction import InductionConfig, induce, render
from nesyc_cli.logic import rules
from nesyc_cli.logic.terms import Term, parse_atom, unify
from tests.conftest import GOLDEN


def _program(text: str) -> asp.Program:
    return asp.load_rules(text)


def test_the_printer_writes_back_every_rule_the_learner_wrote():
    learned = _program(render(induce(read_examples(str(GOLDEN / "examples.jsonl")), InductionConfig())))
    texts = [r.text for r in learned.rules]
    assert texts and [str(rules.parse_rule(t)) for t in texts] == texts


def test_rules_built_as_data_print_as_the_rule_files_hold_them():
    action = Term("go_to", (Term("L"),))
    fluent = Term("robot_at", (Term("Y1"),))
    delete = rules.effect(
        action, fluent, True, [rules.holds(fluent), rules.comparison(Term("Y1"), "!=", Term("L"))]
    )
    assert str(delete) == "-holds(robot_at(Y1),T+1) :- action(go_to(L),T), holds(robot_at(Y1),T), Y1 != L."
    guard = rules.constraint(action, [rules.Literal(Term("door", (Term("L"),)), negated=True)])
    assert str(guard) == ":- action(go_to(L),T), not door(L)."


def test_a_body_splits_at_its_own_commas_only():
    rule = rules.parse_rule(":- action(stack(A,B),T), holds(on(f(a),g(b)),T); not p(A, B).")
    assert [str(literal) for literal in rule.body] == [
        "action(stack(A,B),T)",
        "holds(on(f(a),g(b)),T)",
        "not p(A,B)",
    ]
    assert str(rule.action) == "stack(A,B)"
    assert [str(c) for c in rule.conditions] == ["holds(on(f(a),g(b)),T)", "not p(A,B)"]


def test_arithmetic_keeps_its_grouping_when_printed():
    rule = rules.parse_rule("holds(count(N),T+1) :- action(add(N),T), N = (M+1)*2, M > -1.")
    assert str(rule) == "holds(count(N),T+1) :- action(add(N),T), N = (M+1)*2, M > -1."


@pytest.mark.parametrize(
    "text",
    [
        ":- action(a,T), #count { X : p(X) } > 2.",
        "{ holds(p,T+1) } :- action(a,T).",
        ":- action(a,T), p(X) : q(X).",
        ":- action(a,T), holds(p,T)",
    ],
)
def test_rules_beyond_the_plain_subset_are_refused_not_misread(text):
    with pytest.raises(rules.RuleSyntaxError):
        rules.parse_rule(text)


def test_rulediff_does_not_pair_rules_that_share_only_part_of_a_nested_literal():
    old = _program(":- action(go(A),T), holds(at(f(a),g(b)),T).\n")
    new = _program(":- action(go(A),T), holds(at(f(a),g(c)),T).\n")
    # split at the comma inside at(f(a),g(b)), the two rules would share half their "literals"
    assert [c.kind for c in rulediff.diff(old, new)] == ["removed", "added"]


def test_rulediff_pairs_a_rule_whose_nested_literal_is_kept():
    old = _program(":- action(go(A),T), holds(at(f(a),g(b)),T), holds(p(A),T).\n")
    new = _program(":- action(go(A),T), holds(at(f(a), g(b)),T), holds(q(A),T).\n")
    (change,) = rulediff.diff(old, new)
    assert change.kind == "changed"


def test_rulediff_sees_no_change_in_spacing():
    old = _program(":- action(go(A),T), holds(at(f(a),g(b)),T).\n")
    new = _program(":-  action(go(A), T),holds(at(f(a), g(b)), T).\n")
    assert rulediff.render(rulediff.diff(old, new)) == "no rule changed\n"


def test_provenance_comments_read_back_as_fields():
    text = render(induce(read_examples(str(GOLDEN / "examples.jsonl")), InductionConfig()))
    locked = next(r for r in _program(text).rules if "locked" in r.text)
    assert rules.comment_fields(locked.comment) == {
        "hi": "0.25",
        "tpr": "1.00",
        "fpr": "0.50",
        "pos": "1",
        "neg": "3",
        "rejects": "1",
    }
    assert rules.print_comment(rules.comment_fields(locked.comment)) == locked.comment


def test_unify_binds_variables_consistently_and_the_anonymous_one_never():
    binding: dict[str, str] = {}
    assert unify(parse_atom("at(X,_,_)"), parse_atom("at(mug_1,f(2),c)"), binding)
    assert binding == {"X": "mug_1"}
    assert not unify(parse_atom("at(X,X)"), parse_atom("at(a,b)"), {})
    assert unify(parse_atom("on(X,g(Y))"), parse_atom("on(a,g(b))"), binding := {})
    assert binding == {"X": "a", "Y": "b"}
