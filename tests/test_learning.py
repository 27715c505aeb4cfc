"""Learning from little data (issue 16, part 1): the STRIPS domains of envs/strips and `nesyc bench learning`."""

import json

import pytest

from nesyc_cli.bench.learning import env_name, held_out, learn, precision_recall, strips_domains
from nesyc_cli.cli import app
from nesyc_cli.envs.pddl_engine import Task, load_domain, load_problem
from nesyc_cli.formats.records import Example
from nesyc_cli.induction import InductionConfig, induce


def test_at_least_twelve_domains_ship_with_two_problems_each():
    domains = strips_domains()
    assert len(domains) >= 12
    for domain in domains:
        for problem in ("problem.pddl", "problem2.pddl"):
            path = env_name(domain, problem).split(":")
            task = Task(load_domain(path[1]), load_problem(path[2], load_domain(path[1])))
            assert task.actions, (domain, problem)


@pytest.mark.parametrize("domain", ["driverlog", "spanner"])
def test_two_trajectories_give_exact_preconditions_where_no_near_miss_shows_them(domain):
    """Two trajectories hold about thirty transitions: most preconditions of these domains are never
    violated by a failure, so the search alone admits most inapplicable actions (precision 0.14 and 0.33
    before the Bayes factor of induction/evidence.py)."""
    rules, transitions = learn(env_name(domain), 2, ("flip", 0.0), seed=0)
    assert transitions < 40
    for problem in ("problem.pddl", "problem2.pddl"):
        assert precision_recall(rules, held_out(env_name(domain, problem))) == (1.0, 1.0)


def test_a_static_relation_is_kept_where_the_fluent_rules_hide_its_exceptions_in_the_training_problem():
    """On the training problem every pair of cities but the self-loops has a road, and the learned fluent
    preconditions (at the start city, the destination not visited) block every self-move but the one out
    of the start city: among the groundings the rules admit, road(C,C2) nearly always holds anyway. It is
    weighed against the static constraints alone too (12 of 16 typed pairs are roads), so it is kept:
    without it move(a,a) is admitted at the start (precision 0.9) and, on the other problem, where most
    pairs have no road, every move along a missing road (precision 0.6)."""
    rules, _ = learn(env_name("tsp"), 10, ("flip", 0.0), seed=0)
    for problem in ("problem.pddl", "problem2.pddl"):
        assert precision_recall(rules, held_out(env_name("tsp", problem))) == (1.0, 1.0)


def test_steps_out_of_the_plan_order_contrast_what_the_expert_always_did_first():
    """The expert always tightens the nuts before it jacks the hub down, so fastened(H) held at every
    jack_down and was learned as its precondition (recall 0.969 on the training problem); random
    applicable steps mixed into the plan (collect's wander) show it jacked down with loose nuts, and the
    learned preconditions are exact on both problems."""
    habit = "action(jack_down(H,J),T), not holds(fastened(H),T)."
    assert habit in learn(env_name("tyreworld"), 10, ("flip", 0.0), seed=0)[0].text
    rules, _ = learn(env_name("tyreworld"), 10, ("flip", 0.0), seed=0, wander=0.5)
    for problem in ("problem.pddl", "problem2.pddl"):
        assert precision_recall(rules, held_out(env_name("tyreworld", problem))) == (1.0, 1.0)
    assert habit not in rules.text


def test_bench_learning_prints_a_json_line_per_domain_and_count(runner):
    result = runner.invoke(app, ["bench", "learning", "-d", "hanoi", "-n", "1", "--noise", "clean"])
    assert result.exit_code == 0, result.output
    rows = [json.loads(line) for line in result.stdout.splitlines()]
    assert [(r["domain"], r["trajectories"], r["noise"]) for r in rows] == [("hanoi", 1, "clean")]
    assert 0.0 < rows[0]["same_precision"] <= 1.0 and 0.0 < rows[0]["other_recall"] <= 1.0
    assert "| clean | 1 |" in result.stderr


def test_bench_learning_names_the_domains_it_knows(runner):
    result = runner.invoke(app, ["bench", "learning", "-d", "sokoban"])
    assert result.exit_code == 2
    assert "unknown domain or noise sokoban: choose from depot, driverlog," in result.stderr


