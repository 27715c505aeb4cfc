"""The text environments: Gymnasium API, info contract, settings, ground truth, speed."""

from __future__ import annotations

import random
import subprocess
import sys
from pathlib import Path

import gymnasium as gym
import pytest
from gymnasium.utils.env_checker import check_env

from nesyc_cli import asp
from nesyc_cli.agent.metrics import goal_conditions, step_match
from nesyc_cli.cli import app
from nesyc_cli.envs import ENTRY_POINTS, ENV_IDS, env_id_and_kwargs, load_templates, make_env
from nesyc_cli.envs.ground_truth import expert_rules
from nesyc_cli.errors import EnvError

TEXT_ENVS = ("household", "virtualhome", "crafting")
DATA = Path(__file__).parent / "data"
BLOCKS = f"pddl:{DATA}/blocksworld/domain.pddl:{DATA}/blocksworld/problem.pddl"
GRIPPER = f"pddl:{DATA}/gripper/domain.pddl:{DATA}/gripper/problem.pddl"
INFO_KEYS = {
    "facts",
    "statics",
    "goal",
    "instruction",
    "success",
    "action_atom",
    "reference_plan",
    "reference_plan_atoms",
    "perturbations",
    "goal_conditions_met",
    "seed",
}


@pytest.mark.parametrize("name", [*TEXT_ENVS, BLOCKS])
@pytest.mark.parametrize("setting", ["static", "high"])
def test_check_env(name, setting):
    env_id, kwargs = env_id_and_kwargs(name)
    check_env(gym.make(env_id, setting=setting, seed=1, **kwargs).unwrapped, skip_render_check=True)


def test_every_registered_id_is_checked():
    """test_check_env makes each text id; tests/test_tabletop.py::test_check_env checks the tabletop."""
    registered = {env_id for env_id in gym.registry if env_id.startswith("nesyc/")}
    checked = {env_id_and_kwargs(name)[0] for name in [*TEXT_ENVS, BLOCKS]} | {ENV_IDS["tabletop"]}
    assert registered == checked == set(ENTRY_POINTS)


def test_importing_envs_registers_the_ids_and_loads_no_env_module():
    script = (
        "import sys, gymnasium as gym, nesyc_cli.envs\n"
        "heavy = sorted(m for m in sys.modules if m.startswith(('nesyc_cli.envs.', 'pybullet', 'pddl')))\n"
        "print(heavy)\n"
        "obs, info = gym.make('nesyc/Household-v0').reset(seed=0)\n"
        "print(info['instruction'] in obs)\n"
    )
    result = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, check=True)
    assert result.stdout == "[]\nTrue\n"


def test_templates_of_every_kind_of_env_name():
    assert (
        load_templates("household").parse_action("take mug 1 from countertop 1")
        == "pick_up(mug_1,countertop_1)"
    )
    assert load_templates("tabletop") is make_env("tabletop").unwrapped.templates
    blocks = load_templates(BLOCKS)
    assert blocks.parse_action("stack(a,b)") == "stack(a,b)"
    assert blocks.parse_instruction("Make these true: on(a, b), on(b, c), on(d, e).", []) == [
        "on(a,b)",
        "on(b,c)",
        "on(d,e)",
    ]
    with pytest.raises(EnvError) as unknown:
        load_templates("kitchen")
    assert str(unknown.value) == (
        "unknown env 'kitchen': choose one of household, virtualhome, crafting, tabletop, "
        "pddl:DOMAIN.pddl:PROBLEM.pddl or a templates.yaml path"
    )
    with pytest.raises(EnvError, match="^bad env 'pddl:x.pddl': use pddl:DOMAIN.pddl:PROBLEM.pddl$"):
        load_templates("pddl:x.pddl")


