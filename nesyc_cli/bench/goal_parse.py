"""Goal-parse accuracy: every phrasing of the paraphrase bank, filled with tasks of generated scenes, read back.

A phrasing counts as read when the goal parser returns exactly the task's goal atoms, knowing what the agent
knows (the facts and statics of the first observation). The held-out part is what low and high say; the
train part is reported beside it.
"""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np

from nesyc_cli.paraphrases import PARTS

SCENES = 20  # generated scenes per env; each gives one task per task type


def cases(env: str, scenes: int = SCENES, seed: int = 0) -> Iterator[tuple[str, str, list[str], list[str]]]:
    """(part, instruction, known atoms, goal) for each phrasing of the bank in each scene."""
    from nesyc_cli.envs import make_env
    from nesyc_cli.envs.generators import phrasing_text, sample_task
    from nesyc_cli.paraphrases import load_bank

    bank = load_bank(env)
    if bank is None:
        return
    inner = make_env(env, "static", replan=False).unwrapped
    config = inner.world.config
    for scene_seed in range(seed, seed + scenes):
        _, info = inner.reset(seed=scene_seed)
        scene = inner.scene
        known = info["facts"] + info["statics"]
        rng = np.random.default_rng(scene_seed)
        for task_type in config["tasks"]:
            only = {**config, "tasks": {task_type: config["tasks"][task_type]}}
            spec = sample_task(
                only, scene, lambda c, s=scene: inner.world.types_of(s.objects[c]), rng, set(known)
            )
            if spec is None:
                continue
            for part in PARTS:
                for phrasing in bank.part(task_type, part):
                    text = phrasing_text(phrasing, spec, sorted(scene.objects))
                    yield part, text, known, sorted(set(spec.goal))


def accuracy(env: str, scenes: int = SCENES, seed: int = 0, client=None) -> dict:
    """Per part of the bank: phrasings read, their count, the accuracy, and the first misreadings."""
    from nesyc_cli.parsers.goal_parser import goal_parser

    parser = goal_parser(env)
    out: dict = {part: {"correct": 0, "total": 0, "misread": []} for part in PARTS}
    for part, text, known, goal in cases(env, scenes, seed):
        row = out[part]
        parsed = parser.parse(text, known, client)
        row["total"] += 1
        if parsed == goal:
            row["correct"] += 1
        elif len(row["misread"]) < 5:
            row["misread"].append({"instruction": text, "goal": goal, "parsed": parsed})
    for row in out.values():
        row["accuracy"] = round(row["correct"] / row["total"], 4) if row["total"] else None
    return out
