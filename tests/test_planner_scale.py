"""The planner on the benchmark's generated problems: valid in the simulator, shortest (against pyperplan's
A* with LM-cut, or breadth-first search), relevant actions only, the anytime mode labelled, hints that
name the caller's options."""

from __future__ import annotations

import random
import sys
from collections import deque

import pytest

from nesyc_cli import asp
from nesyc_cli.bench import problems
from nesyc_cli.bench.planning import reference_plan, scale_domain, task_of
from nesyc_cli.cli import app
from nesyc_cli.envs import ground_truth
from nesyc_cli.envs.pddl_engine import Problem, Task, problem_to_pddl
from nesyc_cli.planning import planner

SMALL = [
    ("blocksworld", (4,)),
    ("blocksworld", (5,)),
    ("gripper", (2,)),
    ("gripper", (3,)),
    ("logistics", (2, 1)),
    ("logistics", (2, 2)),
    ("miconic", (3, 2)),
    ("miconic", (4, 3)),
    ("sokoban", (4, 1, 4)),
    ("sokoban", (5, 1, 8)),
]


def _setup(name: str):
    domain, actions, types, pddl = scale_domain(name)
    program = asp.load_rules(ground_truth.domain_rules(domain, actions, types), f"<{name}>")
    return domain, actions, types, pddl, program


def _simulate(domain, actions, problem: Problem, plan: list[str]) -> None:
    task = Task(domain, problem, actions)
    state = task.init
    for atom in plan:
        ga = task.actions[atom]
        assert Task.applicable(ga, state), f"{atom} is not applicable"
        state = Task.apply(ga, state)
    assert task.goal_met(state, task.goal_ids, task.goal_neg_ids)


@pytest.mark.parametrize("name, size", SMALL)
@pytest.mark.parametrize("mode", [planner.OPTIMAL, planner.ANYTIME])
def test_generated_problems_plan_valid_and_as_short_as_pyperplan(name, size, mode, tmp_path):
    generate, _ = problems.SUITE[name]
    problem = generate(*size, random.Random(f"test:{name}:{size}")).problem
    domain, actions, types, pddl, program = _setup(name)
    state, statics = task_of(domain, problem, types)
    result = planner.plan(program, state, statics, problem.goal, max_horizon=40, mode=mode)
    assert result.found and result.optimal, result.reason
    _simulate(domain, actions, problem, result.actions)
    (tmp_path / "d.pddl").write_text(pddl)
    (tmp_path / "p.pddl").write_text(problem_to_pddl(domain, problem))
    reference = reference_plan(str(tmp_path / "d.pddl"), str(tmp_path / "p.pddl"))
    assert reference is not None and len(result.actions) == len(reference)


def _breadth_first(task: Task) -> int:
    seen, queue = {task.init}, deque([(task.init, 0)])
    while queue:
        state, depth = queue.popleft()
        if task.goal_met(state, task.goal_ids, task.goal_neg_ids):
            return depth
        for ga in task.applicable_actions(state):
            child = Task.apply(ga, state)
            if child not in seen:
                seen.add(child)
                queue.append((child, depth + 1))
    raise AssertionError("no plan")


HOUSE = Problem(
    "tiny",
    {"countertop_1": "receptacle", "cabinet_1": "receptacle", "fridge_1": "receptacle", "apple_1": "item"}
    | {"mug_1": "item", "book_1": "item"},
    {"hand_empty", "robot_at(countertop_1)", "openable(cabinet_1)", "openable(fridge_1)"}
    | {"container(cabinet_1)", "container(fridge_1)", "is_closed(cabinet_1)", "is_closed(fridge_1)"}
    | {"pickupable(apple_1)", "pickupable(mug_1)", "pickupable(book_1)", "at(apple_1,countertop_1)"}
    | {"at(mug_1,cabinet_1)", "at(book_1,countertop_1)", "can_cool(fridge_1)", "coolable(apple_1)"},
    ["at(apple_1,fridge_1)", "at(mug_1,countertop_1)"],
)


