"""The task planner Ψ_plan: shortest plans checked by an independent STRIPS simulator and breadth-first search."""

from __future__ import annotations

import itertools
import json
import random
from collections import deque
from pathlib import Path

import pytest

from nesyc_cli import asp
from nesyc_cli.cli import app
from nesyc_cli.errors import InputError, PlanningError, UsageError
from nesyc_cli.planning import planner

PLANNER = Path(__file__).parent / "data" / "planner"
BLOCKS = str(PLANNER / "blocksworld.lp")
GRIPPER = str(PLANNER / "gripper.lp")
SUSSMAN_STATE = ["on(c,a)", "ontable(a)", "ontable(b)", "clear(c)", "clear(b)", "handempty"]
SUSSMAN_STATICS = ["block(a)", "block(b)", "block(c)"]
SUSSMAN_GOAL = ["on(a,b)", "on(b,c)"]


# ---------------------------------------------------------------- an independent STRIPS model


def blocks_ops(blocks):
    ops = {}
    for x in blocks:
        ops[f"pick_up({x})"] = (
            {f"clear({x})", f"ontable({x})", "handempty"},
            {f"holding({x})"},
            {f"ontable({x})", f"clear({x})", "handempty"},
        )
        ops[f"put_down({x})"] = (
            {f"holding({x})"},
            {f"ontable({x})", f"clear({x})", "handempty"},
            {f"holding({x})"},
        )
        for y in blocks:
            if x == y:
                continue
            ops[f"stack({x},{y})"] = (
                {f"holding({x})", f"clear({y})"},
                {f"on({x},{y})", f"clear({x})", "handempty"},
                {f"holding({x})", f"clear({y})"},
            )
            ops[f"unstack({x},{y})"] = (
                {f"on({x},{y})", f"clear({x})", "handempty"},
                {f"holding({x})", f"clear({y})"},
                {f"on({x},{y})", f"clear({x})", "handempty"},
            )
    return ops


def gripper_ops(rooms, balls, grippers):
    ops = {}
    for a, b in itertools.permutations(rooms, 2):
        ops[f"move({a},{b})"] = ({f"at_robby({a})"}, {f"at_robby({b})"}, {f"at_robby({a})"})
    for ball, room, g in itertools.product(balls, rooms, grippers):
        ops[f"pick({ball},{room},{g})"] = (
            {f"at({ball},{room})", f"at_robby({room})", f"free({g})"},
            {f"carry({ball},{g})"},
            {f"at({ball},{room})", f"free({g})"},
        )
        ops[f"drop({ball},{room},{g})"] = (
            {f"carry({ball},{g})", f"at_robby({room})"},
            {f"at({ball},{room})", f"free({g})"},
            {f"carry({ball},{g})"},
        )
    return ops


def simulate(ops, state, actions, goal):
    """Apply the plan step by step, asserting every precondition held and the goal holds at the end."""
    state = frozenset(state)
    for step, action in enumerate(actions):
        assert action in ops, f"step {step}: {action} is not an action of the domain"
        pre, add, delete = ops[action]
        assert pre <= state, f"step {step}: {action} needs {sorted(pre - state)}"
        state = (state - delete) | add
    assert set(goal) <= state, f"goal atoms {sorted(set(goal) - state)} do not hold after the plan"
    return state


def shortest_length(ops, state, goal):
    """Breadth-first search: the optimal plan length, or None."""
    start, goal = frozenset(state), set(goal)
    seen, queue = {start}, deque([(start, 0)])
    while queue:
        current, depth = queue.popleft()
        if goal <= current:
            return depth
        for pre, add, delete in ops.values():
            if pre <= current:
                nxt = (current - delete) | add
                if nxt not in seen:
                    seen.add(nxt)
                    queue.append((nxt, depth + 1))
    return None


def random_towers(blocks, rng):
    order = blocks[:]
    rng.shuffle(order)
    towers = []
    for b in order:
        if towers and rng.random() < 0.5:
            rng.choice(towers).append(b)
        else:
            towers.append([b])
    facts = []
    for tower in towers:
        facts += [f"ontable({tower[0]})", f"clear({tower[-1]})"]
        facts += [f"on({u},{lo})" for lo, u in zip(tower, tower[1:], strict=False)]
    return facts


