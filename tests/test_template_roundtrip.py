"""The template parser rebuilds the true state from every observation, and every instruction's goal.

One env per domain and setting is reused over many seeds with short random walks, to stay fast.
"""

from __future__ import annotations

import numpy as np
import pytest

from nesyc_cli.envs import make_env
from nesyc_cli.envs.generators import kind
from nesyc_cli.parsers import parse_instruction
from nesyc_cli.templates import fill_slots, to_display

EPISODES = 102  # per domain, split over the three settings
STEPS = 8


def _command(env, info, rng) -> str:
    """The next command of a walk: the reference plan, random admissible actions, and failures."""
    inner = env.unwrapped
    roll = rng.random()
    if roll < 0.2:
        return "do a little dance"
    if roll < 0.5 and info["reference_plan"]:
        return info["reference_plan"][0]
    actions = inner.task.applicable_actions(inner.state)
    return inner.world.command(actions[int(rng.integers(len(actions)))].atom) if actions else "wait"


@pytest.mark.parametrize("name", ["household", "virtualhome", "crafting"])
def test_observations_and_instructions_round_trip(name):
    rng = np.random.default_rng(0)
    checked = 0
    for setting in ("static", "low", "high"):
        env = make_env(name, setting, replan=False)
        templates = env.unwrapped.world.templates
        for seed in range(EPISODES // 3):
            obs, info = env.reset(seed=seed)
            parsed = templates.apply(obs, set(), set())
            assert not parsed.unmatched, parsed.unmatched
            assert parsed.state == set(info["facts"]) and parsed.statics == set(info["statics"]), seed
            state = parsed.state
            _check_instruction(name, info)
            for _ in range(STEPS):
                command = _command(env, info, rng)
                obs, _, done, trunc, info = env.step(command)
                parsed = templates.apply(obs, state, info["statics"])
                assert not parsed.unmatched, (obs, parsed.unmatched)
                assert parsed.state == set(info["facts"]), (seed, command, obs)
                assert parsed.failed == (not info["success"])
                state = parsed.state
                if any(
                    p["kind"] == "goal_change" and p["step"] == info["step"] for p in info["perturbations"]
                ):
                    _check_instruction(name, info)
                if done or trunc:
                    break
            checked += 1
    assert checked >= 100


def _check_instruction(env, info):
    known = info["facts"] + info["statics"]
    assert parse_instruction(info["instruction"], env, known) == sorted(info["goal"]), info["instruction"]


@pytest.mark.parametrize("name", ["household", "virtualhome", "crafting"])
def test_every_paraphrase_parses_back_to_its_goal(name):
    env = make_env(name, replan=False)
    inner = env.unwrapped
    tasks = inner.world.config["tasks"]
    templates = inner.world.templates
    covered = set()
    for seed in range(40):
        _, info = env.reset(seed=seed)
        scene = inner.scene
        known = info["facts"] + info["statics"]
        kinds = [kind(c) for c in scene.objects]
        from nesyc_cli.envs.generators import sample_task

        spec = sample_task(
            inner.world.config,
            scene,
            lambda c, s=scene: inner.world.types_of(s.objects[c]),
            np.random.default_rng(seed),
            set(known),
        )
        goal_patterns = sorted(tasks[spec.task_type]["goal"])
        for template in templates.instructions:
            if sorted(template.goal) != goal_patterns:
                continue
            for bare in (True, False):
                names = {
                    s: to_display(kind(c) if bare and kinds.count(kind(c)) == 1 else c)
                    for s, c in spec.binding.items()
                }
                text = fill_slots(template.pattern, names)
                assert templates.parse_instruction(text, known) == sorted(spec.goal), text
            covered.add(template.pattern)
    assert len(covered) >= len(templates.instructions) * 0.8


@pytest.mark.parametrize("name", ["household", "virtualhome", "crafting"])
def test_every_action_renders_to_a_command_that_parses_back(name):
    env = make_env(name, replan=False)
    for seed in range(3):
        env.reset(seed=seed)
        inner = env.unwrapped
        for ga in inner.task.action_list:
            command = inner.world.templates.render_action(ga.atom)
            assert command is not None, ga.atom
            assert inner.world.templates.parse_action(command) == ga.atom, command
