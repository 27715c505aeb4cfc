"""The exported ground truth is true: on the simulator's own transitions the rules admit exactly the
actions that succeed and predict exactly the next state. And PDDL that nesyc cannot follow fails loudly."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from nesyc_cli import asp
from nesyc_cli.envs import make_env
from nesyc_cli.envs.ground_truth import domain_rules, expert_rules
from nesyc_cli.envs.pddl_engine import Task, load_domain, load_problem
from nesyc_cli.errors import EnvError
from nesyc_cli.formats.records import Example, read_episodes
from nesyc_cli.scoring import ExampleSet, evaluate, predicted_next_state

DATA = Path(__file__).parent / "data"
PDDL_DIRS = sorted(p.name for p in DATA.iterdir() if (p / "domain.pddl").is_file() and p.name != "derived")
SHIPPED = ("household", "virtualhome", "crafting")
WALK_STEPS = 150


def _pddl_task(name: str) -> Task:
    domain = load_domain(DATA / name / "domain.pddl")
    return Task(domain, load_problem(DATA / name / "problem.pddl", domain))


def _walk(task: Task, seed: int, steps: int = WALK_STEPS) -> list[Example]:
    """A random walk through the simulator: half the steps take an action that succeeds (self-loops
    such as move(a,a) included), the rest try a typed action that fails."""
    rng = np.random.default_rng(seed)
    state, out = task.init, []
    statics = sorted(task.statics)
    schemas = [task.domain.schemas[n] for n in task.agent_actions]
    for i in range(steps):
        applicable = task.applicable_actions(state)
        if applicable and rng.random() < 0.5:
            ga = applicable[int(rng.integers(len(applicable)))]
            after = task.apply(ga, state)
            out.append(Example(f"s{i}", 1, ga.atom, task.facts(state), statics, task.facts(after)))
            state = after
            continue
        schema = schemas[int(rng.integers(len(schemas)))]
        args = []
        for _, type_name in schema.params:
            pool = task.objects_of(type_name) if rng.random() < 0.8 else sorted(task.objects)
            args.append(pool[int(rng.integers(len(pool)))])
        atom = f"{schema.name}({','.join(args)})" if args else schema.name
        ga = task.actions.get(atom)
        if ga is None or not task.applicable(ga, state):
            out.append(Example(f"f{i}", 0, atom, task.facts(state), statics))
    return out


def _assert_faithful(rules: str, examples: list[Example], where: str) -> None:
    program = asp.load_rules(rules, where)
    results = evaluate(program, ExampleSet(examples))
    wrong = [(e.id, e.action) for e, r in zip(examples, results, strict=True) if r.admitted != bool(e.label)]
    assert not wrong, f"{where}: rules misclassify {wrong[:5]}"
    positives = [(e, r) for e, r in zip(examples, results, strict=True) if e.label]
    assert positives and any(not e.label for e in examples), where
    for example, result in positives:
        assert predicted_next_state(example, result) == set(example.next_state), (where, example.action)


@pytest.mark.parametrize("name", PDDL_DIRS)
def test_exported_rules_are_true_on_every_test_domain(name):
    task = _pddl_task(name)
    rules = domain_rules(task.domain, task.agent_actions, {})
    for seed in range(3):
        _assert_faithful(rules, _walk(task, seed), f"{name} seed {seed}")


@pytest.mark.parametrize("name", SHIPPED)
def test_exported_rules_are_true_on_every_shipped_env(name):
    rules = expert_rules(name)
    for seed in range(2):
        env = make_env(name, seed=seed).unwrapped
        env.reset(seed=seed)
        _assert_faithful(rules, _walk(env.task, seed), f"{name} seed {seed}")


def test_exact_solves_agree_with_the_batch_on_self_loops():
    """A no-op drive deletes and adds the same atom; PDDL keeps it, and so must one solve of the rules."""
    task = _pddl_task("gripper")
    rules = domain_rules(task.domain, task.agent_actions, {})
    state = task.facts(task.init)
    room = next(a for a in state if a.startswith("at_robby("))[len("at_robby(") : -1]
    loop = task.actions[f"move({room},{room})"]
    assert task.applicable(loop, task.init) and task.apply(loop, task.init) == task.init
    admitted, adds, deletes = asp.evaluate_one(rules, state, loop.atom, sorted(task.statics))
    assert admitted and (set(state) - deletes) | adds == set(state)


def test_a_parameter_named_t_does_not_capture_the_time_variable():
    task = _pddl_task("snacks")
    rules = domain_rules(task.domain, task.agent_actions, {})
    assert "holds(at(T2,P2),T+1) :- action(move_tray(T2,P1,P2),T)." in rules.splitlines()
    assert "move_tray(T," not in rules


def test_names_are_case_insensitive_and_costs_goal_order_and_numeric_names_are_accepted(capsys):
    task = _pddl_task("harbour")
    assert "action costs are ignored" in capsys.readouterr().err
    assert task.problem.name == "p42"
    assert sorted(task.problem.goal) == ["crate_at(c1,south)", "crate_at(c2,east)"]
    assert {"isdeep(north)", "isdeep(south)", "harbour(north)"} <= task.statics
    assert "sail(ferry,north,south)" in {ga.atom for ga in task.applicable_actions(task.init)}


def _domain(tmp_path, requirements: str, action: str, extra: str = "") -> Path:
    path = tmp_path / "domain.pddl"
    path.write_text(
        f"(define (domain d) (:requirements :strips :typing {requirements}) (:types a b)"
        f" (:predicates (p ?x) (q ?x)) {extra} (:action act {action}))"
    )
    return path


def test_unsupported_pddl_names_the_file_and_the_action(tmp_path):
    oneof = _domain(tmp_path, ":non-deterministic", ":parameters (?x) :effect (oneof (p ?x) (q ?x))")
    with pytest.raises(EnvError, match=rf"^{oneof}: action act: non-deterministic effects are not supported"):
        load_domain(oneof)
    numeric = _domain(
        tmp_path,
        ":numeric-fluents",
        ":parameters (?x) :precondition (> (fuel) 1) :effect (p ?x)",
        "(:functions (fuel) - number)",
    )
    with pytest.raises(EnvError, match=rf"^{numeric}: action act: numeric fluents are not supported"):
        load_domain(numeric)
    either = _domain(tmp_path, "", ":parameters (?x - (either a b)) :effect (p ?x)")
    with pytest.raises(EnvError, match=rf"^{either}: action act: 'either' types are not supported"):
        load_domain(either)


def test_derived_predicates_are_refused_with_a_fix():
    with pytest.raises(EnvError) as caught:
        load_domain(DATA / "derived" / "domain.pddl")
    assert str(caught.value) == (
        f"{DATA / 'derived' / 'domain.pddl'}: derived predicates (:derived busy) are not supported; "
        "write their definitions into the preconditions and goals that use them"
    )


# ---------------------------------------------------------------- no silent failures in the commands


def _blocks_problem(tmp_path, blocks: int, goal: str) -> str:
    names = [f"b{i}" for i in range(blocks)]
    init = " ".join(f"(ontable {b}) (clear {b})" for b in names)
    path = tmp_path / f"blocks{blocks}.pddl"
    path.write_text(
        f"(define (problem p) (:domain blocksworld) (:objects {' '.join(names)} - block)"
        f" (:init (handempty) {init}) (:goal (and {goal})))"
    )
    return f"pddl:{DATA / 'blocksworld' / 'domain.pddl'}:{path}"


def test_collect_fails_when_the_goal_is_unreachable_and_nothing_was_collected(tmp_path):
    from nesyc_cli.envs.collect import collect

    env = _blocks_problem(tmp_path, 2, "(on b0 b1) (on b1 b0)")
    with pytest.raises(EnvError) as caught:
        collect(env, episodes=2, fail_rate=0.0, explore=0.0)
    assert str(caught.value) == (
        f"{env}: nothing was collected, every episode has 0 steps: "
        "the goal is unreachable from the initial state"
    )


def test_collect_warns_and_counts_episodes_that_hit_the_planner_limit(tmp_path):
    from nesyc_cli.cli import app
    from nesyc_cli.envs.text import PLAN_EXPANSIONS

    env = _blocks_problem(tmp_path, 7, "(on b0 b1) (on b1 b0)")
    out = tmp_path / "exp.jsonl"
    result = CliRunner().invoke(
        app, ["collect", "--env", env, "-n", "2", "--max-steps", "2", "--fail-rate", "1", "-o", str(out)]
    )
    assert result.exit_code == 0, result.output
    reason = f"the reference planner stopped at its limit of {PLAN_EXPANSIONS} expansions"
    assert f"warning: {env}: 2 of 2 episodes have no reference plan ({reason})" in result.stderr
    assert "2 without a reference plan" in result.stderr
    episodes = read_episodes(str(out))
    assert [e.extra["reference_plan_missing"] for e in episodes] == [reason, reason]


def test_pddl_experiences_name_their_files_so_parse_needs_no_env(tmp_path):
    from nesyc_cli.cli import app

    domain, problem = DATA / "snacks" / "domain.pddl", DATA / "snacks" / "problem.pddl"
    out = tmp_path / "exp.jsonl"
    runner = CliRunner()
    result = runner.invoke(app, ["collect", "--env", f"pddl:{domain}:{problem}", "-n", "1", "-o", str(out)])
    assert result.exit_code == 0, result.output
    episode = read_episodes(str(out))[0]
    assert (episode.env, episode.extra["pddl_domain"], episode.extra["pddl_problem"]) == (
        "pddl",
        str(domain),
        str(problem),
    )
    parsed = runner.invoke(app, ["parse", str(out)])
    assert parsed.exit_code == 0, parsed.output
    examples = [json.loads(line) for line in parsed.stdout.splitlines()]
    steps = episode.trajectory
    assert [(e["action"], e["state"]) for e in examples] == [(s.action_atom, s.state) for s in steps]


def test_run_on_a_pddl_env_collects_its_own_seed_set(tmp_path):
    from nesyc_cli.cli import app

    env = f"pddl:{DATA / 'gripper' / 'domain.pddl'}:{DATA / 'gripper' / 'problem.pddl'}"
    result = CliRunner().invoke(app, ["run", "--env", env, "-n", "1", "--json"])
    assert result.exit_code == 0, result.output
    assert f"{env}: no --experiences given; collecting a seed set of 5 episodes" in result.stderr
    summary = json.loads(result.stdout)["summary"]
    assert summary["episodes"] == 1 and summary["rules_before"] > 0


def test_plan_from_a_pddl_problem_reaches_its_goal_in_the_simulator(tmp_path):
    from nesyc_cli.cli import app

    task = _pddl_task("snacks")
    rules = tmp_path / "snacks.lp"
    rules.write_text(domain_rules(task.domain, task.agent_actions, {}))
    result = CliRunner().invoke(
        app, ["plan", "--rules", str(rules), "--problem", str(DATA / "snacks" / "problem.pddl")]
    )
    assert result.exit_code == 0, result.output
    state = task.init
    for line in result.stdout.splitlines():
        ga = task.actions[json.loads(line)["action"]]
        assert task.applicable(ga, state)
        state = task.apply(ga, state)
    assert task.goal_met(state)


def test_plan_problem_needs_a_domain(tmp_path):
    from nesyc_cli.cli import app

    problem = tmp_path / "problem.pddl"
    problem.write_text((DATA / "snacks" / "problem.pddl").read_text())
    rules = tmp_path / "r.lp"
    rules.write_text("")
    result = CliRunner().invoke(app, ["plan", "--rules", str(rules), "--problem", str(problem)])
    assert result.exit_code != 0
    assert f"no {tmp_path / 'domain.pddl'} beside the problem; give its domain with --domain D.pddl" in (
        result.stderr
    )


def test_an_action_without_a_precondition_loads(tmp_path):
    path = _domain(tmp_path, "", ":parameters (?x - a) :effect (p ?x)")
    assert load_domain(path).schemas["act"].pre == ()


def test_variables_named_like_the_encodings_own_are_renamed(tmp_path):
    path = _domain(
        tmp_path, "", ":parameters (?t ?nesyc_e ?nesyc_a0) :precondition (p ?t) :effect (q ?nesyc_e)"
    )
    rules = domain_rules(load_domain(path), ["act"], {})
    assert "holds(q(VNESYC_E),T+1) :- action(act(T2,VNESYC_E,VNESYC_A0),T)." in rules.splitlines()
