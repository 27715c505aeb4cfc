"""The restorers' cut of the planner's relevance (planning/restore.py): it keeps every action of every
shortest plan (checked against the simulator's state graph), plans are as short with it as without on
small problems of several domains, and it stays off where its argument does not hold."""

from __future__ import annotations

import random
from collections import deque

import pytest

from nesyc_cli import asp
from nesyc_cli.bench import problems
from nesyc_cli.bench.planning import scale_domain, task_of
from nesyc_cli.envs import ground_truth
from nesyc_cli.envs.pddl_engine import Problem, Task
from nesyc_cli.planning import planner, restore
from tests.test_planner_scale import HOUSE, _simulate

SMALL = [
    ("blocksworld", (4,)),
    ("gripper", (3,)),
    ("logistics", (2, 1)),
    ("miconic", (3, 2)),
    ("sokoban", (5, 1, 8)),
    ("household", (1, 1)),
    ("household", (1, 2)),
]
CUT = {"gripper", "logistics", "household"}  # the domains of SMALL where the cut bites

# HOUSE with a second countertop, a fork on it and the hand holding the book: the hand must be emptied
# first, and the fork is no goal's
HELD = Problem(
    "held",
    HOUSE.objects | {"countertop_2": "receptacle", "fork_1": "item"},
    (HOUSE.init - {"hand_empty", "at(book_1,countertop_1)"})
    | {"holding(book_1)", "pickupable(fork_1)", "at(fork_1,countertop_2)"},
    ["at(apple_1,fridge_1)"],
)


def _setup(name):
    domain, actions, types, _ = scale_domain(name)
    program = asp.load_rules(ground_truth.domain_rules(domain, actions, types), f"<{name}>")
    return domain, actions, types, program


def _problem(name, size):
    return problems.SUITE[name][0](*size, random.Random(f"m:{size}")).problem


def test_a_pick_is_followed_only_by_the_put_of_what_it_picked():
    # two objects on a table: picking x leaves x held until x is put, so only puts of x empty the hand
    # after a pick of x; y is no goal's, and nothing needs it moved
    acts = {f"{v}({o},{r})": o for v in ("pick", "put") for o in "xy" for r in ("t", "s")}
    needs = {
        a: [f"at({o},{a[-2]})", "empty"] if a.startswith("pick") else [f"held({o})"] for a, o in acts.items()
    }
    adds = {
        a: [f"held({o})"] if a.startswith("pick") else [f"at({o},{a[-2]})", "empty"] for a, o in acts.items()
    }
    deletes = {
        a: [f"at({o},{a[-2]})", "empty"] if a.startswith("pick") else [f"held({o})"] for a, o in acts.items()
    }
    task = restore.GroundTask(
        init=frozenset({"empty", "at(x,t)", "at(y,t)"}),
        actions=sorted(acts),
        needs=needs,
        adds=adds,
        sure_adds=adds,
        deletes=deletes,
        sure_deletes=deletes,
        needed_true=frozenset({"empty", "at(x,t)", "at(y,t)", "at(x,s)", "held(x)", "held(y)", "at(y,s)"}),
        needed_false=frozenset(),
    )
    found = restore.restorers(task)
    assert found is not None and "empty" in found.fluents
    sets = {(f, d): i for f, d, i in found.after}
    follow = {(i, b) for i, b in found.may_follow}
    for d in ("pick(x,t)", "pick(x,s)"):
        assert {b for i, b in follow if i == sets["empty", d]} == {"put(x,t)", "put(x,s)"}
    # at(x,t) holds at the start: after a pick of x from t, only the put of x onto t adds it back
    assert {b for i, b in follow if i == sets["at(x,t)", "pick(x,t)"]} == {"put(x,t)"}


def _shortest_plan_actions(task: Task) -> tuple[int, set[str]]:
    """The length of a shortest plan and every action that is a step of some shortest plan, from the
    simulator's state graph."""
    depth, edges, queue = {task.init: 0}, [], deque([task.init])
    while queue:
        state = queue.popleft()
        for ga in task.applicable_actions(state):
            child = Task.apply(ga, state)
            edges.append((state, ga.atom, child))
            if child not in depth:
                depth[child] = depth[state] + 1
                queue.append(child)
    to_goal = {s: 0 for s in depth if task.goal_met(s, task.goal_ids, task.goal_neg_ids)}
    changed = True
    while changed:
        changed = False
        for state, _, child in edges:
            if child in to_goal and to_goal.get(state, 1 << 30) > to_goal[child] + 1:
                to_goal[state] = to_goal[child] + 1
                changed = True
    length = to_goal[task.init]
    on_shortest = {a for s, a, c in edges if c in to_goal and depth[s] + 1 + to_goal[c] == length}
    return length, on_shortest