def test_plan_with_a_pddl_env_reads_its_instruction_and_solves_it(runner, tmp_path):
    rules, experience = tmp_path / "bw.lp", tmp_path / "bw.jsonl"
    assert runner.invoke(app, ["export-rules", "--env", BLOCKS, "-o", str(rules)]).exit_code == 0
    assert (
        runner.invoke(app, ["collect", "--env", BLOCKS, "--episodes", "1", "-o", str(experience)]).exit_code
        == 0
    )
    env = make_env(BLOCKS)
    _, info = env.reset()
    args = ["plan", "--env", BLOCKS, "--rules", str(rules), "--state", str(experience), "--text"]
    result = runner.invoke(app, [*args, "--goal", info["instruction"]])
    assert result.exit_code == 0, result.stderr
    commands = result.stdout.splitlines()
    assert len(commands) == len(info["reference_plan"])
    for command in commands:
        _, reward, terminated, _, info = env.step(command)
        assert info["success"], command
    assert terminated and reward == 1.0


@pytest.mark.parametrize("name", [*TEXT_ENVS, BLOCKS, GRIPPER])
def test_reference_plan_solves_the_task(name):
    env = make_env(name, seed=2)
    obs, info = env.reset()
    assert INFO_KEYS <= set(info) and info["success"] is True and info["action_atom"] is None
    assert info["seed"] == 2 and obs.endswith(info["instruction"])
    assert len(info["reference_plan"]) == len(info["reference_plan_atoms"]) > 0
    reward = 0.0
    for command in info["reference_plan"]:
        obs, reward, terminated, truncated, info = env.step(command)
        assert info["success"], (command, obs)
    assert reward == 1.0 and terminated and not truncated
    assert goal_conditions(info["goal"], info["facts"]) == (len(info["goal"]), len(info["goal"]))


@pytest.mark.parametrize("name", TEXT_ENVS)
def test_same_seed_same_episode_and_different_seeds_differ(name):
    def run(seed):
        env = make_env(name, "high", seed=seed)
        out = [env.reset()]
        for _ in range(12):
            out.append(env.step(out[-1][-1]["reference_plan"][0] if out[-1][-1]["reference_plan"] else "x"))
        return repr(out)

    assert run(5) == run(5)
    assert run(5) != run(6)


@pytest.mark.parametrize(
    "command",
    ["", "fly to the moon", "take", "go to nowhere 9", "put (( in/on ))", "\x00\n\t", "open countertop 1"],
)
def test_unknown_or_inadmissible_commands_do_nothing(command):
    env = make_env("household", seed=0)
    _, before = env.reset()
    obs, reward, terminated, _, info = env.step(command)
    assert obs.startswith("Nothing happens.") and info["success"] is False and not terminated
    assert info["facts"] == before["facts"] and reward == 0.0


def test_low_setting_reports_exogenous_events():
    env = make_env("household", "low", seed=0, replan=False)
    seen = 0
    for seed in range(6):
        _, info = env.reset(seed=seed)
        for _ in range(25):
            _, _, done, trunc, info = env.step("inspect nothing")
            if done or trunc:
                break
        events = [p for p in info["perturbations"] if p["kind"] == "exogenous"]
        assert all(set(p) == {"kind", "step", "detail"} for p in events)
        seen += len(events)
    assert seen > 0


def test_high_setting_shifts_preconditions_and_changes_goals():
    env = make_env("household", "high", seed=0)
    shifts, changes = set(), 0
    for seed in range(12):
        _, info = env.reset(seed=seed)
        for _ in range(12):
            plan = info["reference_plan"]
            obs, _, done, trunc, info = env.step(plan[0] if plan else "wait")
            if any(p["kind"] == "goal_change" and p["step"] == info["step"] for p in info["perturbations"]):
                assert "Your new task is to: " + info["instruction"] in obs
                changes += 1
            if done or trunc:
                break
        shift = [p for p in info["perturbations"] if p["kind"] == "precondition_shift"]
        assert len(shift) <= 3 and all(p["step"] <= info["step"] for p in shift)
        shifts.update(p["detail"]["shift"] for p in shift)
    assert len(shifts) >= 2 and changes >= 1