def test_household_plans_are_shortest_by_breadth_first_search():
    domain, actions, types, _, program = _setup("household")
    state, statics = task_of(domain, HOUSE, types)
    result = planner.plan(program, state, statics, HOUSE.goal)
    assert result.found
    _simulate(domain, actions, HOUSE, result.actions)
    assert len(result.actions) == _breadth_first(Task(domain, HOUSE, actions, types)) == 9


def _relevant(program, state, statics, goal) -> set[str]:
    tr = planner.translate(program)
    solver = asp.Solver()
    solver.add(tr.base + planner._facts(state, statics, goal))
    solver.ground([("base", [])])
    candidates = ["pick_up(book_1,countertop_1)", "pick_up(apple_1,countertop_1)", "cool(apple_1,fridge_1)"]
    candidates += ["open(fridge_1)", "put(book_1,cabinet_1)", "go_to(cabinet_1)"]
    present = solver.grounded_atoms([f"__rela({a})" for a in candidates])
    return {a for a, ok in zip(candidates, present, strict=True) if ok}


def test_only_actions_that_can_serve_the_goal_are_candidates():
    domain, _, types, _, program = _setup("household")
    state, statics = task_of(domain, HOUSE, types)
    # cooling changes nothing the goal needs; moving the apple and the mug needs the robot at the cabinet,
    # the fridge open, and the hand free, which a put of any object gives (so the book's moves count too)
    assert _relevant(program, state, statics, HOUSE.goal) == {
        "pick_up(apple_1,countertop_1)",
        "pick_up(book_1,countertop_1)",
        "open(fridge_1)",
        "put(book_1,cabinet_1)",
        "go_to(cabinet_1)",
    }


def test_relevance_follows_negative_preconditions_and_effect_conditions():
    program = asp.load_rules(
        "\n".join(
            [
                ":- action(go(X),T), holds(blocked,T).",  # blocked must be false: its deleter matters
                ":- action(go(X),T), not place(X).",
                "holds(at(X),T+1) :- action(go(X),T).",
                "-holds(blocked,T+1) :- action(unblock,T).",
                "holds(blocked,T+1) :- action(block,T).",
                "holds(done,T+1) :- action(finish,T), holds(at(b),T).",  # a condition: its fluent matters
                "holds(noise,T+1) :- action(shout,T).",
            ]
        )
    )
    state, statics = ["blocked"], ["place(a)", "place(b)"]
    result = planner.plan(program, state, statics, ["done"])
    assert result.actions == ["unblock", "go(b)", "finish"]
    tr = planner.translate(program)
    solver = asp.Solver()
    solver.add(tr.base + planner._facts(state, statics, ["done"]))
    solver.ground([("base", [])])
    atoms = ["__rela(unblock)", "__rela(go(b))", "__rela(finish)", "__rela(shout)", "__rela(block)"]
    assert solver.grounded_atoms(atoms) == [True, True, True, False, False]


def test_the_horizon_lower_bound_counts_goal_atoms_per_step():
    domain, _, types, _, program = _setup("gripper")
    problem = problems.gripper(2, random.Random(0)).problem
    state, statics = task_of(domain, problem, types)
    tr = planner.translate(program)
    solver = asp.Solver()
    solver.add(tr.base + planner._facts(state, statics, problem.goal))
    solver.ground([("base", [])])
    assert solver.grounded_numbers("__gk") == [1]  # a drop delivers one ball


class _Stopped:
    """A solver whose every solve runs out of time, with the models given."""

    def __init__(self, models):
        self.models = models

    def solve(self, models, timeout, clock):
        return asp.SolveResult(None, self.models, timed_out=True)

    def search_counts(self):
        return {"choices": 0, "conflicts": 0, "variables": 0, "constraints": 0}


def test_an_anytime_plan_is_labelled_when_its_improvement_runs_out():
    search = planner._Search(None, planner.ANYTIME, None, None, 0.0, None)  # type: ignore[arg-type]
    result = search.improve(
        _Stopped([["action(b,0)", "action(c,1)"]]), ["action(a,0)", "action(b,1)", "action(c,2)"]
    )
    assert result.found and not result.optimal and result.actions == ["b", "c"]
    assert result.to_json()["optimal"] is False


