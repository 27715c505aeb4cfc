"""The planner's mutexes (planning/mutex.py): no pair a reachable state holds is called a mutex (checked
against breadth-first search in the simulator), plans are as short with them as without, and only sure
deletes count."""

from __future__ import annotations

import itertools
import random
import time
from types import SimpleNamespace

import pytest

from nesyc_cli import asp
from nesyc_cli.bench import problems
from nesyc_cli.bench.planning import scale_domain, task_of
from nesyc_cli.envs import ground_truth
from nesyc_cli.envs.pddl_engine import Task
from nesyc_cli.planning import mutex, planner
from tests.test_planner_scale import HOUSE, _simulate

SMALL = [
    ("blocksworld", (4,)),
    ("blocksworld", (5,)),
    ("gripper", (3,)),
    ("logistics", (2, 1)),
    ("miconic", (3, 2)),
    ("sokoban", (4, 1, 4)),
]


def _task(name, size):
    domain, actions, types, _ = scale_domain(name)
    program = asp.load_rules(ground_truth.domain_rules(domain, actions, types), f"<{name}>")
    problem = (
        HOUSE if name == "household" else problems.SUITE[name][0](*size, random.Random(f"m:{size}")).problem
    )
    state, statics = task_of(domain, problem, types)
    return domain, actions, types, program, problem, state, statics


def test_layers_of_a_light_switch_and_a_lamp():
    # toggle on/off; the lamp lights only when the switch is on, and lit is made false by switching off
    pre = {"on": ["off"], "off": ["up"], "light": ["up"]}
    add = {"on": ["up"], "off": ["off"], "light": ["lit"]}
    sure = {"on": ["off"], "off": ["up", "lit"]}
    layers = mutex.first_layers({"off"}, pre, add, sure)
    # up and off never hold together; lit comes at step 2, and lit with up at 2 (the light keeps up)
    assert layers == {("lit", "off"): mutex.NEVER, ("lit", "up"): 2, ("off", "up"): mutex.NEVER}


def test_a_task_over_the_size_limit_gets_no_layers():
    assert mutex.first_layers({"a"}, {"x": ["a"]}, {"x": ["b"]}, {}, max_work=1) is None


@pytest.mark.parametrize("name, size", [*SMALL, ("household", ())])
def test_no_pair_a_reachable_state_holds_is_called_a_mutex(name, size):
    domain, actions, types, program, problem, state, statics = _task(name, size)
    layers = planner.mutex_layers(program, state, statics, problem.goal)
    assert layers and any(k == mutex.NEVER for k in layers.values())
    task = Task(domain, problem, actions, types)
    frontier, seen, depth = {task.init}, {task.init}, 0
    while frontier and depth < 12:
        for s in frontier:
            for pair in itertools.combinations(sorted(task.facts(s)), 2):
                k = layers.get(pair, 0)
                assert k != mutex.NEVER and k <= depth, (pair, k, depth)
        frontier = {Task.apply(ga, s) for s in frontier for ga in task.applicable_actions(s)} - seen
        seen |= frontier
        depth += 1


@pytest.mark.parametrize(
    "name, size, mode",
    # the problems of SMALL whose first horizons have no plan, so that the constraints come on
    [(n, s, planner.OPTIMAL) for n, s in [*SMALL[:-1], ("household", ())]]
    + [("blocksworld", (4,), planner.ANYTIME), ("household", (), planner.ANYTIME)],
)
def test_plans_are_as_short_with_the_redundant_constraints_as_without(name, size, mode, monkeypatch):
    monkeypatch.setattr(planner, "_REDUNDANT_FROM", 0)  # on after the first proof
    found = []
    find = planner._Search.find_mutexes
    monkeypatch.setattr(
        planner._Search, "find_mutexes", lambda self, s: found.append(find(self, s)) or found[-1]
    )
    domain, actions, _, program, problem, state, statics = _task(name, size)
    lengths = []
    for mutexes, no_return in ((True, True), (True, False), (False, True), (False, False)):
        result = planner.plan(
            program, state, statics, problem.goal, 40, mode=mode, mutexes=mutexes, no_return=no_return
        )
        assert result.found and result.optimal, result.reason
        _simulate(domain, actions, problem, result.actions)
        lengths.append(len(result.actions))
    assert len(set(lengths)) == 1, lengths
    assert found and all(found)  # the mutexes came on, in both runs with them


def _plan_on_a_clock(program, state, statics, goal, speed, monkeypatch) -> tuple[list[str], list[int]]:
    """The plan when the planner's clock runs `speed` times as fast as real time, and the search effort
    at which the redundant constraints came on (empty: they did not)."""
    real = time.perf_counter
    start = real()
    fake = lambda: start + (real() - start) * speed  # noqa: E731
    monkeypatch.setattr(planner, "time", SimpleNamespace(perf_counter=fake, process_time=fake))
    fired: list[int] = []
    proved = planner._Search.proved

    def watched(self, solver, t):
        was = self.redundant
        proved(self, solver, t)
        fired.extend([self.effort] if self.redundant and not was else [])

    monkeypatch.setattr(planner._Search, "proved", watched)
    try:
        return planner.plan(program, state, statics, goal, 40).actions, fired
    finally:
        monkeypatch.undo()