def test_locked_shift_blocks_open_until_unlocked():
    for seed in range(30):
        env = make_env("household", "high", seed=seed)
        _, info = env.reset()
        at_reset = [p["detail"]["shift"] for p in info["perturbations"] if p["kind"] == "precondition_shift"]
        if "locked_receptacles" in at_reset and "unlock" in " ".join(info["reference_plan"]):
            break
    else:
        pytest.fail("no episode with a locked receptacle on the plan")
    plan = info["reference_plan"]
    i = next(k for k, c in enumerate(plan) if c.startswith("unlock"))
    for command in plan[:i]:
        env.step(command)
    target = plan[i].removeprefix("unlock ")
    assert env.step(f"open {target}")[-1]["success"] is False
    assert env.step(plan[i])[-1]["success"] is True
    assert env.step(f"open {target}")[-1]["success"] is True


def test_make_env_errors():
    with pytest.raises(EnvError, match=r"^no episode yet: call reset\(\) first$"):
        make_env("household").unwrapped.step("look")
    with pytest.raises(EnvError, match="unknown setting"):
        make_env("household", "medium")
    with pytest.raises(EnvError, match="no such PDDL file"):
        make_env("pddl:nope.pddl:nope.pddl")
    with pytest.raises(EnvError) as unknown:
        make_env("kitchen")
    assert str(unknown.value) == (
        "unknown env 'kitchen': choose one of household, virtualhome, crafting, tabletop "
        "or pddl:DOMAIN.pddl:PROBLEM.pddl"
    )


# ---------------------------------------------------------------- ground truth


@pytest.mark.parametrize("name", [*TEXT_ENVS, GRIPPER])
def test_expert_rules_are_valid_sorted_and_deterministic(name):
    text = expert_rules(name, "static", 0)
    program = asp.load_rules(text)
    kinds = [r.kind for r in program.rules]
    assert {"precondition", "add", "delete"} <= set(kinds)
    keys = [(r.action, asp.KIND_ORDER[r.kind], r.text) for r in program.rules]
    assert keys == sorted(keys)
    assert text == expert_rules(name, "static", 0)


def test_high_setting_exports_the_shifted_variant():
    for seed in range(20):
        text = expert_rules("household", "high", seed)
        if "locked_receptacles" in text:
            assert ":- action(open(R),T), holds(is_locked(R),T)." in text
            assert ":- action(open(R),T), holds(is_locked(R),T)." not in expert_rules(
                "household", "static", seed
            )
            return
    pytest.fail("no seed drew the locked_receptacles shift")


@pytest.mark.parametrize("name", TEXT_ENVS)
def test_expert_rules_agree_with_the_simulator(name):
    env = make_env(name, seed=3, replan=False).unwrapped
    env.reset(seed=3)
    rules = expert_rules(name, "static", 3)
    rng = random.Random(0)
    task = env.task
    for _ in range(25):
        ga = rng.choice(task.action_list)
        state = env.state
        admitted, adds, deletes = asp.evaluate_one(rules, task.facts(state), ga.atom, sorted(task.statics))
        assert admitted == task.applicable(ga, state), ga.atom
        if admitted:
            after = set(task.facts(task.apply(ga, state)))
            before = set(task.facts(state))
            assert (before - deletes) | adds == after, ga.atom
        step = rng.choice(task.applicable_actions(state))
        env.step(env.world.command(step.atom))


# ---------------------------------------------------------------- metrics


def test_metrics():
    assert goal_conditions(["a", "b", "b"], ["b", "c"]) == (1, 2)
    assert goal_conditions([], ["x"]) == (0, 0)
    assert step_match(["x", "y", "q"], ["x", "y", "z", "w"]) == 0.5
    # search steps off the reference are passed over; one on it counts; any other deviation ends it
    assert step_match(["s", "x", "s2", "y", "q", "z"], ["x", "y", "z", "w"], {0, 2}) == 0.5
    assert step_match(["s", "x", "y", "z", "w"], ["x", "y", "z", "w"], {0, 1}) == 1.0
    assert step_match(["s", "x"], ["x", "y"], set()) == 0.0