@pytest.fixture(scope="module")
def blocks():
    return asp.load_rule_file(BLOCKS)


@pytest.fixture(scope="module")
def gripper():
    return asp.load_rule_file(GRIPPER)


# ---------------------------------------------------------------- plans


def test_sussman_anomaly_takes_six_steps(blocks):
    result = planner.plan(blocks, SUSSMAN_STATE, SUSSMAN_STATICS, SUSSMAN_GOAL)
    assert result.found and result.horizon == 6 and len(result.actions) == 6
    simulate(blocks_ops("abc"), SUSSMAN_STATE, result.actions, SUSSMAN_GOAL)


@pytest.mark.parametrize("seed", range(6))
def test_random_blocksworld_plans_are_valid_and_optimal(blocks, seed):
    rng = random.Random(seed)
    names = [f"b{i}" for i in range(4)]
    state = random_towers(names, rng) + ["handempty"]
    goal = sorted(a for a in random_towers(names, rng) if a.startswith("on(")) or ["holding(b0)"]
    ops = blocks_ops(names)
    result = planner.plan(blocks, state, [f"block({b})" for b in names], goal)
    assert result.found
    simulate(ops, state, result.actions, goal)
    assert len(result.actions) == shortest_length(ops, state, goal)


def test_gripper_plan_is_valid_optimal_and_admitted_by_the_rules(gripper):
    rooms, balls, grippers = ["ra", "rb"], ["b1", "b2", "b3"], ["left", "right"]
    state = ["at_robby(ra)", "free(left)", "free(right)", "at(b1,ra)", "at(b2,ra)", "at(b3,rb)"]
    statics = (
        [f"room({r})" for r in rooms] + [f"ball({b})" for b in balls] + [f"gripper({g})" for g in grippers]
    )
    goal = ["at(b1,rb)", "at(b2,rb)", "at(b3,ra)"]
    ops = gripper_ops(rooms, balls, grippers)
    result = planner.plan(gripper, state, statics, goal)
    assert result.found
    simulate(ops, state, result.actions, goal)
    assert len(result.actions) == shortest_length(ops, state, goal) == 8
    # the rules' own semantics (DESIGN.md: one transition = holds(_,0) + action(a,0)) agree step by step
    current = set(state)
    for action in result.actions:
        admitted, adds, deletes = asp.evaluate_one(gripper.text, sorted(current), action, statics)
        assert admitted, action
        current = (current - deletes) | adds
    assert set(goal) <= current


def _search(program, mode=planner.ANYTIME, timeout=None):
    clock = __import__("time").perf_counter
    deadline = None if timeout is None else clock() + timeout
    tr = planner.translate(program)
    return planner._Search(tr, mode, deadline, asp.limits.current(), clock(), None, timeout=timeout)


def test_quick_actions_leave_out_what_only_restores_a_fluent_the_state_has(gripper):
    state = ["at_robby(ra)", "free(left)", "free(right)", "at(b1,ra)", "at(b2,ra)", "at(b3,ra)"]
    statics = ["room(ra)", "room(rb)", "ball(b1)", "ball(b2)", "ball(b3)", "gripper(left)", "gripper(right)"]
    search = _search(gripper)
    full = search.solver(state, statics, ["at(b1,rb)"], ())
    quick = search.quick_actions(full)
    assert quick == [  # move(rb,rb) and pick(b1,rb,_) pass the delete relaxation
        "drop(b1,rb,left)",
        "drop(b1,rb,right)",
        "move(ra,rb)",
        "move(rb,rb)",
        "pick(b1,ra,left)",
        "pick(b1,ra,right)",
        "pick(b1,rb,left)",
        "pick(b1,rb,right)",
    ]
    relevant = {a for (a,) in full.grounded_args("__rela", 1)}
    assert len(relevant) == 28 and {"drop(b2,ra,left)", "pick(b3,ra,right)"} <= relevant - set(quick)
    result = planner.plan(gripper, state, statics, ["at(b1,rb)"], mode="anytime", timeout=60)
    simulate(
        gripper_ops(["ra", "rb"], ["b1", "b2", "b3"], ["left", "right"]), state, result.actions, ["at(b1,rb)"]
    )
    assert len(result.actions) == 3 and result.optimal


