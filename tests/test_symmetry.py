"""The planner's symmetry reduction: which objects are interchangeable, and plans that stay valid and
shortest (against breadth-first search in the simulator) with it."""

from __future__ import annotations

import random

import pytest

from nesyc_cli import asp
from nesyc_cli.bench import problems
from nesyc_cli.bench.planning import scale_domain, task_of
from nesyc_cli.envs import ground_truth
from nesyc_cli.envs.pddl_engine import Problem, Task
from nesyc_cli.planning import planner, symmetry
from tests.test_planner_scale import _breadth_first, _simulate

BALLS = [f"ball{i}" for i in range(4)]
STATE = ["at_robby(rooma)", "free(left)", "free(right)", *(f"at({b},rooma)" for b in BALLS)]
STATICS = ["room(rooma)", "room(roomb)", "gripper(left)", "gripper(right)", *(f"ball({b})" for b in BALLS)]
GOAL = [f"at({b},roomb)" for b in BALLS]


def test_objects_that_every_fact_treats_alike_form_a_class():
    assert symmetry.classes([STATE, STATICS, GOAL]) == [BALLS, ["left", "right"]]


def test_a_fact_or_a_goal_that_tells_objects_apart_splits_their_class():
    assert symmetry.classes([STATE, STATICS, GOAL[:2]]) == [
        ["ball0", "ball1"],
        ["ball2", "ball3"],
        ["left", "right"],
    ]
    assert symmetry.classes([[*STATE, "on(ball0,ball1)"], STATICS, GOAL]) == [
        ["ball2", "ball3"],
        ["left", "right"],
    ]
    # on(a,b) and on(b,a) are swapped into each other, but the blanked profiles differ: kept apart (sound)
    assert symmetry.classes([["on(a,b)", "on(b,a)", "on(c,d)"], [], []]) == []


def test_the_rules_constants_are_pinned():
    assert symmetry.classes([STATE, STATICS, GOAL], pinned={"left"}) == [BALLS]


def test_rules_that_order_terms_turn_the_reduction_off_and_constants_are_pinned():
    ordered = asp.load_rules("holds(p(X),T+1) :- action(a(X,Y),T), X < Y.")
    assert planner.translate(ordered).pinned is None
    named = asp.load_rules("holds(p(X),T+1) :- action(a(X),T), X != c.\n:- action(a(X),T), holds(q(d),T).")
    assert planner.translate(named).pinned == frozenset({"c", "d"})


def _gripper():
    domain, actions, types, _ = scale_domain("gripper")
    program = asp.load_rules(ground_truth.domain_rules(domain, actions, types), "<gripper>")
    return domain, actions, types, program


def test_the_symmetric_gripper_plan_is_the_shortest_and_uses_balls_in_order():
    domain, actions, types, program = _gripper()
    problem = problems.gripper(4, random.Random(0)).problem
    state, statics = task_of(domain, problem, types)
    plain = planner.plan(program, state, statics, problem.goal, symmetry=False)
    reduced = planner.plan(program, state, statics, problem.goal)
    assert reduced.found and plain.found
    _simulate(domain, actions, problem, reduced.actions)
    assert len(reduced.actions) == len(plain.actions) == _breadth_first(Task(domain, problem, actions)) == 11
    first = [next(i for i, a in enumerate(reduced.actions) if f"ball{n}," in a) for n in range(4)]
    assert first == sorted(first)  # balls are first picked in the order of their names
    assert next(a for a in reduced.actions if a.startswith("pick")).endswith(",left)")


