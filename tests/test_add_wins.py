"""PDDL applies an action's deletes before its adds, so an atom that it both deletes and adds stays true
(`move(a,a)`). Scoring, the reference solve, the planner and the effect learner all follow that."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from nesyc_cli import asp
from nesyc_cli.envs.ground_truth import domain_rules
from nesyc_cli.envs.pddl_engine import Task, load_domain, load_problem
from nesyc_cli.formats.records import Example
from nesyc_cli.induction import InductionConfig, induce
from nesyc_cli.planning import planner
from nesyc_cli.scoring import ExampleSet, evaluate, predicted_next_state

DATA = Path(__file__).parent / "data"
LOOP_DOMAINS = ("gripper", "logistics", "snacks")


def _task(directory: Path) -> Task:
    domain = load_domain(directory / "domain.pddl")
    return Task(domain, load_problem(directory / "problem.pddl", domain))


def _walk(task: Task, seed: int, steps: int = 150) -> list[Example]:
    """Random successes (self-loops included) and failed attempts with typed arguments drawn at random."""
    rng = np.random.default_rng(seed)
    state, out = task.init, []
    statics = sorted(task.statics)
    schemas = [task.domain.schemas[n] for n in task.agent_actions]
    for i in range(steps):
        applicable = task.applicable_actions(state)
        if rng.random() < 0.5:
            ga = applicable[int(rng.integers(len(applicable)))]
            after = task.apply(ga, state)
            out.append(Example(f"s{i}", 1, ga.atom, task.facts(state), statics, task.facts(after)))
            state = after
            continue
        schema = schemas[int(rng.integers(len(schemas)))]
        args = [rng.choice(task.objects_of(type_name)) for _, type_name in schema.params]
        atom = f"{schema.name}({','.join(args)})"
        if atom not in task.actions or not task.applicable(task.actions[atom], state):
            out.append(Example(f"f{i}", 0, atom, task.facts(state), statics, task.facts(state)))
    return out


def _self_loops(examples: list[Example]) -> list[Example]:
    """Successes whose action deletes and adds the same atom, which therefore stays."""
    return [e for e in examples if e.label and set(e.state) == set(e.next_state or ())]


def _assert_exact(rules: str, examples: list[Example], where: str) -> None:
    program = asp.load_rules(rules, where)
    for exact in (False, True):
        results = evaluate(program, ExampleSet(examples), exact=exact)
        wrong = [
            e.action
            for e, r in zip(examples, results, strict=True)
            if not r.admitted or predicted_next_state(e, r) != set(e.next_state or ())
        ]
        assert not wrong, f"{where} (exact={exact}): {len(wrong)} of {len(examples)} wrong, e.g. {wrong[:3]}"


@pytest.fixture(scope="module", params=LOOP_DOMAINS)
def walked(request):
    task = _task(DATA / request.param)
    examples = [e for seed in range(3) for e in _walk(task, seed)]
    loops = _self_loops(examples)
    assert len(loops) >= 10, request.param
    return request.param, task, examples, loops


def test_exported_rules_keep_the_atom_of_a_self_loop(walked):
    name, task, _, loops = walked
    _assert_exact(domain_rules(task.domain, task.agent_actions, {}), loops, f"{name} exported")


def _learned(examples: list[Example]) -> str:
    return "".join(f"{r.text}\n" for r in induce(examples, InductionConfig()).rules)


def test_learned_rules_keep_the_atom_of_a_self_loop(walked):
    name, _, examples, loops = walked
    rules = _learned(examples)
    _assert_exact(rules, loops, f"{name} learned")
    _assert_exact(rules, [e for e in examples if e.label], f"{name} learned, every success")


# snacks is left out: its walk has 6 successful serves, too few to learn `waiting(C,P)`
@pytest.mark.parametrize("name", ["gripper", "logistics"])
def test_plans_of_the_learned_rules_replay_in_the_simulator(name):
    task = _task(DATA / name)
    rules = _learned([e for seed in range(3) for e in _walk(task, seed)])
    result = planner.plan(asp.load_rules(rules), task.facts(task.init), task.statics, task.problem.goal)
    assert result.found, (name, result.reason)
    state = task.init
    for atom in result.actions:
        assert atom in task.actions and task.applicable(task.actions[atom], state), (name, atom)
        state = task.apply(task.actions[atom], state)
    assert task.goal_met(state), (name, result.actions)


OVERLAP = """\
holds(at(D),T+1) :- action(visit(F,D),T).
holds(visited(D),T+1) :- action(visit(F,D),T).
-holds(at(F),T+1) :- action(visit(F,D),T).
:- action(visit(F,D),T), not holds(at(F),T).
"""


@pytest.mark.parametrize("exact", [False, True])
def test_an_atom_both_deleted_and_added_is_admitted_and_stays(exact):
    examples = [
        Example("loop", 1, "visit(a,a)", ["at(a)"], [], ["at(a)", "visited(a)"]),
        Example("go", 1, "visit(a,b)", ["at(a)"], [], ["at(b)", "visited(b)"]),
    ]
    results = evaluate(asp.load_rules(OVERLAP), ExampleSet(examples), exact=exact)
    assert [r.admitted for r in results] == [True, True]
    assert [(r.adds, r.deletes) for r in results] == [
        ({"at(a)", "visited(a)"}, set()),
        ({"at(b)", "visited(b)"}, {"at(a)"}),
    ]


def test_the_planner_plans_through_an_action_that_deletes_and_adds_one_atom(tmp_path):
    (tmp_path / "domain.pddl").write_text(
        "(define (domain tour) (:requirements :strips) (:predicates (at ?x) (visited ?x))"
        " (:action visit :parameters (?f ?d) :precondition (at ?f)"
        " :effect (and (not (at ?f)) (at ?d) (visited ?d))))"
    )
    (tmp_path / "problem.pddl").write_text(
        "(define (problem p) (:domain tour) (:objects a b) (:init (at a)) (:goal (and (at a) (visited a))))"
    )
    task = _task(tmp_path)
    result = planner.plan(asp.load_rules(OVERLAP), task.facts(task.init), task.statics, task.problem.goal)
    # the one-step plan exists only if the add of at(a) wins over its delete
    assert result.actions == ["visit(a,a)"]
    after = task.apply(task.actions["visit(a,a)"], task.init)
    assert task.goal_met(after)


def test_a_switch_that_flips_keeps_its_add_guarded():
    """Where the examples show the delete winning (a fluent that held is gone), the add stays guarded."""
    examples, lamps = [], ["a", "b", "c", "d"]
    for i, lamp in enumerate(lamps * 2):
        others = [f"on({x})" for x in lamps[: i % 3] if x != lamp]
        lit = i % 2 == 0
        before = sorted(others + ([f"on({lamp})"] if lit else []))
        after = sorted(others + ([] if lit else [f"on({lamp})"]))
        examples.append(Example(f"e{i}", 1, f"flip({lamp})", before, [f"lamp({x})" for x in lamps], after))
    rules = _learned(examples)
    assert "holds(on(L),T+1) :- action(flip(L),T), not holds(on(L),T)." in rules.splitlines()
    _assert_exact(rules, examples, "flip")
