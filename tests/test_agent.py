"""The continual agent (Algorithm 2) against the simulator."""

import json

import pytest

from nesyc_cli import asp
from nesyc_cli.agent import agent, runner
from nesyc_cli.cli import app
from nesyc_cli.envs import load_templates, make_env
from nesyc_cli.envs.ground_truth import expert_rules
from nesyc_cli.planning import planner


@pytest.mark.parametrize("env_name", ["household", "virtualhome", "crafting"])
def test_plans_from_expert_rules_execute_and_reach_the_goal(env_name):
    templates = load_templates(env_name)
    env = make_env(env_name, "static")
    for seed in range(3):
        observation, info = env.reset(seed=seed)
        rules = asp.load_rules(expert_rules(env_name, "static", seed))
        parsed = templates.apply(observation, set(), set())
        goal = templates.parse_instruction(info["instruction"], parsed.state | parsed.statics)
        result = planner.plan(rules, parsed.state, parsed.statics, goal, max_horizon=30, timeout=30)
        assert result.found, result.reason
        assert len(result.actions) <= len(info["reference_plan_atoms"])  # shortest
        for action in result.actions:
            observation, _, terminated, _, info = env.step(templates.render_action(action))
            assert info["success"], action
        assert terminated and set(info["goal"]) <= set(info["facts"])
    env.close()


def _run(env, setting, method="nesyc", episodes=1, rules=None, env_kwargs=None, seed=0):
    config = runner.RunConfig(
        env,
        setting,
        episodes,
        seed,
        rules=rules,
        agent=agent.AgentConfig(method=method),
        env_kwargs=env_kwargs or {},
    )
    return runner.run(config)


LOCKED = {"shifts": ["locked_receptacles"]}
LOCKED_SEED = 10  # its first episode locks the drawer the task puts things in, at reset


def _first_episode(method, rules=None):
    report = _run("household", "high", method, rules=rules, env_kwargs=LOCKED, seed=LOCKED_SEED)
    return report.episodes[0], report.final_rules


def test_agent_learns_an_injected_precondition_that_the_baseline_misses():
    env = make_env("household", "high", **LOCKED)
    _, info = env.reset(seed=runner.episode_seed(LOCKED_SEED, 0))
    shift = [p for p in info["perturbations"] if p["kind"] == "precondition_shift"]
    assert shift and "locked" in json.dumps(shift)
    ours, rules = _first_episode("nesyc")
    assert ours.success and ours.refinements >= 1
    learned = [r.text for r in rules.of_kind(asp.PRECONDITION) if "locked(" in r.text]
    assert learned, "the new constraint over locked/1 is not in the rules"
    assert any(r.action == "unlock" for r in rules.of_kind(asp.DELETE))  # and what unlock does
    baseline, _ = _first_episode("clmasp")
    assert not baseline.success


def test_a_precondition_that_no_longer_holds_is_dropped(tmp_path):
    wrong = ":- action(go_to(R),T), holds(hand_empty,T).  "
    rules = tmp_path / "rules.lp"
    rules.write_text(expert_rules("household", "static", 0) + "% hi=0.10 rejects=1\n" + wrong.strip() + "\n")
    report = _run("household", "static", rules=str(rules))
    assert wrong.strip() not in report.final_rules.text
    assert report.episodes[0].success


def test_run_is_deterministic_under_a_seed(runner, tmp_path):
    outputs = []
    for name in ("a", "b"):
        log = tmp_path / f"{name}.jsonl"
        result = runner.invoke(
            app,
            [
                "run",
                "--env",
                "crafting",
                "--setting",
                "high",
                "-n",
                "2",
                "--seed",
                "3",
                "--json",
                "-o",
                str(log),
            ],
        )
        assert result.exit_code == 0, result.stderr
        summary = json.loads(result.stdout)
        for episode in summary["episodes"]:
            episode.pop("seconds")
        outputs.append((json.dumps(summary), log.read_bytes()))
    assert outputs[0] == outputs[1]
    assert json.loads(outputs[0][0])["summary"]["seeds"] == [3]


