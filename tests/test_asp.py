import pytest

from nesyc_cli import asp
from nesyc_cli.errors import RuleError
from tests.conftest import GOLDEN


def test_rules_are_classified():
    program = asp.load_rule_file(str(GOLDEN / "pickup.lp"))
    kinds = [(r.kind, r.action, r.fluent) for r in program.rules]
    assert kinds == [
        ("precondition", "pick_up", None),
        ("precondition", "pick_up", None),
        ("precondition", "open", None),
        ("add", "pick_up", "holding(O)"),
        ("delete", "pick_up", "at(O,L)"),
        ("add", "open", "opened(R)"),
    ]
    assert program.rules[0].line == 2
    assert program.rules[0].comment == "% A tiny household fragment in DESIGN.md conventions."
    assert program.rules[0].text == ":- action(pick_up(O,L),T), not holds(at(O,L),T)."


def test_provenance_comment_is_kept():
    program = asp.load_rules("% hi=0.97 tpr=1.00\n:- action(a(X),T), not p(X).\n")
    assert program.rules[0].comment == "% hi=0.97 tpr=1.00"


@pytest.mark.parametrize(
    "text, message",
    [
        (
            '#include "other.lp".',
            "r.lp:1: #include is not allowed: nesyc never reads other files from a rule file; "
            "paste the rules in",
        ),
        (
            "p.\n#external q.",
            "r.lp:2: #external is not allowed in rules: externals belong to the planner; "
            "remove the statement",
        ),
        ("p(@f(1)).", "r.lp:1: @-terms are not allowed: they call script functions; use plain terms"),
        ("p :- q(.\n", "r.lp:1: syntax error, unexpected ., expecting ) or ;"),
        (
            "\n:- action(a(X),T), not holds(b(Y),T).",
            "r.lp:2: unsafe variable Y: each variable must also occur in a positive body literal",
        ),
    ],
)
def test_bad_rules_are_reported_with_line(text, message):
    with pytest.raises(RuleError) as info:
        asp.load_rules(text, "r.lp")
    assert str(info.value) == message


def test_script_block_never_runs(tmp_path):
    marker = tmp_path / "pwned"
    rules = tmp_path / "evil.lp"
    rules.write_text(f'p.\n#script (python)\nopen("{marker}", "w").write("x")\n#end.\nq :- p.\n')
    with pytest.raises(RuleError) as info:
        asp.load_rule_file(str(rules))
    assert (
        str(info.value)
        == f"{rules}:2: #script is not allowed: nesyc never runs code from a rule file; remove the block"
    )
    assert not marker.exists()


def test_forbidden_words_inside_comments_and_strings_are_fine():
    program = asp.load_rules('% we never #include anything\nname("#script").\n')
    assert [r.text for r in program.rules] == ['name("#script").']


def test_solver_passes_clingo_options_and_returns_plain_atoms():
    result = asp.solve_text(
        "{a; b}. :- a, b. #show a/0. #show b/0.", options=["--opt-mode=optN", "-t", "1", "--seed=3"], models=0
    )
    assert result.satisfiable is True
    assert sorted(result.models) == [[], ["a"], ["b"]]


def test_bad_clingo_option_is_one_line():
    with pytest.raises(Exception, match="bad clingo option"):
        asp.Solver(["--no-such-option"])


def test_search_counts_are_those_of_the_last_solve_and_the_same_for_the_same_program():
    # 5 pigeons in 4 holes: no answer, found only by search; without `crowded` any placement does
    text = (
        "#external crowded. p(1..5). h(1..4). 1 { in(P,H) : h(H) } 1 :- p(P).\n"
        ":- in(P,H), in(Q,H), P < Q, crowded.\n"
    )
    counts = []
    for _ in range(2):
        solver = asp.Solver(["-t", "1"])
        solver.add(text)
        solver.ground([("base", [])])
        solver.set_external("crowded", True)
        assert solver.solve().satisfiable is False
        counts.append(solver.search_counts())
    assert counts[0] == counts[1] and counts[0]["conflicts"] > 0 and counts[0]["variables"] > 0
    solver.set_external("crowded", False)
    assert solver.solve().satisfiable
    assert solver.search_counts()["conflicts"] == 0  # the last solve's own, not a sum


def test_search_counts_read_the_same_numbers_as_clingos_own_statistics():
    solver = asp.Solver(["-t", "1"])
    solver.add("p(1..6). h(1..5). 1 { in(P,H) : h(H) } 1 :- p(P). :- in(P,H), in(Q,H), P < Q.")
    solver.ground([("base", [])])
    assert solver.solve().satisfiable is False
    statistics = solver._control.statistics
    solvers, generator = statistics["solving"]["solvers"], statistics["problem"]["generator"]
    assert solver.search_counts() == {
        "choices": solvers["choices"],
        "conflicts": solvers["conflicts"],
        "variables": generator["vars"],
        "constraints": generator["constraints"],
    }
    assert solver.search_counts()["conflicts"] > 0