def test_a_plan_one_step_longer_than_a_horizon_proved_impossible_is_shortest():
    search = planner._Search(None, planner.AUTO, None, None, 0.0, None, known=1)  # type: ignore[arg-type]
    result = search.improve(_Stopped([]), ["action(a,0)", "action(b,1)"])
    assert result.actions == ["a", "b"] and result.optimal
    search.known = 0
    assert not search.improve(_Stopped([]), ["action(a,0)", "action(b,1)"]).optimal


def _gripper4():
    domain, actions, types, _, program = _setup("gripper")
    problem = problems.gripper(4, random.Random(0)).problem
    return domain, actions, problem, program, *task_of(domain, problem, types)


@pytest.mark.parametrize("improved", [True, False])
def test_auto_mode_goes_on_as_anytime_when_the_proof_runs_out(monkeypatch, improved):
    domain, actions, problem, program, state, statics = _gripper4()
    real, horizons = planner._Search.solve, []

    def solve(self, solver, models, share=1.0):
        # the proofs of the horizons before 10 finish (the shortest plan has 11 steps), that of 10 runs out
        if not self.satisficing:
            horizons.append((self.known + 1, share))
            if self.known + 1 == 10:
                return asp.SolveResult(None, [], timed_out=True)
        elif models == 0 and not improved:
            return asp.SolveResult(None, [], timed_out=True)
        return real(self, solver, models, share)

    monkeypatch.setattr(planner._Search, "solve", solve)
    result = planner.plan(program, state, statics, problem.goal, timeout=600, mode=planner.AUTO)
    assert horizons[-1] == (10, planner._PROVE_SHARE)  # the proof had half the time limit
    assert result.found, result.reason
    _simulate(domain, actions, problem, result.actions)
    if improved:  # the optimization finished: shortest, as breadth-first search says
        assert result.optimal and len(result.actions) == 11
    else:  # the first plan of horizon 15 (10 * 1.5), not proved shortest
        assert not result.optimal and 11 <= len(result.actions) <= 15


def test_auto_mode_with_time_to_spare_proves_the_plan_shortest():
    domain, actions, problem, program, state, statics = _gripper4()
    auto = planner.plan(program, state, statics, problem.goal, timeout=600, mode=planner.AUTO)
    _simulate(domain, actions, problem, auto.actions)
    assert auto.optimal and len(auto.actions) == 11


def test_unknown_mode_is_refused():
    program = asp.load_rules("holds(p,T+1) :- action(a,T).")
    with pytest.raises(Exception, match="unknown planning mode 'fast': choose optimal, anytime or auto"):
        planner.plan(program, ["q"], [], ["p"], mode="fast")


def test_hints_name_the_callers_timeout_option():
    program = asp.load_rules("holds(p(X),T+1) :- action(a(X),T).\n:- action(a(X),T), not o(X).")
    result = planner.plan(program, ["q"], ["o(x)"], ["p(x)"], timeout=1e-9, timeout_option="--plan-timeout")
    assert result.status == "timeout"
    assert "--plan-timeout 1e-09s" in result.reason and result.reason.endswith("raise --plan-timeout")
    assert "--timeout" not in result.reason.replace("--plan-timeout", "")


def test_run_takes_plan_timeout_and_max_horizon(runner):
    run = ["run", "--env", "crafting", "-m", "clmasp", "-n", "1", "-v", "--max-horizon", "1"]
    result = runner.invoke(app, [*run, "--plan-timeout", "1e-9"])
    assert result.exit_code == 0, result.stderr
    assert "raise --plan-timeout" in result.stderr and "raise --timeout" not in result.stderr
    result = runner.invoke(app, run)
    assert result.exit_code == 0, result.stderr
    assert "no plan within --max-horizon 1 steps; raise it" in result.stderr


