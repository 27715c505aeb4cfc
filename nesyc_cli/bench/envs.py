"""Environment speed: steps per second of a random walk, observation text included."""

from __future__ import annotations

import time

import numpy as np


def env_steps_per_second(
    name: str, steps: int = 2000, seed: int = 0, setting: str = "static", replan: bool = False
) -> float:
    """Steps per second of env.step on a seeded walk (half reference plan, half random actions).

    Only env.step and env.reset are timed; choosing the next command is not.
    """
    from nesyc_cli.envs import make_env

    env = make_env(name, setting, seed=seed, replan=replan)
    inner = env.unwrapped
    rng = np.random.default_rng(seed)
    _, info = env.reset(seed=seed)
    episode, elapsed = 0, 0.0
    for _ in range(steps):
        applicable = inner.task.applicable_actions(inner.state)
        if info["reference_plan"] and rng.random() < 0.5:
            command = info["reference_plan"][0]
        elif applicable:
            command = inner.world.command(applicable[int(rng.integers(len(applicable)))].atom)
        else:
            command = "look around"
        start = time.perf_counter()
        _, _, terminated, truncated, info = env.step(command)
        if terminated or truncated:
            episode += 1
            _, info = env.reset(seed=seed + episode)
        elapsed += time.perf_counter() - start
    return steps / elapsed if elapsed else float("inf")
