"""The first plan by greedy forward search (planning/forward.py): valid in the simulator on small generated
problems, the same plan each time, within its expansion limit, declined where the ground task is not exact
about effects, dropped when the rules reject it, and the answer of auto mode when the proofs run out."""

from __future__ import annotations

import random

import pytest

from nesyc_cli import asp
from nesyc_cli.bench import problems
from nesyc_cli.bench.planning import task_of
from nesyc_cli.planning import forward, planner, restore
from tests.test_planner_scale import _setup, _simulate

SMALL = [
    ("blocksworld", (5,)),
    ("gripper", (3,)),
    ("logistics", (2, 2)),
    ("miconic", (4, 3)),
    ("sokoban", (5, 1, 8)),
]


def _ground_task(program, state, statics, goal):
    tr = planner.translate(program)
    solver = asp.Solver(planner._SOLVER_OPTIONS)
    solver.add(tr.base + planner._facts(state, statics, goal), "base", origin="<test>")
    solver.ground([("base", [])], origin="<test>")
    return planner._read_task(solver, tr)


def _small(name, size):
    domain, actions, types, _, program = _setup(name)
    problem = problems.SUITE[name][0](*size, random.Random(f"test:{name}:{size}")).problem
    state, statics = task_of(domain, problem, types)
    assert not set(problem.goal) <= set(state)
    return domain, actions, problem, program, state, statics


@pytest.mark.parametrize("name, size", SMALL)
def test_the_forward_plan_is_valid_in_the_simulator_and_the_same_each_time(name, size):
    domain, actions, problem, program, state, statics = _small(name, size)
    task = _ground_task(program, state, statics, problem.goal)
    assert forward.exact(task)
    found = forward.plan(task, problem.goal)
    assert found
    _simulate(domain, actions, problem, found)
    assert forward.plan(_ground_task(program, state, statics, problem.goal), problem.goal) == found


def test_the_search_stops_at_its_expansion_limit():
    _, _, problem, program, state, statics = _small("blocksworld", (5,))
    task = _ground_task(program, state, statics, problem.goal)
    greedy = forward.plan(task, problem.goal, weights=(0,))
    assert greedy

    def within(n):
        return forward.plan(task, problem.goal, max_expansions=n, weights=(0,))

    # each state on the plan's path but the last is expanded, so fewer expansions find none
    assert within(len(greedy) - 1) is None
    needed = next(n for n in range(len(greedy), 1000) if within(n))
    assert within(needed - 1) is None and within(needed) == greedy
    assert forward.plan(task, problem.goal, max_work=1) is None


def test_the_weighted_searches_only_shorten_the_greedy_plan():
    generated = next(g for g in problems.table() if g.label == "blocks 10 (20 steps)")
    domain, actions, types, _, program = _setup("blocksworld")
    problem = generated.problem
    state, statics = task_of(domain, problem, types)
    task = _ground_task(program, state, statics, problem.goal)
    greedy, best = forward.plan(task, problem.goal, weights=(0,)), forward.plan(task, problem.goal)
    assert greedy and best and len(best) < len(greedy)
    _simulate(domain, actions, problem, best)


def test_an_unreachable_goal_has_no_forward_plan():
    program = asp.load_rules(
        "holds(p(X),T+1) :- action(a(X),T), holds(q(X),T).\n:- action(a(X),T), not holds(q(X),T)."
    )
    task = _ground_task(program, ["q(x)"], [], ["p(y)"])
    assert forward.plan(task, ["p(y)"]) is None


# the light comes on only where the power is on: an add that is not sure (a conditional effect)
LIGHTS = (
    "holds(lit(L),T+1) :- action(press(L),T), holds(power,T).\n"
    "holds(power,T+1) :- action(switch,T).\n"
    "-holds(power,T+1) :- action(unplug,T).\n"
    ":- action(press(L),T), not lamp(L).\n"
)


def test_a_conditional_effect_makes_the_task_inexact_and_the_planner_declines(monkeypatch):
    program = asp.load_rules(LIGHTS, "lights.lp")
    task = _ground_task(program, ["off"], ["lamp(a)"], ["lit(a)"])
    assert not forward.exact(task)
    assert set(task.adds["press(a)"]) - set(task.sure_adds.get("press(a)", ())) == {"lit(a)"}

    def never(*_args, **_kwargs):
        raise AssertionError("the forward search ran on an inexact task")

    monkeypatch.setattr(forward, "plan", never)
    result = planner.plan(program, ["off"], ["lamp(a)"], ["lit(a)"], timeout=60, mode=planner.ANYTIME)
    assert result.found and result.actions == ["switch", "press(a)"]