@pytest.mark.parametrize("mode", ["anytime", "auto"])
def test_run_plans_in_the_mode_of_plan_mode(runner, tmp_path, monkeypatch, mode):
    import json
    from pathlib import Path

    data = Path(__file__).parent / "data" / "gripper"
    domain, actions, types, _, _ = _setup("gripper")
    rules = tmp_path / "g.lp"
    rules.write_text(ground_truth.domain_rules(domain, actions, types))
    modes, plan = [], planner.plan
    monkeypatch.setattr(planner, "plan", lambda *a, **k: modes.append(k["mode"]) or plan(*a, **k))
    env = f"pddl:{data / 'domain.pddl'}:{data / 'problem.pddl'}"
    log = tmp_path / "run.jsonl"
    run = ["run", "--env", env, "--rules", str(rules), "-n", "1", "--plan-mode", mode, "-o", str(log)]
    result = runner.invoke(app, run)
    assert result.exit_code == 0, result.stderr
    assert modes and set(modes) == {mode}
    (episode,) = [json.loads(line) for line in log.read_text().splitlines()]
    steps = episode["trajectory"]
    assert all(step["affordance"] for step in steps) and len(steps) >= 11  # 11: the shortest plan
    assert "SUCCESS" in result.stderr and "0 failed" in result.stderr


@pytest.mark.parametrize("mode", ["anytime", "auto"])
def test_plan_modes_say_whether_the_plan_is_proved_shortest(runner, tmp_path, mode):
    rules = tmp_path / "g.lp"
    domain, actions, types, _, _ = _setup("gripper")
    rules.write_text(ground_truth.domain_rules(domain, actions, types))
    problem = tmp_path / "p.pddl"
    problem.write_text(problem_to_pddl(domain, problems.gripper(2, random.Random(0)).problem))
    (tmp_path / "domain.pddl").write_text(scale_domain("gripper")[3])
    result = runner.invoke(app, ["plan", "--rules", str(rules), "--problem", str(problem), "--mode", mode])
    assert result.exit_code == 0, result.stderr
    assert len(result.stdout.splitlines()) == 5 and "plan: 5 steps (shortest)" in result.stderr


def test_bench_scale_puts_the_three_planners_side_by_side():
    from nesyc_cli.bench import SPEED_ENTRIES
    from nesyc_cli.bench.planning import _fast_downward, bench_scale

    sizes = {"gripper": [(2,)], "household": [(1, 1)]}
    result = bench_scale(domains=("gripper", "household"), sizes=sizes, timeout=120)
    gripper, house = result["problems"]
    assert (gripper["domain"], gripper["size"], house["size"]) == ("gripper", "balls=2", "k=1,m=1")
    assert "pyperplan" not in house  # conditional effects: pyperplan reads typed STRIPS only
    planners = ["nesyc", "pyperplan"] + (["fast-downward"] if _fast_downward() else [])
    assert {gripper[p]["length"] for p in planners} == {5}
    assert all(gripper[p]["optimal"] and gripper[p]["status"] == "found" for p in planners)
    assert result["summary"]["nesyc"]["solved"] == 2
    assert result["summary"]["nesyc"]["time_vs_objects"][0][:2] == ("gripper", 6)
    lines = SPEED_ENTRIES["planning-scale"].describe(result, 0)
    assert lines[-2].startswith("  gripper balls=2 (6 objects): nesyc: 5 steps in ")
    table = SPEED_ENTRIES["planning-scale"].describe(result, 1)[len(lines) :]
    assert table[0].startswith("| domain | size | objects | nesyc | pyperplan |")
    assert table[2].startswith("| gripper | balls=2 | 6 | ") and " (5) |" in table[2]
    assert table[3].startswith("| household | k=1,m=1 | ") and table[3].count(" – ") == 1  # no pyperplan


def test_bench_scale_runs_nesyc_before_the_redundant_constraints_beside_it():
    from nesyc_cli.bench import SPEED_ENTRIES
    from nesyc_cli.bench.planning import BASELINE, bench_scale

    sizes = {"gripper": [(4,)]}
    result = bench_scale(domains=("gripper",), sizes=sizes, timeout=120, planners=("nesyc",), baseline=True)
    (row,) = result["problems"]
    assert result["baseline"] == BASELINE and row[BASELINE]["length"] == row["nesyc"]["length"] == 11
    assert result["summary"][BASELINE]["solved"] == result["summary"]["nesyc"]["solved"] == 1
    assert result["mode"] == "auto" and row["nesyc"]["optimal"] and row[BASELINE]["optimal"]
    line = SPEED_ENTRIES["planning-scale"].describe(result, 0)[-1]
    assert line.startswith("  gripper balls=4 (8 objects): nesyc before: 11 steps in ")
    assert "; nesyc: 11 steps in " in line and "pyperplan: -" in line