def test_bench_learning_measures_each_kind_of_perception_noise(runner):
    result = runner.invoke(
        app,
        [
            "bench",
            "learning",
            "-d",
            "grippers",
            "-n",
            "2",
            "--noise",
            "next-state",
            "--noise",
            "missing-fact",
        ],
    )
    assert result.exit_code == 0, result.output
    rows = [json.loads(line) for line in result.stdout.splitlines()]
    assert [r["noise"] for r in rows] == ["next-state", "missing-fact"]
    assert all(r["transitions"] > 10 for r in rows)


def test_a_fluent_never_true_at_an_action_is_weighed_as_a_precondition():
    """The expert never moves to a city it visited, and no near miss tried it in two trajectories, so
    no example of move has visited(C2) true and no bottom clause names it. It was seen true of the same
    cities in other states; weighed like the others (it adds visited(C2), and a move there would still
    change where the salesman is), it is kept: without it every move back to a visited city is admitted
    (precision 0.75, and 0.69 on the other problem)."""
    rules, transitions = learn(env_name("tsp"), 2, ("flip", 0.0), seed=0)
    assert transitions < 15
    assert ":- action(move(C,C2),T), holds(visited(C2),T)." in rules.text
    for problem in ("problem.pddl", "problem2.pddl"):
        assert precision_recall(rules, held_out(env_name("tsp", problem))) == (1.0, 1.0)


def test_an_add_that_held_only_where_the_action_would_change_nothing_is_no_precondition():
    """With random steps a truck drove to the depot it stood at; weighed among the groundings where the
    drive changes something, `at(L,P2)` has no evidence, under a guard (`depot(P2)`) as alone, so
    driving is not forbidden where it would change nothing (recall 0.87 and 0.91 when it was)."""
    rules, _ = learn(env_name("depot"), 10, ("flip", 0.0), seed=0, wander=0.5)
    assert "holds(at(L,P2),T)" not in rules.text
    for problem in ("problem.pddl", "problem2.pddl"):
        assert precision_recall(rules, held_out(env_name("depot", problem))) == (1.0, 1.0)


def test_an_action_without_arguments_learns_from_two_failures():
    """Without arguments every fluent is over the action's arguments, so one literal that separates its
    failures from its success is accepted on HI alone, as a fluent over an action's own objects is (no
    rule at all before: two failures and one success cannot pass a significance test)."""
    examples = [
        Example("0", 1, "rewind", ["at_zero", "have_pop"], []),
        Example("1", 0, "rewind", ["have_pop", "rewound"], []),
        Example("2", 0, "rewind", ["have_pop", "rewound"], []),
        Example("3", 1, "reset", ["have_pop", "rewound"], []),
    ]
    rules = {
        r.text for r in induce(examples, InductionConfig(evidence=False)).rules if r.kind == "precondition"
    }
    assert rules & {":- action(rewind,T), not holds(at_zero,T).", ":- action(rewind,T), holds(rewound,T)."}


def test_a_calibration_that_changed_nothing_still_shows_that_calibrating_a_calibrated_instrument_runs():
    """Calibrating an instrument already calibrated succeeds and changes nothing. The collector's near
    misses that found an instrument calibrated failed for another reason (pointing elsewhere, the wrong
    target), so they do not make these no-op successes look like failures: compared only with attempts
    that meet what every changing calibration met, the successes are kept, and `calibrated(I)` is not
    learned as forbidding the calibration (recall 0.952 when it was)."""
    rules, _ = learn(env_name("satellite"), 10, ("flip", 0.0), seed=0, wander=0.5)
    assert "action(calibrate(S,I,D),T), holds(calibrated(I),T)." not in rules.text
    for problem in ("problem.pddl", "problem2.pddl"):
        assert precision_recall(rules, held_out(env_name("satellite", problem))) == (1.0, 1.0)


def test_a_constraint_about_other_objects_that_the_evidence_makes_redundant_is_dropped():
    """With one truck and one driver, nothing but a package ever stands where a truck drives to, and the
    search explained the failed drives by `holds(at(Y1,L3),T), not obj(Y1)`. Once the Bayes factor keeps
    `driving(D,L)`, every failure it explained is explained: it is dropped, and on the other problem a
    truck may drive to where the second truck stands (recall 0.961 when it was kept)."""
    rules, _ = learn(env_name("driverlog"), 10, ("flip", 0.0), seed=0, wander=0.5)
    assert "Y1" not in "".join(r.text for r in rules.rules if r.action == "drive_truck")
    for problem in ("problem.pddl", "problem2.pddl"):
        assert precision_recall(rules, held_out(env_name("driverlog", problem))) == (1.0, 1.0)