@pytest.mark.parametrize(
    "rules, needed_false",
    [
        (":- action(a,T), holds(q,T).", "q"),  # a negative precondition
        ("-holds(q,T+1) :- action(a,T), holds(r,T).", "r"),  # a delete on a condition
    ],
)
def test_a_fluent_needed_false_makes_the_task_inexact(rules, needed_false):
    program = asp.load_rules("holds(p,T+1) :- action(a,T).\n" + rules)
    task = _ground_task(program, ["q", "r"], [], ["p"])
    assert task.needed_false == {needed_false} and not forward.exact(task)
    assert forward.exact(_ground_task(asp.load_rules("holds(p,T+1) :- action(a,T)."), ["q"], [], ["p"]))


def test_a_plan_the_rules_reject_is_dropped(monkeypatch):
    domain, actions, problem, program, state, statics = _small("blocksworld", (5,))
    real, wrong = forward.plan, []

    def backwards(task, goal, *args, **kwargs):
        wrong[:] = (real(task, goal) or [])[::-1]
        return list(wrong)

    monkeypatch.setattr(forward, "plan", backwards)
    result = planner.plan(program, state, statics, problem.goal, timeout=60, mode=planner.ANYTIME)
    assert wrong and result.found and result.actions != wrong
    _simulate(domain, actions, problem, result.actions)


def test_holds_checks_a_plan_against_the_rules():
    _, _, problem, program, state, statics = _small("gripper", (3,))
    tr = planner.translate(program)
    found = forward.plan(_ground_task(program, state, statics, problem.goal), problem.goal)
    assert found

    def check(steps):
        base = tr.plain_base + "".join(f"__srela({a}).\n" for a in sorted(set(found)))
        base += planner._facts(state, statics, problem.goal)
        return forward.holds(asp.Solver(planner._SOLVER_OPTIONS), base, tr.quick_step, tr.check, steps, None)

    assert check(found)
    assert not check(found[:-1])  # the goal is not reached
    assert not check(found[1:])  # the first action's effects are missing


def test_auto_mode_answers_the_forward_plan_when_the_proofs_run_out():
    # blocks 12 (24 steps) takes seconds of proofs; with 2 s the forward plan (or a shorter one) is the answer, not shortest
    generated = next(g for g in problems.table() if g.label == "blocks 12 (24 steps)")
    domain, actions, types, _, program = _setup("blocksworld")
    state, statics = task_of(domain, generated.problem, types)
    goal = generated.problem.goal
    result = planner.plan(
        program, state, statics, goal, max_horizon=60, timeout=2.0, mode=planner.AUTO, cpu_clock=True
    )
    assert result.found, result.reason
    assert not result.optimal and len(result.actions) >= 24
    _simulate(domain, actions, generated.problem, result.actions)


def test_a_detour_is_dropped_from_the_plan():
    moves = [("a", "b"), ("b", "a"), ("b", "c")]
    names = [f"move({x},{y})" for x, y in moves]
    task = restore.GroundTask(
        init=frozenset({"at(a)"}),
        actions=names,
        needs={n: [f"at({x})"] for n, (x, _) in zip(names, moves, strict=True)},
        adds={n: [f"at({y})"] for n, (_, y) in zip(names, moves, strict=True)},
        sure_adds={n: [f"at({y})"] for n, (_, y) in zip(names, moves, strict=True)},
        deletes={n: [f"at({x})"] for n, (x, _) in zip(names, moves, strict=True)},
        sure_deletes={n: [f"at({x})"] for n, (x, _) in zip(names, moves, strict=True)},
        needed_true=frozenset({"at(a)", "at(b)", "at(c)"}),
        needed_false=frozenset(),
    )
    t = forward._Task(task, ["at(c)"])
    assert t.shorten([0, 1, 0, 2]) == [0, 2]  # a b a b c: the return to a and back goes
    assert t.shorten([0, 1]) == [0, 1]  # no plan: nothing to drop that keeps it one
    assert forward.plan(task, ["at(c)"]) == ["move(a,b)", "move(b,c)"]