def test_clingo_options_replace_the_planners_own_of_the_same_name():
    domain, actions, problem, program, state, statics = _gripper4()
    for options in ((), ("--sat-prepro=no", "--configuration=trendy")):  # twice, clingo would refuse them
        result = planner.plan(program, state, statics, problem.goal, options=options)
        assert result.found and len(result.actions) == 11
    assert planner._solver_options(["-t", "1", "--eq=3"], ["--eq=0"]) == ["-t", "1", "--eq=0"]


def test_the_issue_17_table_problems_are_labelled_and_sized_as_there():
    table = {g.label: g for g in problems.table()}
    assert list(table) == list(problems.TABLE) and [problems.table_steps(k) for k in table] == [
        17,
        35,
        23,
        12,
        20,
        24,
    ]
    gripper = table["gripper prob03, 23 steps"].problem  # the IPC shape: every ball from rooma to roomb
    balls = sorted(o for o, t in gripper.objects.items() if t == "ball")
    assert len(balls) == 8 and len(gripper.objects) == 12
    assert {f"at({b},rooma)" for b in balls} <= gripper.init and gripper.goal == [
        f"at({b},roomb)" for b in balls
    ]
    again = problems.table()  # drawn from their own seeds: the same problems every time
    assert [(g.problem.init, g.problem.goal) for g in again] == [
        (g.problem.init, g.problem.goal) for g in table.values()
    ]
    assert table["blocks 12 (24 steps)"].size == "blocks=12"


@pytest.mark.parametrize("label", ["gripper prob03, 23 steps", "miconic, 17 steps"])
def test_fast_downward_finds_the_table_length_of_the_quick_table_problems(label, tmp_path):
    from nesyc_cli.bench.planning import _external, _fast_downward

    driver = _fast_downward()
    if driver is None:
        pytest.skip("up-fast-downward is not installed")
    (generated,) = [g for g in problems.table() if g.label == label]
    domain, _, _, pddl = scale_domain(generated.domain)
    (tmp_path / "d.pddl").write_text(pddl)
    (tmp_path / "p.pddl").write_text(problem_to_pddl(domain, generated.problem))
    files = [str(tmp_path / "d.pddl"), str(tmp_path / "p.pddl"), "--search", "astar(lmcut())"]
    row = _external(
        [sys.executable, driver, "--plan-file", str(tmp_path / "plan"), *files], 60, tmp_path / "plan"
    )
    assert row["status"] == "found" and row["length"] == problems.table_steps(label)


def test_the_planning_table_entry_labels_its_rows_and_runs_only_when_named():
    from dataclasses import replace

    from nesyc_cli.bench import SPEED_ENTRIES, chosen_entries
    from nesyc_cli.bench.planning import bench_scale

    assert "planning-table" not in chosen_entries([]) and "planning-scale" in chosen_entries([])
    assert chosen_entries(["planning-table", "scoring"]) == ["scoring", "planning-table"]
    sibling = replace(problems.gripper(4, random.Random(0)), label="gripper prob01, 11 steps")
    result = {"issue": 17, **bench_scale(timeout=60, planners=("nesyc",), chosen=[sibling])}
    (row,) = result["problems"]
    assert row["label"] == sibling.label and row["nesyc"]["length"] == problems.table_steps(sibling.label)
    lines = SPEED_ENTRIES["planning-table"].describe(result, 0)
    assert lines[0].startswith("issue #17's table problems (CPU seconds, limit 60 s CPU, nesyc auto):")
    assert lines[-1].startswith(
        "  gripper prob01, 11 steps: gripper balls=4 (8 objects): nesyc: 11 steps in "
    )
    table = SPEED_ENTRIES["planning-table"].describe(result, 1)[len(lines) :]
    assert table[0] == "| problem | domain | size | objects | nesyc |"
    assert (
        table[2].startswith("| gripper prob01, 11 steps | gripper | balls=4 | 8 | ") and " (11) |" in table[2]
    )