@pytest.fixture(autouse=True)
def _cut_small_tasks_too(monkeypatch):
    monkeypatch.setattr(planner, "_RESTORE_FROM", 0)  # the planner cuts from 400 relevant actions only


@pytest.mark.parametrize("problem", [HOUSE, HELD], ids=["house", "held"])
def test_every_action_of_every_shortest_plan_is_kept(problem):
    domain, actions, types, program = _setup("household")
    state, statics = task_of(domain, problem, types)
    relevant, kept = planner.restored_actions(program, state, statics, problem.goal)
    assert kept is not None and kept < relevant  # the cut bites
    length, needed = _shortest_plan_actions(Task(domain, problem, actions, types))
    assert needed <= kept, sorted(needed - kept)
    result = planner.plan(program, state, statics, problem.goal)
    assert result.found and len(result.actions) == length
    _simulate(domain, actions, problem, result.actions)


def test_the_objects_no_goal_names_are_neither_picked_nor_put():
    domain, _, types, program = _setup("household")
    state, statics = task_of(domain, HELD, types)
    relevant, kept = planner.restored_actions(program, state, statics, HELD.goal)
    assert kept is not None
    assert {"pick_up(fork_1,countertop_2)", "put(fork_1,countertop_1)"} <= relevant - kept
    # the book in hand must be put somewhere before the apple can be picked
    assert {"put(book_1,countertop_1)", "pick_up(apple_1,countertop_1)", "put(apple_1,fridge_1)"} <= kept


@pytest.mark.parametrize("name, size", SMALL)
@pytest.mark.parametrize("mode", [planner.OPTIMAL, planner.ANYTIME])
def test_plans_are_as_short_with_the_cut_as_without(name, size, mode, monkeypatch):
    domain, actions, types, program = _setup(name)
    problem = _problem(name, size)
    state, statics = task_of(domain, problem, types)
    lengths, cuts = [], []
    find = planner._restored
    monkeypatch.setattr(planner, "_restored", lambda *a: cuts.append(find(*a)) or cuts[-1])
    for cut in (True, False):
        result = planner.plan(program, state, statics, problem.goal, 40, mode=mode, restore=cut)
        assert result.found and result.optimal, result.reason
        _simulate(domain, actions, problem, result.actions)
        lengths.append(len(result.actions))
    assert lengths[0] == lengths[1]
    assert len(cuts) <= 1 and (cuts[:1] != [None] and bool(cuts)) == (name in CUT), cuts


def test_no_cut_with_derived_fluents_or_deletes_without_an_action():
    rules = (
        "holds(lit,T) :- holds(on,T).\n"  # derived
        "holds(on,T+1) :- action(switch,T).\n-holds(on,T+1) :- action(unswitch,T).\n"
        ":- action(switch,T), not holds(ready,T).\n"
    )
    assert planner.translate(asp.load_rules(rules, "<rules>")).restore_part == ""
    decay = "holds(on,T+1) :- action(switch,T).\n-holds(ready,T) :- holds(on,T).\n"
    assert planner.translate(asp.load_rules(decay, "<rules>")).restore_part == ""


def test_no_cut_for_rules_outside_the_relaxation():
    rules = "holds(on,T+1) :- action(switch,T), #count { X : holds(lamp(X),T) } > 1.\n"
    program = asp.load_rules(rules, "<rules>")
    tr = planner.translate(program)
    assert tr.restore_part == "" and tr.restored_base == ""
    assert planner.restored_actions(program, ["lamp(a)"], [], ["on"])[1] is None


def test_an_add_of_a_fluent_that_must_hold_already_is_not_sure():
    rules = (
        "holds(on,T+1) :- action(switch,T), holds(on,T).\n"
        "holds(ready,T+1) :- action(switch,T).\n-holds(ready,T+1) :- action(reset,T).\n"
        ":- action(reset,T), not holds(ready,T).\n"
    )
    sure = planner.translate(asp.load_rules(rules, "<rules>")).restore_part
    assert "__dadd(switch,ready) :- __rela(switch)." in sure
    # sure only where the action needs `on` already (it does not here: no __rpre(switch,on))
    assert "__dadd(switch,on) :- __rela(switch), __rpre(switch,on)." in sure
