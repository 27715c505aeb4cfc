"""Rule shifts (issue 12): mid-episode in high, accepted only where they bite, and solvable; low events on the plan."""

from __future__ import annotations

import pytest

from nesyc_cli.envs import make_env, reference_planner
from nesyc_cli.envs.generators import parse_literal
from nesyc_cli.envs.pddl_engine import Task
from nesyc_cli.envs.text import load_world

TEXT_ENVS = ["household", "virtualhome", "crafting"]
SEEDS = range(20)


def _shifts(info: dict) -> list[dict]:
    return [p for p in info["perturbations"] if p["kind"] == "precondition_shift"]


def _follow(env, seed: int, on_step=None):
    """Run one episode by the env's reference plan; yields nothing, returns the last info and reward."""
    _, info = env.reset(seed=seed)
    reward = 0.0
    for _ in range(env.unwrapped.max_steps):
        before = info
        plan = info["reference_plan"]
        _, reward, done, trunc, info = env.step(plan[0] if plan else "wait")
        if on_step is not None:
            on_step(before, info)
        if done or trunc:
            break
    return info, reward


def _fixed_rules_task(env) -> Task:
    """The episode's task under the env's unshifted rules, grounded independently of the env."""
    world = env.unwrapped.world
    return Task(
        world.domain, env.unwrapped.task.problem, world.agent_actions, world.config.get("type_statics")
    )


def _assert_the_fixed_rule_plan_fails(env, facts, goal, true_state=None) -> None:
    """The plan the unshifted rules make from these facts is invalid under the true rules (or they find none)."""
    fixed, true = _fixed_rules_task(env), env.unwrapped.task
    steps = reference_planner.plan(fixed, fixed.state_of(facts), fixed.state_of(goal))
    if steps is None:
        return
    mapped = [true.actions.get(ga.atom) for ga in steps]
    state = true.state_of(facts) if true_state is None else true_state
    assert None in mapped or not reference_planner.valid(
        true, state, mapped, true.state_of(goal), frozenset()
    ), goal


@pytest.mark.parametrize("name", TEXT_ENVS)
def test_high_bite_rate_is_at_least_0_8_and_every_shifted_task_stays_solvable(name):
    env = make_env(name, "high")
    bitten, solved = 0, 0
    for seed in SEEDS:
        info, reward = _follow(env, seed)
        assert info["bitten"] == bool(_shifts(info))
        assert 1 <= len(_shifts(info)) <= 3 or not info["bitten"]
        bitten += info["bitten"]
        solved += reward == 1.0
    assert bitten / len(SEEDS) >= 0.8
    assert solved == len(SEEDS)  # the reference planner under the shifted rules reaches every goal


@pytest.mark.parametrize("name", TEXT_ENVS)
def test_a_shift_breaks_the_fixed_rule_plan_and_changes_the_true_rules_at_its_step(name):
    env = make_env(name, "high")
    checked = 0
    for seed in SEEDS:

        def check(before: dict, after: dict) -> None:
            nonlocal checked
            new = [p for p in _shifts(after) if p not in _shifts(before)]
            if not new:
                return
            (shift,) = new
            assert shift["step"] == after["step"]
            schemas = env.unwrapped.task.domain.schemas
            for action, literals in shift["detail"]["preconditions"].items():
                assert all(parse_literal(text) in schemas[action].pre for text in literals)
            # a goal change in the same step comes before the shift
            _assert_the_fixed_rule_plan_fails(env, after["facts"], after["goal"], env.unwrapped.state)
            checked += 1

        _follow(env, seed, check)
    assert checked >= 5  # enough shifts came after the first observation


@pytest.mark.parametrize("name", TEXT_ENVS)
def test_a_goal_change_under_shifts_in_force_gives_a_task_they_still_break(name):
    # a new goal the shifts leave alone would undo their bite: the fixed rules would plan right again
    env = make_env(name, "high")
    checked = 0
    for seed in SEEDS:

        def check(before: dict, after: dict) -> None:
            nonlocal checked
            changes = [p for p in after["perturbations"] if p["kind"] == "goal_change"]
            if not changes or changes[-1]["step"] != after["step"] or not _shifts(before):
                return
            if _shifts(after) != _shifts(before):
                return  # a shift in the same step, after the goal change, changed the facts again
            _assert_the_fixed_rule_plan_fails(env, after["facts"], after["goal"])
            checked += 1

        _follow(env, seed, check)
    assert checked >= 2


def test_a_mid_episode_shift_is_reported_in_the_observation():
    env = make_env("household", "high")
    for seed in SEEDS:
        _, info = env.reset(seed=seed)
        for _ in range(30):
            plan = info["reference_plan"]
            obs, _, done, trunc, info = env.step(plan[0] if plan else "wait")
            new = [p for p in _shifts(info) if p["step"] == info["step"] and p["detail"]["changed"]["add"]]
            if new and "locked" in new[0]["detail"]["changed"]["add"][0]:
                assert "locked" in obs
                return
            if done or trunc:
                break
    pytest.fail("no seed locked a receptacle mid-episode")


@pytest.mark.parametrize("name", TEXT_ENVS)
def test_low_events_touch_the_plan_when_they_can(name):
    env = make_env(name, "low")
    touched = 0
    for seed in SEEDS:
        _, info = env.reset(seed=seed)
        for _ in range(env.unwrapped.max_steps):
            task, state = env.unwrapped.task, env.unwrapped.state
            plan = info["reference_plan"]
            command = plan[0] if plan else "wait"
            needed = {c for atom in info["reference_plan_atoms"] + info["goal"] for c in _args(atom)}
            ga = task.actions.get(info["reference_plan_atoms"][0]) if plan else None
            after = task.apply(ga, state) if ga is not None and task.applicable(ga, state) else state
            could = any(needed & set(ev.args) for ev in task.applicable_events(after))
            _, _, done, trunc, info = env.step(command)
            events = [
                p for p in info["perturbations"] if p["kind"] == "exogenous" and p["step"] == info["step"]
            ]
            for event in events:
                assert bool(needed & set(_args(event["detail"]))) == could
                touched += could
            if done or trunc:
                break
    assert touched > 0


def _args(atom: str) -> list[str]:
    inside = atom.partition("(")[2].rstrip(")")
    return [a for a in inside.split(",") if a]


def test_static_worlds_draw_no_shift():
    for name in TEXT_ENVS:
        assert "shifts" not in load_world(name).config["settings"]["static"]
        env = make_env(name, "static")
        info, _ = _follow(env, 0)
        assert not _shifts(info) and not info["bitten"]


@pytest.mark.parametrize("seed", [12, 15, 44, 50, 70])
def test_no_goal_is_met_only_by_unmaking_what_the_instruction_names(seed):
    # craft_in_place: logs cannot be picked up, but planks are crafted from a log on the ground, which
    # then is no log. A goal "take the log" (a goal change, or the first goal) is then refused with the
    # shift: these seeds drew it before, and were met by crafting the log into planks, then taking it
    env = make_env("crafting", "high")
    _, first = env.reset(seed=seed)
    logs = {f[len("islog(") : -1] for f in first["facts"] if f.startswith("islog(")}
    info, reward = _follow(env, seed)
    assert reward == 1.0
    taken = {g[g.index("(") + 1 : -1].split(",")[0] for g in info["goal"]} & logs
    assert all(f"islog({log})" in info["facts"] for log in taken)