def test_anytime_goes_on_with_every_action_when_the_quick_ones_have_no_plan(blocks):
    # the hand, empty at the start, must be emptied again by putting c down: put_down(c) is not quick
    search = _search(blocks, timeout=60)
    full = search.solver(SUSSMAN_STATE, SUSSMAN_STATICS, SUSSMAN_GOAL, ())
    assert "put_down(c)" not in search.quick_actions(full)
    assert search.quick(full, (SUSSMAN_STATE, SUSSMAN_STATICS, SUSSMAN_GOAL, 30, ()), 1) is None
    result = planner.plan(blocks, SUSSMAN_STATE, SUSSMAN_STATICS, SUSSMAN_GOAL, mode="anytime", timeout=60)
    simulate(blocks_ops(["a", "b", "c"]), SUSSMAN_STATE, result.actions, SUSSMAN_GOAL)
    assert len(result.actions) == 6 and result.optimal


def test_planner_does_not_depend_on_predicate_or_variable_names(blocks):
    renamed = (BLOCKS_TEXT := (PLANNER / "blocksworld.lp").read_text())
    for old, new in (
        ("pick_up", "grab"),
        ("put_down", "drop"),
        ("stack", "place"),
        ("ontable", "low"),
        ("clear", "free"),
        ("holding", "carried"),
        ("handempty", "idle"),
        ("block", "cube"),
        ("(on(", "(atop("),
        ("T", "Step"),
    ):
        renamed = renamed.replace(old, new)
    assert renamed != BLOCKS_TEXT
    program = asp.load_rules(renamed, "renamed.lp")
    rename = {"on": "atop", "ontable": "low", "clear": "free", "handempty": "idle"}

    def tr(atom):
        name, _, rest = atom.partition("(")
        return rename.get(name, name) + (("(" + rest) if rest else "")

    result = planner.plan(
        program,
        [tr(a) for a in SUSSMAN_STATE],
        ["cube(a)", "cube(b)", "cube(c)"],
        [tr(a) for a in SUSSMAN_GOAL],
    )
    assert len(result.actions) == 6 and result.actions[-1] == "place(a,b)"


def test_plans_are_deterministic_under_reordering(blocks):
    first = planner.plan(blocks, SUSSMAN_STATE, SUSSMAN_STATICS, SUSSMAN_GOAL).actions
    shuffled = asp.Program(list(reversed(blocks.rules)))
    again = planner.plan(shuffled, list(reversed(SUSSMAN_STATE)), SUSSMAN_STATICS[::-1], SUSSMAN_GOAL[::-1])
    assert again.actions == first


def test_translation_is_cached_per_rule_set(blocks):
    assert planner.translate(blocks) is planner.translate(asp.load_rule_file(BLOCKS))


def test_candidates_use_necessary_preconditions_and_fall_back_to_the_domain(gripper):
    tr = planner.translate(gripper)
    assert (
        "__ra(move(NESYC_A0,NESYC_A1)) :- __rh(at_robby(NESYC_A0)), room(NESYC_A1)." in tr.base.splitlines()
    )
    assert (
        "__cand(move(NESYC_A0,NESYC_A1),t-1) :- __rela(move(NESYC_A0,NESYC_A1)), holds(at_robby(NESYC_A0),(t-1))."
        in tr.step.splitlines()
    )
    program = asp.load_rules("holds(p(X),T+1) :- action(a(X,Y),T).\n:- action(a(X,Y),T), holds(q(X),T).")
    assert (
        "__ra(a(NESYC_A0,NESYC_A1)) :- __dom(NESYC_A0), __dom(NESYC_A1)." in planner.translate(program).base
    )
    # a rule the relaxation cannot read (time inside another predicate): candidates range over the domain
    program = asp.load_rules("holds(p(X),T+1) :- action(a(X),T), tick(T).\ntick(T) :- holds(q,T).")
    assert "__cand(a(NESYC_A0),t-1) :- __dom(NESYC_A0)." in planner.translate(program).step.splitlines()
    # the constraint that is not a single negated literal still holds: never move into the same room
    result = planner.plan(
        gripper,
        ["at_robby(r1)", "at(x,r2)", "free(g)"],
        ["room(r1)", "room(r2)", "ball(x)", "gripper(g)"],
        ["at(x,r1)"],
    )
    assert result.actions == ["move(r1,r2)", "pick(x,r2,g)", "move(r2,r1)", "drop(x,r1,g)"]