def test_a_searched_constraint_that_the_add_held_is_dropped_where_the_evidence_explains_its_failures():
    """In two wandering trajectories every failed calibration found its instrument calibrated already,
    and failed for another reason (pointing elsewhere, not a calibration target); the search explained
    them all by `holds(calibrated(I),T)`, and that never held at a success: the expert never calibrates
    twice. Once the Bayes factor keeps pointing and the target, which explain those failures, the
    constraint is weighed like any literal, and dropped (recall 0.937, precision 0.922 when it was kept,
    with take_image's `holds(have_image(D,M),T)` likewise)."""
    rules, _ = learn(env_name("satellite"), 2, ("flip", 0.0), seed=0, wander=0.5)
    assert "action(calibrate(S,I,D),T), holds(calibrated(I),T)." not in rules.text
    assert "action(take_image(S,D,I,M),T), holds(have_image(D,M),T)." not in rules.text
    for problem in ("problem.pddl", "problem2.pddl"):
        assert precision_recall(rules, held_out(env_name("satellite", problem))) == (1.0, 1.0)


def test_a_static_relation_that_a_searched_argument_relation_hides_is_kept():
    """On the training problem the only pairs without a road are a city and itself; a wandering
    expert's failed self-move made the search write `C = C2`, and among the groundings it leaves
    every pair is a road, so the Bayes factor had no evidence for `road(C,C2)`: it was dropped, and on
    the other problem every move along a missing road was admitted (precision 0.643). Held in every
    success and in every grounding the static constraints admit, it is uncontrasted and kept."""
    rules, _ = learn(env_name("tsp"), 10, ("flip", 0.0), seed=0, wander=0.5)
    assert ":- action(move(C,C2),T), not road(C,C2)." in rules.text
    for problem in ("problem.pddl", "problem2.pddl"):
        assert precision_recall(rules, held_out(env_name("tsp", problem))) == (1.0, 1.0)


def test_an_action_seen_only_to_fail_is_forbidden_outright():
    """In parking's first two (wandering) episodes `move_car_to_car` never succeeds; its two failures
    both had the source car at a curb, and the search's `holds(at_curb(C2),T)` blocked every move that
    could run and admitted 27 that could not (precision 0.400 and 0.307). With no success nothing says
    which groundings run: the safe hypothesis admits none."""
    rules, _ = learn(env_name("parking"), 2, ("flip", 0.0), seed=0, wander=0.5)
    moves = {r.text for r in rules.of_kind("precondition") if r.action == "move_car_to_car"}
    assert moves == {":- action(move_car_to_car(C,C2,C3),T)."}
    for problem in ("problem.pddl", "problem2.pddl"):
        assert precision_recall(rules, held_out(env_name("parking", problem)))[0] == 1.0


def test_failures_alone_admit_no_grounding_and_successes_of_other_actions_keep_theirs():
    """Two failed `open(B)` whose boxes were both locked: the search alone writes `holds(locked(B),T)`,
    which admits an open of any unlocked box though nothing ever opened. `take(B)`, seen to succeed, keeps
    rules that admit its successes."""
    examples = [
        Example("0", 0, "open(b1)", ["locked(b1)", "shut(b1)", "shut(b2)"], ["box(b1)", "box(b2)"]),
        Example("1", 0, "open(b2)", ["locked(b2)", "shut(b2)"], ["box(b1)", "box(b2)"]),
        Example("2", 1, "take(b1)", ["shut(b2)"], ["box(b1)", "box(b2)"], ["held(b1)", "shut(b2)"]),
        Example("3", 0, "take(b2)", ["held(b1)", "shut(b2)"], ["box(b1)", "box(b2)"]),
    ]
    result = induce(examples, InductionConfig())
    opens = {r.text for r in result.rules if r.kind == "precondition" and r.record.action == "open"}
    assert opens == {":- action(open(B),T)."}
    assert result.summary["tpr"] == 1.0