def test_a_lazy_part_is_parsed_when_first_grounded_and_only_then():
    solver = asp.Solver()
    solver.add("p(.", "broken", lazy=True)  # never grounded: never parsed, so no error
    solver.add("q(t) :- r(t).", "later", ["t"], lazy=True)
    solver.add("q(t+1) :- q(t).", "later", ["t"], lazy=True)
    solver.add("r(1).")
    solver.ground([("base", []), ("later", [1])])
    assert solver.solve(models=1, shown_only=False).models == [["q(1)", "q(2)", "r(1)"]]
    with pytest.raises(RuleError, match="syntax error"):
        solver.ground([("broken", [])])


def test_symbol_value_is_plain_data():
    import clingo

    assert asp.symbol_value(clingo.parse_term('at(mug_1,c(2),"x")')) == ("at", ("mug_1", ("c", (2,)), "x"))


def test_a_batch_restricted_to_some_examples_answers_for_exactly_those():
    program = asp.load_rule_file(str(GOLDEN / "pickup.lp"))
    rows = [
        (["at(mug,table)"], "pick_up(mug,table)", []),
        ([], "pick_up(cup,table)", []),
        (["at(pen,desk)"], "pick_up(pen,desk)", []),
        ([], "open(box)", []),
    ]
    facts = asp.batch_facts(rows)
    whole = asp.evaluate_batch(program.rules, facts)
    part = asp.evaluate_batch(program.rules, facts, only=[0, 1])

    def restricted(by_rule, keep):
        return {rule: {e: v for e, v in per.items() if e in keep} for rule, per in by_rule.items()}

    assert part.violations == {rule: hits & {0, 1} for rule, hits in whole.violations.items()}
    assert {r: p for r, p in part.adds.items() if p} == {
        r: p for r, p in restricted(whole.adds, {0, 1}).items() if p
    }
    assert part.adds[3] == {0: {"holding(mug)"}, 1: {"holding(cup)"}}
    assert whole.violations[0] == {1} and 2 in whole.adds[3]


SCENE_RULES = """
receptacle(X) :- container(X).
:- action(put(O,R),T), not receptacle(R).
:- action(put(O,R),T), not holds(holding(O),T), not lit.
:- action(put(O,R),T), -fragile(O), #count { Y : container(Y) } < 2.
holds(at(O,R),T+1) :- action(put(O,R),T), receptacle(R).
"""


def test_statics_stored_once_per_scene_give_the_same_answers_as_one_solve_per_example():
    program = asp.load_rules(SCENE_RULES, "scene.lp")
    kitchen = ["container(box)", "receptacle(shelf)", "-fragile(cup)", "lit"]
    shed = ["container(box)", "container(bin)", "-fragile(cup)"]
    rows = [
        (["holding(cup)"], "put(cup,box)", kitchen),
        ([], "put(cup,shelf)", kitchen),
        (["holding(cup)"], "put(cup,bin)", kitchen),
        (["holding(cup)"], "put(cup,bin)", shed),
        ([], "put(cup,box)", shed),
        (["holding(cup)"], "put(cup,shelf)", []),
    ]
    facts = asp.batch_facts(rows)
    assert str(facts).count("container(") == 3  # two scenes with statics, each written once
    outcome = asp.evaluate_batch(program.rules, facts)
    blocked = {e for hits in outcome.violations.values() for e in hits}
    added = {e: fluents for per in outcome.adds.values() for e, fluents in per.items()}
    for i, (state, action, statics) in enumerate(rows):
        admitted, adds, _ = asp.evaluate_one(program.text, state, action, statics)
        assert (i not in blocked, added.get(i, set())) == (admitted, adds), i
    assert outcome.violations == {0: set(), 1: {2, 5}, 2: {4}, 3: {0, 1, 2}, 4: set()}


STATE_RULES = """
:- action(put(O,R),T), not holds(holding(O),T).
:- action(put(O,R),T), #count { Y : holds(at(Y,R),T) } >= 1.
:- action(read(B),T), not holds(lit,T).
:- not action(read(B),T), holds(at(B,shelf),T), book(B).
holds(at(O,R),T+1) :- action(put(O,R),T), not holds(at(O,R),T).
-holds(holding(O),T+1) :- action(put(O,R),T), holds(holding(O),T).
"""