def test_negative_preconditions_and_background_rules_apply_per_step():
    rules = asp.load_rules(
        "% a switch toggles a light; a broken lamp cannot be lit; lit lamps stay warm\n"
        "holds(on(L),T+1) :- action(toggle(L),T), not holds(on(L),T).\n"
        "-holds(on(L),T+1) :- action(toggle(L),T), holds(on(L),T).\n"
        ":- action(toggle(L),T), not lamp(L).\n"
        ":- holds(on(L),T), broken(L).\n"
        "lamp(L) :- desk_lamp(L).\n"
        "holds(warm(L),T) :- holds(on(L),T).\n"
    )
    result = planner.plan(rules, ["on(a)"], ["desk_lamp(a)", "lamp(b)"], ["on(b)", "warm(b)"])
    assert result.actions == ["toggle(b)"]
    result = planner.plan(rules, [], ["lamp(a)", "lamp(b)", "broken(b)"], ["on(b)"], max_horizon=3)
    assert (result.status, result.reason) == ("horizon", "no plan within --max-horizon 3 steps; raise it")
    assert planner.plan(rules, ["on(a)"], ["lamp(a)"], ["warm(a)"]).actions == []  # derived at time 0


def test_unreachable_goal_atoms_are_named(blocks):
    statics = [*SUSSMAN_STATICS, "table(t)"]  # t is known but no block, so nothing can pick it up
    result = planner.plan(blocks, SUSSMAN_STATE, statics, ["on(a,b)", "holding(t)", "on(t,a)"])
    assert result.status == "unreachable" and result.actions == []
    assert result.reason == "goal atoms unreachable from this state under these rules: holding(t), on(t,a)"
    assert result.unreachable == ["holding(t)", "on(t,a)"]


def test_a_goal_about_unknown_objects_says_so(blocks):
    result = planner.plan(blocks, SUSSMAN_STATE, SUSSMAN_STATICS, ["on(a,b)", "holding(x)", "on(d,a)"])
    assert (result.status, result.actions) == ("unknown-object", [])
    assert result.reason == (
        "the goal names d, x, which no state or static fact mentions; "
        "check the spelling (a plan can only use objects of the state)"
    )


def test_an_empty_state_or_goal_says_so(blocks):
    result = planner.plan(blocks, [], [], ["on(a,b)"])
    assert (result.status, result.reason) == (
        "empty-state",
        "the state is empty (no fluents and no statics): give the facts to plan from",
    )
    with pytest.raises(
        InputError, match=r'^the goal is empty: give at least one goal atom, e.g. --goal "on\(a,b\)"$'
    ):
        planner.plan(blocks, SUSSMAN_STATE, SUSSMAN_STATICS, [])


def test_unreachable_is_found_after_the_horizon_too(blocks):
    statics = [*SUSSMAN_STATICS, "table(t)"]
    result = planner.plan(blocks, SUSSMAN_STATE, statics, ["holding(t)"], max_horizon=1)
    assert result.reason == "goal atoms unreachable from this state under these rules: holding(t)"


def test_horizon_limit_is_named(blocks):
    result = planner.plan(blocks, SUSSMAN_STATE, SUSSMAN_STATICS, SUSSMAN_GOAL, max_horizon=5)
    assert result.status == "horizon" and result.horizon == 5
    assert result.reason == "no plan within --max-horizon 5 steps; raise it"


def test_timeout_is_named(blocks):
    result = planner.plan(blocks, SUSSMAN_STATE, SUSSMAN_STATICS, SUSSMAN_GOAL, timeout=1e-9)
    assert result.status == "timeout"
    assert (
        result.reason == "no plan found within --timeout 1e-09s (searched up to horizon 0); raise --timeout"
    )


def test_a_goal_already_true_gives_the_empty_plan(blocks):
    result = planner.plan(blocks, SUSSMAN_STATE, SUSSMAN_STATICS, ["on(c,a)", "handempty"])
    assert result.found and result.actions == [] and result.horizon == 0