def test_the_plan_does_not_depend_on_how_fast_the_clock_runs(monkeypatch):
    # the redundant constraints change which shortest plan is found; they came on after 0.05 s of
    # solving, so a slow machine (or a loaded one) got another plan than a fast one
    domain, actions, _, program, problem, state, statics = _task("blocksworld", (6,))
    fast = _plan_on_a_clock(program, state, statics, problem.goal, 100.0, monkeypatch)
    slow = _plan_on_a_clock(program, state, statics, problem.goal, 0.01, monkeypatch)
    assert fast == slow
    plan, fired = fast
    _simulate(domain, actions, problem, plan)
    # they still come on here (after 0.05 s of solving they came on after the proof of horizon 9, 8 or 7
    # in three runs in a row on one machine): the proofs of horizons 4 to 9 took 9, 24, 57, 175, 545 and
    # 1,497 choices and conflicts in sum
    assert len(fired) == 1 and fired[0] >= planner._REDUNDANT_FROM


def test_no_step_returns_to_the_state_of_two_steps_before():
    # a plan of exactly 3 steps must undo one: push, pull back, push again is the only way at horizon 3
    program = asp.load_rules(
        "holds(out,T+1) :- action(push,T).\n-holds(out,T+1) :- action(pull,T).\n"
        ":- action(push,T), holds(out,T).\n:- action(pull,T), not holds(out,T).\n",
        "<rules>",
    )
    tr = planner.translate(program)
    for no_return, satisfiable in ((False, True), (True, False)):
        solver = asp.Solver()
        solver.add(tr.base + planner._facts(["in"], [], ["out"]), "base")
        solver.add(tr.step, "step", ["t"])
        solver.add(tr.check, "check", ["t"])
        solver.add("\n".join(planner._NO_RETURN) + "\n", "no_return", ["t"])
        parts = ["step", "check", *(["no_return"] if no_return else [])]
        solver.ground([("base", []), *((p, [t]) for t in (1, 2, 3) for p in parts)])
        solver.set_external("query(3)", True)
        assert bool(solver.solve(models=1).satisfiable) is satisfiable


def test_sussman_anomaly_keeps_its_six_steps_and_the_mutexes_say_what_blocks_it(monkeypatch):
    monkeypatch.setattr(planner, "_REDUNDANT_FROM", 0)
    domain, actions, types, program, _, _, _ = _task("blocksworld", (4,))
    state = ["clear(b)", "clear(c)", "handempty", "on(c,a)", "ontable(a)", "ontable(b)"]
    statics = ["block(a)", "block(b)", "block(c)"]
    goal = ["on(a,b)", "on(b,c)"]
    layers = planner.mutex_layers(program, state, statics, goal)
    assert layers[("handempty", "holding(a)")] == layers[("on(a,b)", "on(a,c)")] == mutex.NEVER
    assert layers[("on(a,b)", "on(b,c)")] == 6  # the goal pair is first possible at the plan's length
    assert len(planner.plan(program, state, statics, goal).actions) == 6


_RULES = """
:- action(flip(X),T), not holds(up(X),T).
-holds(up(X),T+1) :- action(flip(X),T).
holds(down(X),T+1) :- action(flip(X),T).
-holds(lit(X),T+1) :- action(flip(X),T), holds(wired(X),T).
-holds(down(X),T+1) :- action(raise(X),T).
holds(up(X),T+1) :- action(raise(X),T).
holds(lit(X),T+1) :- action(light(X),T).
:- action(light(X),T), not holds(up(X),T).
holds(wired(X),T+1) :- action(wire(X),T).
"""


def test_only_unconditional_deletes_are_sure():
    program = asp.load_rules(_RULES, "<rules>")
    part = planner.translate(program).mutex_part
    assert "__ddel(flip(X),up(X))" in part and "__ddel(raise(X),down(X))" in part
    # lit is deleted only when wired, which flip does not need: sure only where flip needs it
    assert "__ddel(flip(X),lit(X)) :- __rela(flip(X)), __rpre(flip(X),wired(X))." in part
    state, goal = ["up(s)"], ["lit(s)", "down(s)"]
    layers = planner.mutex_layers(program, state, ["switch(s)"], goal)
    assert layers[("down(s)", "up(s)")] == mutex.NEVER
    assert layers[("down(s)", "lit(s)")] == 2  # a flip may keep lit (unless wired): light, then flip
    assert len(planner.plan(program, state, ["switch(s)"], goal).actions) == 2


def test_rules_with_derived_fluents_get_no_mutexes():
    program = asp.load_rules(_RULES + "holds(dark(X),T) :- holds(down(X),T).\n", "<rules>")
    assert planner.translate(program).mutex_part == ""
    assert planner.mutex_layers(program, ["up(s)"], [], ["lit(s)"]) is None