def test_swaps_pair_each_fluent_of_two_neighbours_with_the_one_a_swap_makes_of_it():
    fluents = ["at(ball0,rooma)", "carry(ball0,left)", "free(left)", "free(right)", "at_robby(rooma)"]
    assert symmetry.swaps([("left", "right")], fluents) == [
        ("left", "right", "carry(ball0,left)", "carry(ball0,right)"),
        ("left", "right", "free(left)", "free(right)"),
        ("left", "right", "free(right)", "free(left)"),
    ]
    assert symmetry.swaps([("a", "b"), ("b", "c")], ["on(a,b)", "on(c,c)"]) == [
        ("a", "b", "on(a,b)", "on(b,a)"),
        ("b", "c", "on(a,b)", "on(a,c)"),
        ("b", "c", "on(c,c)", "on(b,b)"),
    ]


def test_the_state_reduction_leaves_out_the_pairs_whose_second_no_candidate_names():
    # a pair left out gets no __alike fact, so its constraint cannot fire (without __swap facts the
    # state would seem to treat the two alike forever)
    solver = asp.Solver()
    solver.add("__rh(p(a)). __rh(p(b)). __rh(q(c)). __rh(q(d)). __rh(r).")
    solver.ground([("base", [])])
    swaps_ab = "__swap(a,b,p(a),p(b)).\n__swap(a,b,p(b),p(a)).\n"
    assert planner._alike_facts(solver, [["a", "b"], ["c", "d"]], ["go(b,c)"]) == "__alike(a,b).\n" + swaps_ab
    assert planner._alike_facts(solver, [["a", "b"], ["c", "d"]], None) == (
        "__alike(a,b).\n__alike(c,d).\n" + swaps_ab + "__swap(c,d,q(c),q(d)).\n__swap(c,d,q(d),q(c)).\n"
    )
    assert planner._alike_facts(solver, [["c", "d"]], ["go(c)"]) == ""


def test_where_the_state_treats_two_grippers_alike_the_plan_picks_with_the_first():
    # after each trip both grippers are free again, and the state tells them apart no more: the plan
    # keeps to one of the two orders (first_use alone fixes only the first trip's)
    domain, actions, types, program = _gripper()
    problem = problems.gripper(6, random.Random(0)).problem
    state, statics = task_of(domain, problem, types)
    result = planner.plan(program, state, statics, problem.goal)
    _simulate(domain, actions, problem, result.actions)
    assert len(result.actions) == _breadth_first(Task(domain, problem, actions)) == 17
    free, picked_while_alike = {"left", "right"}, []
    for action in result.actions:
        name, *args = action.replace("(", ",").rstrip(")").split(",")
        if name == "pick":
            picked_while_alike += [args[2]] if free == {"left", "right"} else []
            free.discard(args[2])
        elif name == "drop":
            free.add(args[2])
    assert picked_while_alike == ["left"] * 3


@pytest.mark.parametrize("goal_balls", [1, 3])
def test_partly_symmetric_tasks_stay_shortest(goal_balls):
    domain, actions, types, program = _gripper()
    objects = {"rooma": "room", "roomb": "room", "left": "gripper", "right": "gripper"}
    objects |= dict.fromkeys(BALLS, "ball")
    init = {"at_robby(roomb)", "free(left)", "free(right)", "at(ball0,roomb)"}
    init |= {f"at({b},rooma)" for b in BALLS[1:]}
    goal = [f"at({b},roomb)" for b in BALLS[-goal_balls:]] + ["at(ball0,rooma)"]
    problem = Problem("partly", objects, init, goal)
    state, statics = task_of(domain, problem, types)
    result = planner.plan(program, state, statics, problem.goal)
    assert result.found
    _simulate(domain, actions, problem, result.actions)
    assert len(result.actions) == _breadth_first(Task(domain, problem, actions))


def test_the_base_program_orders_each_class():
    _, _, _, program = _gripper()
    facts = planner._symmetry_facts(planner.translate(program), STATE, STATICS, GOAL)
    assert facts.splitlines() == [
        *(f"__sym({b})." for b in BALLS),
        "__symnext(ball0,ball1).",
        "__symnext(ball1,ball2).",
        "__symnext(ball2,ball3).",
        "__sym(left).",
        "__sym(right).",
        "__symnext(left,right).",
    ]