def test_tabletop_high_learns_a_grip_rule_after_a_failed_grasp():
    """Whether a grasp fails depends on the grip the learned rules pick for the episode's dynamics change,
    so the first of a few seeds whose episode has a failed grasp is the one examined."""
    examples = runner.seed_examples("tabletop")
    before = asp.load_rules(
        runner.starting_rules("tabletop", "nesyc", examples, None, 0, agent.AgentConfig())
    )
    for seed in range(4):
        report = _run("tabletop", "high", seed=seed)
        trajectory = report.episodes[0].log.trajectory
        if any(s.action_atom.startswith("grasp(") and not s.affordance for s in trajectory):
            break
    else:
        raise AssertionError("the high setting brings objects that need another grip: no grasp failed")
    new = {r.text for r in report.final_rules.of_kind(asp.PRECONDITION) if r.action == "grasp"} - {
        r.text for r in before.of_kind(asp.PRECONDITION)
    }
    assert new, "no new grasp constraint was learned"


def test_render_writes_a_contact_sheet_per_episode(runner, tmp_path):
    result = runner.invoke(
        app, ["run", "--env", "tabletop", "--setting", "high", "-n", "1", "--render", str(tmp_path)]
    )
    assert result.exit_code == 0, result.stderr
    sheets = list(tmp_path.glob("*/contact_sheet.png"))
    assert len(sheets) == 1 and sheets[0].read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert len(list(sheets[0].parent.glob("step_*.png"))) >= 2


def test_rules_out_is_the_rule_file_induce_writes(runner, tmp_path):
    from nesyc_cli.data import data_path

    seed_set = str(data_path("experiences", "crafting_complete.jsonl"))
    examples, induced = tmp_path / "examples.jsonl", tmp_path / "induced.lp"
    assert runner.invoke(app, ["parse", seed_set, "--parser", "facts", "-o", str(examples)]).exit_code == 0
    result = runner.invoke(app, ["induce", str(examples), "--lambda", "0.3", "-o", str(induced)])
    assert result.exit_code == 0, result.stderr
    run = ["run", "--env", "crafting", "-m", "norefine", "-n", "1"]
    new, old = tmp_path / "new.lp", tmp_path / "old.lp"
    assert (
        runner.invoke(app, [*run, "--rules-out", str(new), "-o", str(tmp_path / "new.jsonl")]).exit_code == 0
    )
    assert (
        runner.invoke(app, [*run, "--save-rules", str(old), "--log", str(tmp_path / "old.jsonl")]).exit_code
        == 0
    )
    assert new.read_bytes() == old.read_bytes() == induced.read_bytes()
    assert (tmp_path / "new.jsonl").read_bytes() == (tmp_path / "old.jsonl").read_bytes()
    assert "\n% ---- craftplank/3\n" in new.read_text()


def test_verbosity_levels_choose_what_the_run_says(runner):
    run = ["run", "--env", "crafting", "-m", "clmasp", "-n", "1"]
    quiet, verbose = runner.invoke(app, run), runner.invoke(app, [*run, "-v"])
    assert quiet.exit_code == verbose.exit_code == 0, quiet.stderr
    header = "crafting/static/clmasp/s0/0000: clmasp with "
    for result in (quiet, verbose):
        assert header in result.stderr and "\n  SUCCESS: GC 1.00" in result.stderr
    assert "  plan: " not in quiet.stderr and "   1. " not in quiet.stderr
    assert "  plan: " in verbose.stderr and "   1. " in verbose.stderr


def test_run_refuses_two_writers_on_stdout(runner):
    result = runner.invoke(app, ["run", "--env", "crafting", "--json", "-o", "-"])
    assert result.exit_code == 2
    assert result.stderr == "nesyc: error: --json and -o - both write to stdout; give -o a file\n"


def test_run_log_on_stdout_is_readable_by_parse(runner, tmp_path):
    result = runner.invoke(app, ["run", "--env", "crafting", "-m", "clmasp", "-n", "2", "-o", "-"])
    assert result.exit_code == 0, result.stderr
    episodes = [json.loads(line) for line in result.stdout.splitlines()]
    assert [e["episode"] for e in episodes] == [f"crafting/static/clmasp/s0/000{i}" for i in (0, 1)]
    log = tmp_path / "run.jsonl"
    log.write_text(result.stdout)
    parsed = runner.invoke(app, ["parse", str(log), "--parser", "facts"])
    assert parsed.exit_code == 0, parsed.stderr
    assert len(parsed.stdout.splitlines()) == sum(len(e["trajectory"]) for e in episodes)
