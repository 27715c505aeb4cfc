import json

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from nesyc_cli import asp, scoring
from nesyc_cli.cli import app
from nesyc_cli.formats.records import Example, read_examples
from tests.conftest import GOLDEN


def _score(rules_text, examples, **kw):
    program = asp.load_rules(rules_text)
    results = scoring.evaluate(program, scoring.ExampleSet(examples), **kw)
    return program, results


def test_hi_matches_paper_formula_with_lambda():
    by_source = {"T": scoring.Counts(tp=8, fn=2, fp=1, tn=3), "M": scoring.Counts(tp=1, fn=1, fp=2, tn=0)}
    hi, tpr, fpr = scoring.hi_score(by_source, alpha=0.6, lam=0.3)
    assert tpr == 0.3 * 0.8 + 0.7 * 0.5
    assert fpr == 0.3 * 0.25 + 0.7 * 1.0
    assert hi == 0.6 * tpr - 0.4 * fpr


def test_empty_set_drops_out_and_weights_renormalise():
    by_source = {"T": scoring.Counts(tp=3, fn=1, fp=1, tn=1), "M": scoring.Counts()}
    hi, tpr, fpr = scoring.hi_score(by_source, alpha=0.5, lam=0.2)
    assert (tpr, fpr) == (0.75, 0.5)
    assert hi == 0.5 * 0.75 - 0.5 * 0.5


def test_golden_score_json(runner):
    result = runner.invoke(
        app, ["score", str(GOLDEN / "pickup.lp"), str(GOLDEN / "examples.jsonl"), "--json", "--lambda", "0.7"]
    )
    assert result.exit_code == 0, result.stderr
    summary = json.loads(result.stdout)
    assert (summary["tp"], summary["fp"], summary["tn"], summary["fn"]) == (2, 1, 2, 1)
    assert summary["by_source"]["T"] == {"tp": 2, "fp": 0, "tn": 2, "fn": 0, "tpr": 1.0, "fpr": 0.0}
    assert summary["by_source"]["M"] == {"tp": 0, "fp": 1, "tn": 0, "fn": 1, "tpr": 0.0, "fpr": 1.0}
    assert summary["tpr"] == 0.7 and summary["fpr"] == 0.3
    assert summary["hi"] == round(0.5 * 0.7 - 0.5 * 0.3, 6)
    assert summary["by_action"]["open"] == {
        "tp": 1,
        "fp": 0,
        "tn": 0,
        "fn": 1,
        "precision": 1.0,
        "recall": 0.5,
    }
    assert summary["effects"] == {"precision": 1.0, "recall": 1.0, "exact": 1.0, "examples": 3}


def test_explain_names_wrong_blocks_and_misses(runner):
    result = runner.invoke(
        app, ["score", str(GOLDEN / "pickup.lp"), str(GOLDEN / "examples.jsonl"), "--explain"]
    )
    assert result.exit_code == 0
    lines = result.stdout.splitlines()
    assert lines[0].startswith(
        "Rule `:- action(open(R),T), not openable(R).` (line 4) wrongly blocks 1 "
        "admissible action: run0#0 (open(drawer_1) in state {"
    )
    assert lines[1].startswith("No rule rejects 1 failed `pick_up` action: run0#1 (pick_up(mug_1,drawer_1)")
    assert "HI" in result.stderr


def test_effect_errors_are_explained():
    examples = [Example("e", 1, "open(f)", ["closed(f)"], [], ["opened(f)"])]
    program, results = _score("holds(opened(R),T+1) :- action(open(R),T).", examples)
    assert scoring.effect_quality(examples, results) == {
        "precision": 1.0,
        "recall": 0.5,
        "exact": 0.0,
        "examples": 1,
    }
    assert (
        scoring.explain(program, examples, results)
        == "Effects of open(f) in e: missing {-closed(f)}, wrong {}\n"
    )


def test_weights_count_in_hi_but_not_in_counts():
    examples = read_examples(str(GOLDEN / "examples.jsonl"))
    examples[0].weight = 3.0
    program, results = _score((GOLDEN / "pickup.lp").read_text(), examples)
    summary = scoring.summarize(examples, results)
    assert summary["tp"] == 2
    assert summary["by_source"]["T"]["tpr"] == 1.0


_FLUENTS = ["p(a)", "p(b)", "q(a,b)", "q(b,a)", "q(a,a)", "r(b)"]
_STATICS = ["s(a)", "s(b)", "u(a)"]
_BODIES = [
    "holds(p(X),T)",
    "not holds(p(X),T)",
    "holds(q(X,Y),T)",
    "not holds(q(Y,X),T)",
    "s(Y)",
    "not u(X)",
    "holds(q(X,Z),T), Z != Y",
    "not holds(r(Y),T)",
    "X = Y",
    "X != Y",
]
_HEADS = ["holds(r(X),T+1)", "-holds(p(X),T+1)", "holds(q(Y,X),T+1)", "-holds(q(X,Y),T+1)"]


@st.composite
def _rules_and_examples(draw):
    rules = []
    for _ in range(draw(st.integers(1, 6))):
        body = ", ".join(draw(st.lists(st.sampled_from(_BODIES), min_size=1, max_size=2, unique=True)))
        act = draw(st.sampled_from(["go", "take"]))
        rules.append(f":- action({act}(X,Y),T), {body}.")
    for _ in range(draw(st.integers(0, 3))):
        rules.append(
            f"{draw(st.sampled_from(_HEADS))} :- action({draw(st.sampled_from(['go', 'take']))}(X,Y),T)."
        )
    examples = []
    for i in range(draw(st.integers(1, 8))):
        state = sorted(draw(st.sets(st.sampled_from(_FLUENTS))))
        statics = sorted(draw(st.sets(st.sampled_from(_STATICS))))
        action = f"{draw(st.sampled_from(['go', 'take']))}({draw(st.sampled_from('ab'))},{draw(st.sampled_from('ab'))})"
        examples.append(Example(f"x{i}", draw(st.integers(0, 1)), action, state, statics, state))
    return "\n".join(rules), examples


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(_rules_and_examples())
def test_batch_agrees_with_one_solve_per_example(case):
    text, examples = case
    _, batch = _score(text, examples)
    _, exact = _score(text, examples, exact=True)
    for b, e in zip(batch, exact, strict=True):
        assert b.admitted == e.admitted
        assert (b.adds, b.deletes) == (e.adds, e.deletes)