def test_bad_atoms_and_rules_the_planner_cannot_place(blocks):
    with pytest.raises(InputError, match=r"goal: atom 'on\(X,b\)' is not ground; use constants only"):
        planner.plan(blocks, SUSSMAN_STATE, SUSSMAN_STATICS, ["on(X,b)"])
    two_times = asp.load_rules(":- action(a(X),T), holds(p(X),U), U < T.", "two.lp")
    with pytest.raises(
        PlanningError,
        match=r"^two.lp:1: rule uses several time variables \(T, U\); the planner "
        r"needs one, e.g. T and T\+1$",
    ):
        planner.plan(two_times, [], [], ["p(a)"])
    same_time = asp.load_rules("holds(p(X),T) :- action(a(X),T).", "same.lp")
    with pytest.raises(
        PlanningError,
        match=r"^same.lp:1: an effect must be at the time after its action "
        r"\(T\+1 for action\(_,T\)\)$",
    ):
        planner.plan(same_time, [], [], ["p(a)"])
    with pytest.raises(UsageError, match="--timeout must be more than 0 seconds"):
        planner.plan(blocks, [], [], ["on(a,b)"], timeout=0)


# ---------------------------------------------------------------- reading state and goal


def test_facts_files_split_fluents_and_statics_by_the_rules(blocks):
    fluents = planner.translate(blocks).fluents
    task = planner.read_state(
        "holds(on(c,a),0). ontable(a)\nclear(b), block(a). % comment\n", "s.lp", fluents
    )
    assert task.state == ["clear(b)", "on(c,a)", "ontable(a)"] and task.statics == ["block(a)"]
    with pytest.raises(InputError, match=r"^s.lp:2: state facts are at time 0, got holds\(clear\(b\),1\)$"):
        planner.read_state("block(a).\nholds(clear(b),1).", "s.lp", fluents)
    with pytest.raises(InputError, match=r"^s.lp:1: unbalanced parentheses$"):
        planner.read_state("on(a,b", "s.lp", fluents)
    assert planner.read_goal("on(a,b), holds(clear(c),3).\nontable(d)", "g") == [
        "clear(c)",
        "on(a,b)",
        "ontable(d)",
    ]


def test_jsonl_example_and_experience_lines():
    example = {
        "id": "e1",
        "label": 1,
        "action": "pick_up(a)",
        "state": ["clear(a)"],
        "statics": ["block(a)"],
        "goal": ["holding(a)"],
    }
    task = planner.read_state(json.dumps(example), "ex.jsonl", set())
    assert (task.state, task.statics, task.goal) == (["clear(a)"], ["block(a)"], ["holding(a)"])
    episode = {
        "episode": "ep",
        "instruction": "",
        "trajectory": [
            {"action": "a", "affordance": True, "state": ["p"], "next_state": ["q"], "statics": ["s1"]},
            {"action": "b", "affordance": "true", "state": ["q"], "next_state": ["r"], "statics": ["s2"]},
        ],
    }
    text = json.dumps(example) + "\n" + json.dumps(episode) + "\n"
    with pytest.raises(UsageError, match=r"^two.jsonl has 2 lines; choose one with --line N$"):
        planner.read_state(text, "two.jsonl", set())
    start = planner.read_state(text, "two.jsonl", set(), line=2)
    end = planner.read_state(text, "two.jsonl", set(), line=2, start=False)
    assert (start.state, end.state, end.statics) == (["p"], ["r"], ["s1", "s2"])
    with pytest.raises(
        InputError,
        match=r'^x.jsonl:1: expected a "state" field \(an example line\) or a '
        r'"trajectory" \(an experience line\)$',
    ):
        planner.read_state('{"goal": []}', "x.jsonl", set())


# ---------------------------------------------------------------- the command line


def test_cli_prints_jsonl_and_text(runner, tmp_path):
    args = ["plan", "--rules", BLOCKS, "--state", str(PLANNER / "sussman.lp"), "--goal", "on(a,b), on(b,c)"]
    result = runner.invoke(app, args)
    assert result.exit_code == 0, result.output
    lines = [json.loads(line) for line in result.stdout.splitlines()]
    assert [r["step"] for r in lines] == list(range(6))
    simulate(blocks_ops("abc"), SUSSMAN_STATE, [r["action"] for r in lines], SUSSMAN_GOAL)
    assert "plan: 6 steps (shortest)" in result.stderr
    text = runner.invoke(app, [*args, "--text"])
    assert text.stdout.splitlines() == [r["action"] for r in lines]
    out = tmp_path / "plan.jsonl"
    assert runner.invoke(app, [*args, "-o", str(out)]).exit_code == 0
    assert out.read_text() == result.stdout


