"""The PDDL engine: parsing through `pddl`, grounding, STRIPS semantics, and agreement with unified-planning."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from nesyc_cli.envs import make_env
from nesyc_cli.envs.pddl_engine import Problem, Task, load_domain, load_problem, problem_to_pddl, split_atom
from nesyc_cli.envs.reference_planner import plan, valid
from nesyc_cli.errors import EnvError
from nesyc_cli.templates import to_constant

DATA = Path(__file__).parent / "data"


def _task(name: str) -> Task:
    domain = load_domain(DATA / name / "domain.pddl")
    return Task(domain, load_problem(DATA / name / "problem.pddl", domain))


def test_blocksworld_grounds_and_simulates_strips():
    task = _task("blocksworld")
    assert task.facts(task.init) == [
        "clear(c)",
        "clear(e)",
        "handempty",
        "on(b,a)",
        "on(c,b)",
        "on(e,d)",
        "ontable(a)",
        "ontable(d)",
    ]
    assert "block(a)" in task.statics
    applicable = sorted(ga.atom for ga in task.applicable_actions(task.init))
    assert applicable == ["unstack(c,b)", "unstack(e,d)"]
    after = task.apply(task.actions["unstack(c,b)"], task.init)
    assert set(task.facts(after)) == {
        "clear(b)",
        "clear(e)",
        "holding(c)",
        "on(b,a)",
        "on(e,d)",
        "ontable(a)",
        "ontable(d)",
    }


def test_planner_reaches_the_goal_and_plans_are_deterministic():
    for name in ("blocksworld", "gripper"):
        task = _task(name)
        steps = plan(task, task.init)
        assert steps and valid(task, task.init, steps, task.goal_ids, frozenset())
        assert [ga.atom for ga in plan(_task(name), _task(name).init)] == [ga.atom for ga in steps]


def test_negative_preconditions_equality_and_conditional_effects(tmp_path):
    domain = load_domain(Path(__file__).parents[1] / "envs" / "household" / "domain.pddl")
    env = make_env("household", seed=0).unwrapped
    env.reset(seed=0)
    task = env.task
    here = [ga for ga in task.action_list if ga.name == "go_to"][0]
    state = task.apply(here, task.init)
    moved = task.apply([ga for ga in task.action_list if ga.name == "go_to" and ga is not here][0], state)
    assert sum(a.startswith("robot_at(") for a in task.facts(moved)) == 1  # forall/when deleted the old place
    assert not task.applicable(here, state)  # (not (robot_at ?r))
    drift = [ga for ga in task.events.values() if ga.name == "drift_move"]
    assert drift and all(ga.args[1] != ga.args[2] for ga in drift)  # (not (= ?from ?to))
    assert "drift_move" in domain.schemas


def test_bad_input_raises_env_error(tmp_path):
    with pytest.raises(EnvError, match="no such domain"):
        load_domain(tmp_path / "missing.pddl")
    broken = tmp_path / "broken.pddl"
    broken.write_text("(define (domain d) (:action a :parameters (")
    with pytest.raises(EnvError, match="cannot parse PDDL domain"):
        load_domain(broken)
    disjunctive = tmp_path / "or.pddl"
    disjunctive.write_text(
        "(define (domain d) (:requirements :strips :disjunctive-preconditions)"
        " (:predicates (p) (q)) (:action a :parameters () :precondition (or (p) (q))"
        " :effect (p)))"
    )
    with pytest.raises(EnvError, match="unsupported PDDL construct"):
        load_domain(disjunctive)


# ---------------------------------------------------------------- agreement with unified-planning


def _up_view(simulator, problem, state):
    fluents = set()
    for expression in problem.initial_values:
        if state.get_value(expression).bool_constant_value():
            name = to_constant(expression.fluent().name.replace("-", " "))
            args = [to_constant(a.object().name.replace("-", " ")) for a in expression.args]
            fluents.add(f"{name}({','.join(args)})" if args else name)
    actions = set()
    for action, params in simulator.get_applicable_actions(state):
        args = [to_constant(p.object().name.replace("-", " ")) for p in params]
        name = to_constant(action.name.replace("-", " "))
        actions.add((f"{name}({','.join(args)})" if args else name, action, params))
    return fluents, actions


def _problems(tmp_path):
    yield "blocksworld", DATA / "blocksworld" / "domain.pddl", DATA / "blocksworld" / "problem.pddl"
    yield "gripper", DATA / "gripper" / "domain.pddl", DATA / "gripper" / "problem.pddl"
    yield "snacks", DATA / "snacks" / "domain.pddl", DATA / "snacks" / "problem.pddl"  # move_tray(t,p,p)
    root = Path(__file__).parents[1] / "envs"
    for name in ("household", "virtualhome", "crafting"):
        env = make_env(name, seed=4).unwrapped
        env.reset(seed=4)
        problem_file = tmp_path / f"{name}.pddl"
        problem_file.write_text(problem_to_pddl(env.task.domain, _shrink(env.task.problem, 6)))
        yield name, root / name / "domain.pddl", problem_file


def _shrink(problem: Problem, per_type: int) -> Problem:
    """The first constants of each type and the atoms over them, so unified-planning stays quick."""
    keep: dict[str, list[str]] = {}
    for constant, type_name in sorted(problem.objects.items()):
        keep.setdefault(type_name, []).append(constant)
    kept = {c for names in keep.values() for c in names[:per_type]}
    init = {a for a in problem.init if set(split_atom(a)[1]) <= kept | {"steve"}}
    return Problem(problem.name, {c: t for c, t in problem.objects.items() if c in kept}, init, [])


@pytest.mark.slow
def test_engine_agrees_with_unified_planning(tmp_path):
    up = pytest.importorskip("unified_planning")
    from unified_planning.io import PDDLReader
    from unified_planning.shortcuts import SequentialSimulator, get_environment

    get_environment().credits_stream = None
    del up
    for name, domain_file, problem_file in _problems(tmp_path):
        domain = load_domain(domain_file)
        task = Task(domain, load_problem(problem_file, domain))
        actions = {**task.actions, **task.events}
        problem = PDDLReader().parse_problem(str(domain_file), str(problem_file))
        rng = np.random.default_rng(7)
        with SequentialSimulator(problem) as simulator:
            up_state, state = simulator.get_initial_state(), task.init
            for step in range(200):
                fluents, up_actions = _up_view(simulator, problem, up_state)
                dynamic = {f for f in fluents if f.split("(")[0] in task.fluent_preds}
                assert dynamic == set(task.facts(state)), (name, step)
                assert fluents - dynamic <= task.statics, (name, step)
                mine = {a for a, ga in actions.items() if task.applicable(ga, state)}
                assert {a for a, _, _ in up_actions} == mine, (name, step)
                atom, action, params = sorted(up_actions, key=lambda x: x[0])[
                    int(rng.integers(len(up_actions)))
                ]
                up_state = simulator.apply(up_state, action, params)
                state = task.apply(actions[atom], state)