@pytest.mark.parametrize("background", ["", "holds(lit,T) :- holds(lamp_on,T), action(A,T)."])
def test_fluents_stored_once_per_state_give_the_same_answers_as_one_solve_per_example(background):
    program = asp.load_rules(STATE_RULES + background, "state.lp")
    holding, lamp = ["holding(cup)", "lamp_on"], ["at(book,shelf)", "lamp_on"]
    rows = [
        (holding, "put(cup,box)", ["book(book)"]),
        (holding, "put(cup,shelf)", []),
        (holding, "read(book)", ["book(book)"]),
        (lamp, "read(book)", ["book(book)"]),
        (lamp, "put(book,box)", ["book(book)"]),
        (["at(pen,box)", "holding(cup)"], "put(cup,box)", []),
        (["lit"], "read(book)", []),
    ]
    facts = asp.batch_facts(rows)
    assert str(facts).count("holding(cup)") == 2  # two states hold it, each written once
    outcome = asp.evaluate_batch(program.rules, facts)
    blocked = {e for hits in outcome.violations.values() for e in hits} | outcome.background_violations
    added = {e: fluents for per in outcome.adds.values() for e, fluents in per.items()}
    deleted = {e: fluents for per in outcome.deletes.values() for e, fluents in per.items()}
    for i, (state, action, statics) in enumerate(rows):
        admitted, adds, deletes = asp.evaluate_one(program.text, state, action, statics)
        assert (i not in blocked, added.get(i, set()), deleted.get(i, set())) == (admitted, adds, deletes), i
    assert [r.kind for r in program.rules[:4]] == ["precondition"] * 3 + ["background"]
    assert [outcome.violations[r] for r in range(3)] == [{4}, {5}, set() if background else {2, 3}]
    assert outcome.background_violations == {4}
    assert outcome.adds[4] == {
        0: {"at(cup,box)"},
        1: {"at(cup,shelf)"},
        4: {"at(book,box)"},
        5: {"at(cup,box)"},
    }
    variants = [(0, "read(book)"), (3, "read(book)"), (3, "put(book,shelf)"), (6, "put(cup,box)")]
    preconditions = asp.Program(program.of_kind(asp.PRECONDITION))
    got = asp.evaluate_variants(preconditions.rules, facts, variants)
    for v, (e, action) in enumerate(variants):
        admitted, _, _ = asp.evaluate_one(preconditions.text, rows[e][0], action, rows[e][2])
        assert admitted == (v not in set().union(*got.values())), v
    assert got == {0: {2, 3}, 1: {2}, 2: {0, 1}}


VARIANT_RULES = """
:- action(put(O,R),T), not container(R).
:- action(put(O,R),T), not holds(holding(O),T), not lit.
:- action(put(O,R),T), -fragile(O), #count { Y : container(Y) } < 2.
:- action(put(O,R),T), holds(at(Y,R),T), Y != O.
:- action(take(O),T), not holds(at(O,_),T).
"""


def test_variants_answer_as_examples_with_the_base_state_and_another_action():
    program = asp.load_rules(VARIANT_RULES, "variants.lp")
    kitchen = ["container(box)", "-fragile(cup)", "lit"]
    shed = ["container(box)", "container(bin)", "-fragile(cup)"]
    rows = [
        (["holding(cup)"], "put(cup,box)", kitchen),
        (["at(pen,bin)"], "take(pen)", shed),
        ([], "put(cup,box)", shed),
    ]
    facts = asp.batch_facts(rows)
    variants = [
        (0, "put(cup,bin)"),
        (1, "put(cup,bin)"),
        (1, "put(cup,box)"),
        (1, "take(pen)"),
        (2, "take(cup)"),
    ]
    got = asp.evaluate_variants(program.rules, facts, variants)
    as_examples = [(rows[e][0], action, rows[e][2]) for e, action in variants]
    assert got == asp.evaluate_batch(program.rules, asp.batch_facts(as_examples)).violations
    for v, (state, action, statics) in enumerate(as_examples):
        admitted, _, _ = asp.evaluate_one(program.text, state, action, statics)
        assert admitted == (v not in set().union(*got.values())), v
    assert got == {0: {0}, 1: {1, 2}, 2: {0}, 3: {1}, 4: {4}}


def test_variants_refuse_rules_other_than_preconditions():
    program = asp.load_rules("holds(at(O,R),T+1) :- action(put(O,R),T).", "effects.lp")
    with pytest.raises(ValueError, match="precondition rules only"):
        asp.evaluate_variants(program.rules, asp.batch_facts([([], "put(a,b)", [])]), [(0, "put(a,c)")])