def test_cli_env_templates_parse_the_instruction_and_render_commands(runner):
    result = runner.invoke(
        app,
        [
            "plan",
            "--rules",
            BLOCKS,
            "--state",
            str(PLANNER / "sussman.lp"),
            "--env",
            str(PLANNER / "templates.yaml"),
            "--goal",
            "Build a tower of a on b on c.",
            "--text",
        ],
    )
    assert result.exit_code == 0, result.output
    assert result.stdout.splitlines()[0] == "unstack c from a"
    assert result.stdout.splitlines()[-1] == "stack a on b"
    bad = runner.invoke(
        app,
        [
            "plan",
            "--rules",
            BLOCKS,
            "--state",
            str(PLANNER / "sussman.lp"),
            "--env",
            str(PLANNER / "templates.yaml"),
            "--goal",
            "Make tea.",
        ],
    )
    assert bad.exit_code == 1
    assert (
        bad.stderr == "nesyc: error: no instruction template of --env "
        f"{PLANNER / 'templates.yaml'} matches 'Make tea.'\n"
    )


def test_cli_failures_are_one_line(runner, tmp_path):
    base = ["plan", "--rules", BLOCKS, "--state", str(PLANNER / "sussman.lp")]
    result = runner.invoke(app, [*base, "--goal", "on(a,b), on(b,c)", "--max-horizon", "5"])
    assert (result.exit_code, result.stdout) == (1, "")
    assert result.stderr == "nesyc: error: no plan within --max-horizon 5 steps; raise it\n"
    result = runner.invoke(app, [*base, "--goal", "holding(zz)"])
    assert result.stderr == (
        "nesyc: error: the goal names zz, which no state or static fact mentions; "
        "check the spelling (a plan can only use objects of the state)\n"
    )
    result = runner.invoke(app, [*base, "--goal", "on(c,a)"])
    assert (result.exit_code, result.stdout) == (0, "")
    assert "the goal already holds in this state: empty plan" in result.stderr
    result = runner.invoke(app, base)
    assert (result.exit_code, result.stderr) == (
        2,
        'nesyc: error: give --goal (the state has no "goal" field)\n',
    )
    unsafe = tmp_path / "unsafe.lp"
    unsafe.write_text("#script (python)\nimport os\n#end.\n")
    result = runner.invoke(
        app, ["plan", "--rules", str(unsafe), "--state", str(PLANNER / "sussman.lp"), "--goal", "on(a,b)"]
    )
    assert result.exit_code == 1
    assert result.stderr == (
        f"nesyc: error: {unsafe}:1: #script is not allowed: nesyc never runs code from a "
        "rule file; remove the block\n"
    )


def test_cli_reads_a_goal_from_the_state_line(runner, tmp_path):
    line = {
        "id": "x",
        "label": 1,
        "action": "pick_up(a)",
        "state": SUSSMAN_STATE,
        "statics": SUSSMAN_STATICS,
        "goal": SUSSMAN_GOAL,
    }
    path = tmp_path / "task.jsonl"
    path.write_text(json.dumps(line) + "\n")
    result = runner.invoke(app, ["plan", "--rules", BLOCKS, "--state", str(path)])
    assert result.exit_code == 0, result.output
    assert len(result.stdout.splitlines()) == 6


# ---------------------------------------------------------------- the benchmark


def test_bench_planning_reports_times_and_agrees_with_pyperplan():
    import statistics

    from nesyc_cli.bench.planning import bench_planning

    result = bench_planning(blocks=(3,), balls=(2,), per_size=2, seed=1)
    assert result["tasks"] == result["solved"] == result["same_length"] == 4
    assert result["nesyc"]["median_s"] <= result["nesyc"]["p95_s"]
    assert result["reference"]["planner"] == "pyperplan astar lmcut"
    rows = result["per_task"]
    assert [r["domain"] for r in rows] == ["blocksworld"] * 2 + ["gripper"] * 2
    medians = [statistics.median(r[k] for r in rows) for k in ("reference_seconds", "seconds")]
    assert result["ratio"] == pytest.approx(medians[0] / medians[1], abs=0.01)


