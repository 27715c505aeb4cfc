"""The LM-cut bound on the horizon: its value on small relaxed tasks, and on the benchmark's problems a
bound that is never above the shortest plan and often well above the goal count."""

from __future__ import annotations

import random

import pytest

from nesyc_cli import asp
from nesyc_cli.bench import problems
from nesyc_cli.bench.planning import scale_domain, task_of
from nesyc_cli.envs import ground_truth
from nesyc_cli.planning import planner
from nesyc_cli.planning.bounds import lm_cut


def test_a_chain_of_achievers_costs_each_step():
    pre = {"a": [], "b": ["p"], "c": ["q"]}
    add = {"a": ["p"], "b": ["q"], "c": ["g"]}
    assert lm_cut([], ["g"], pre, add) == 3
    assert lm_cut(["q"], ["g"], pre, add) == 1  # q already holds
    assert lm_cut(["g"], ["g"], pre, add) == 0


def test_goals_with_their_own_achievers_add_up_and_a_shared_one_counts_once():
    pre = {"a": [], "b": [], "ab": []}
    assert lm_cut([], ["x", "y"], pre, {"a": ["x"], "b": ["y"]}) == 2
    assert lm_cut([], ["x", "y"], pre, {"a": ["x"], "b": ["y"], "ab": ["x", "y"]}) == 1


def test_a_disjunctive_landmark_counts_once_and_an_unreachable_goal_has_no_bound():
    pre = {"a1": ["s"], "a2": ["s"], "b": ["p"]}
    add = {"a1": ["p"], "a2": ["p"], "b": ["g"]}
    assert lm_cut(["s"], ["g"], pre, add) == 2
    assert lm_cut([], ["g"], pre, add) is None  # nothing adds s


SIZES = [("blocksworld", (6,)), ("gripper", (4,)), ("logistics", (2, 3)), ("miconic", (5, 4))]
SIZES += [("sokoban", (5, 2, 8)), ("household", (1, 2))]


def _bound(program, state, statics, goal) -> tuple[int, int]:
    """(goal-count bound, LM-cut bound) of the planner's first horizon."""
    out = []
    for landmarks in (False, True):
        search = planner._Search(
            planner.translate(program), planner.OPTIMAL, None, asp.limits.current(), 0, None
        )
        search.landmarks = landmarks
        solver = search.solver(state, statics, goal, ())
        out.append(search.lower_bound(solver, state, goal))
    return out[0], out[1]


@pytest.mark.parametrize("name, size", SIZES)
def test_the_bound_is_never_above_the_shortest_plan(name, size):
    generate, _ = problems.SUITE[name]
    problem = generate(*size, random.Random(f"bound:{name}:{size}")).problem
    domain, actions, types, _ = scale_domain(name)
    program = asp.load_rules(ground_truth.domain_rules(domain, actions, types), f"<{name}>")
    state, statics = task_of(domain, problem, types)
    count, landmarks = _bound(program, state, statics, problem.goal)
    shortest = planner.plan(program, state, statics, problem.goal, max_horizon=40)
    assert shortest.found and shortest.optimal
    assert count <= landmarks <= len(shortest.actions)
    with_bound = planner.plan(program, state, statics, problem.goal, max_horizon=40, landmarks=True)
    assert len(with_bound.actions) == len(shortest.actions)


def test_the_bound_sees_more_than_the_goal_count():
    domain, actions, types, _ = scale_domain("gripper")
    program = asp.load_rules(ground_truth.domain_rules(domain, actions, types), "<gripper>")
    problem = problems.gripper(4, random.Random(0)).problem
    state, statics = task_of(domain, problem, types)
    # a drop delivers one ball; each ball also needs a pick, and the robot a move: 4 + 4 + 1 of 11 steps
    assert _bound(program, state, statics, problem.goal) == (4, 9)