@pytest.mark.parametrize("name, hand_written", [("blocksworld", BLOCKS), ("gripper", GRIPPER)])
def test_bench_rules_from_the_shipped_pddl_plan_as_the_hand_written_ones(name, hand_written):
    from nesyc_cli.bench.planning import domain_rules, generate_tasks

    shipped, reference = asp.load_rules(domain_rules(name)), asp.load_rule_file(hand_written)
    tasks = [t for t in generate_tasks(blocks=(4,), balls=(3,), per_size=2, seed=2) if t["domain"] == name]
    for task in tasks:
        ours = planner.plan(shipped, task["state"], task["statics"], task["goal"])
        theirs = planner.plan(reference, task["state"], task["statics"], task["goal"])
        assert ours.found and len(ours.actions) == len(theirs.actions)
        simulate(_independent_ops(task), task["state"], ours.actions, task["goal"])


def _independent_ops(task):
    kinds = {}
    for fact in task["statics"]:
        kind, _, rest = fact.partition("(")
        kinds.setdefault(kind, []).append(rest.rstrip(")"))
    if task["domain"] == "blocksworld":
        return blocks_ops(kinds["block"])
    return gripper_ops(kinds["room"], kinds["ball"], kinds["gripper"])


def test_a_state_that_violates_the_constraints_is_reported(blocks):
    rules = asp.Program([*blocks.rules, *asp.load_rules(":- holds(on(X,X),T).").rules])
    result = planner.plan(
        rules,
        ["on(a,a)", "clear(b)", "ontable(b)", "handempty"],
        ["block(a)", "block(b)"],
        ["holding(b)"],
        max_horizon=3,
    )
    assert result.status == "inconsistent"
    assert result.reason == (
        "the state violates the rules' constraints at time 0 (no answer set even without "
        "the goal); check the state and the background rules"
    )
    assert planner.plan(
        rules, ["on(a,b)", "clear(a)", "ontable(b)", "handempty"], ["block(a)", "block(b)"], ["holding(a)"]
    ).actions == ["unstack(a,b)"]
    unreachable = planner.plan(rules, ["on(a,a)", "handempty"], ["block(a)", "table(t)"], ["holding(t)"])
    assert unreachable.status == "inconsistent"


def test_cli_unknown_env_is_a_usage_error(runner):
    result = runner.invoke(
        app,
        [
            "plan",
            "--rules",
            BLOCKS,
            "--state",
            str(PLANNER / "sussman.lp"),
            "--env",
            "no_such_env",
            "--goal",
            "on(a,b)",
        ],
    )
    assert result.exit_code == 1
    assert result.stderr == (
        "nesyc: error: unknown env 'no_such_env': choose one of household, virtualhome, crafting, "
        "tabletop, pddl:DOMAIN.pddl:PROBLEM.pddl or a templates.yaml path\n"
    )
    one = runner.invoke(
        app, ["plan", "--rules", BLOCKS, "--state", str(PLANNER / "sussman.lp"), "--goal", "holding(b)"]
    )
    assert one.stdout == '{"step": 0, "action": "pick_up(b)"}\n' and "plan: 1 step (shortest)" in one.stderr


def test_derived_fluents_lose_inertia_but_state_constraints_do_not(blocks):
    lamps = asp.load_rules(
        "holds(on(L),T+1) :- action(toggle(L),T), not holds(on(L),T).\n"
        "-holds(on(L),T+1) :- action(toggle(L),T), holds(on(L),T).\n"
        ":- action(toggle(L),T), not lamp(L).\n"
        "holds(warm(L),T) :- holds(on(L),T).\n"
    )
    assert "__derived(warm(NESYC_A0),t) :- holds(warm(NESYC_A0),t-1)." in planner.translate(lamps).step
    # a background rule with a strongly negated head (a state constraint) keeps clear/1 inert
    extra = asp.load_rules("-holds(clear(Y),T) :- holds(on(X,Y),T).")
    rules = asp.Program([*blocks.rules, *extra.rules])
    assert not [s for s in planner.translate(rules).step.splitlines() if s.startswith("__derived(")]
    assert len(planner.plan(rules, SUSSMAN_STATE, SUSSMAN_STATICS, SUSSMAN_GOAL).actions) == 6
