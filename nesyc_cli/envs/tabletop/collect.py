"""Experience episodes from the tabletop: the reference plan, with probing grasps before it.

Regenerate the shipped seed set (byte-identical) with:

    .venv/bin/python -c "from nesyc_cli.envs.tabletop.collect import write_seed_set; write_seed_set()"
"""

from __future__ import annotations

import numpy as np

from nesyc_cli.data import data_path
from nesyc_cli.envs.tabletop.env import TabletopEnv
from nesyc_cli.envs.tabletop.tasks import TASKS, reference_plan
from nesyc_cli.formats.records import Episode, Step, dumps_jsonl, write_output

# Commands tried before the reference plan in the seed set: wrong grips, a box too wide for the
# gripper, a heavy block under a light grip, a fragile cup under the power grip, a placement
# without holding, covered Hanoi pieces and moves against the game's rule. What happens to each is up
# to the simulation and the referee.
SEED_PROBES = [
    (
        "pick_place",
        [
            "grasp(wood_block_1,focus)",
            "grasp(cardboard_box_1,power)",
            "grasp(wood_block_1,power)",
            "place(wood_block_1,table)",
        ],
    ),
    ("clean_up", ["grasp(paper_cup_1,power)", "place(paper_cup_2,trash_bin)", "grasp(paper_cup_2,balance)"]),
    (
        "stack",
        [
            "grasp(wood_block_1,standard)",
            "grasp(wood_block_1,balance)",
            "move_to(goal_tray)",
            "open_gripper",
            "grasp(red_cube_1,precision)",
            "back_to_default_pose",
            "place(red_cube_1,table)",
        ],
    ),
    (
        "hanoi",
        [
            "grasp(tile_3,standard)",
            "grasp(tile_2,power)",
            "grasp(tile_1,power)",
            "place(tile_1,table)",
            "place(tile_1,goal_tray)",
            "place(tile_1,peg_3)",
            "grasp(tile_2,standard)",
            "place(tile_2,tile_1)",
            "place(tile_2,peg_2)",
            "rotate(left,90)",
            "grasp(red_cube_1,focus)",
            "place(red_cube_1,goal_tray)",
            "rotate(right,90)",
        ],
    ),
    (
        "pick_place",
        [
            "grasp(paper_cup_1,balance)",
            "grasp(cardboard_box_1,standard)",
            "grasp(blue_cube_1,power)",
            "place(blue_cube_1,table)",
            "grasp(wood_block_1,precision)",
        ],
    ),
]
SEED_SET = "tabletop_complete.jsonl"
SEED_EPISODES = 16


def collect_episodes(
    setting: str = "static",
    episodes: int = 5,
    seed: int = 0,
    probes: list[tuple[str, list[str]]] | None = None,
) -> list[Episode]:
    """Run `episodes` episodes (tasks in turn, seeds seed, seed+1, ...). Each runs its probing commands
    (from `probes` while they last, then random wrong grips before each expert grasp) and then the
    reference plan."""
    rng = np.random.default_rng(seed)
    env = TabletopEnv(setting=setting)
    out = []
    try:
        for i in range(episodes):
            task, probe = probes[i] if probes and i < len(probes) else (TASKS[i % len(TASKS)], None)
            out.append(_episode(env, setting, task, seed + i, probe, rng, i))
    finally:
        env.close()
    return out


def _episode(env: TabletopEnv, setting: str, task: str, seed: int, probe, rng, index: int) -> Episode:
    obs, info = env.reset(seed=seed, options={"task": task})
    record = _Recorder(env, obs, info)
    for command in probe or []:
        record.run(command)
    for _ in range(2):  # a second plan after a goal change or a perturbation
        for command in reference_plan(env.catalog, env.facts, env.goal, env.pegs):
            if probe is None:
                for trial in _trials(env, command, rng):
                    if _holding(env) and trial.startswith("grasp(") or _spoilt(env, command):
                        break
                    record.run(trial)
                if _holding(env) and command.startswith("grasp("):
                    continue
            record.run(command)
    return Episode(
        episode=f"tabletop/{setting}/{index:04d}",
        instruction=record.info["instruction"],
        initial_observation=record.first,
        trajectory=record.steps,
        env="tabletop",
        setting=setting,
        goal=list(record.info["goal"]),
    )


class _Recorder:
    """Steps the env and keeps each transition, until the episode ends."""

    def __init__(self, env: TabletopEnv, obs: str, info: dict):
        self.env, self.obs, self.info, self.first = env, obs, info, obs
        self.steps: list[Step] = []
        self.over = False

    def run(self, command: str) -> None:
        if self.over:
            return
        state = self.info["facts"]
        obs, _, terminated, truncated, self.info = self.env.step(command)
        self.steps.append(
            Step(
                observation=self.obs,
                action=command,
                affordance=bool(self.info["success"]),
                next_observation=obs,
                state=state,
                action_atom=self.info["action_atom"] or command,
                next_state=self.info.get("action_facts", self.info["facts"]),
                statics=self.info["statics"],
            )
        )
        self.obs, self.over = obs, terminated or truncated


def _trials(env: TabletopEnv, command: str, rng) -> list[str]:
    """What the explorer tries before an expert step: other grips one at a time before a grasp (until
    one holds), and before a Hanoi piece is placed, a move the game forbids."""
    name, args = command.split("(")[0], command[:-1].split("(")[-1].split(",")
    if name == "grasp":
        others = [g for g in env.catalog.grips if g != args[1]]
        picked = rng.permutation(others)[: int(rng.integers(1, 4))]
        return [f"grasp({args[0]},{g})" for g in picked]
    if name == "place" and env.catalog.spec(args[0]).piece and rng.random() < 0.6:
        smaller = [
            p for p in env.names if f"smaller({p},{args[0]})" in env.statics and f"clear({p})" in env.facts
        ]
        wrong = [*smaller, "table"]
        return [f"place({args[0]},{wrong[int(rng.integers(len(wrong)))]})"]
    return []


def _spoilt(env: TabletopEnv, command: str) -> bool:
    """A trial broke or toppled the object: more trials would only repeat the damage."""
    obj = command[:-1].split("(")[-1].split(",")[0]
    return f"broken({obj})" in env.facts or f"tilted({obj})" in env.facts


def _holding(env: TabletopEnv) -> bool:
    return any(f.startswith("holding(") for f in env.facts)


def write_seed_set(path: str | None = None) -> str:
    """Write experiences/tabletop_complete.jsonl (SEED_EPISODES static episodes from seed 0: the scripted
    probes, then episodes that try other grips one at a time and moves the game forbids, so that a
    grasp's outcome is not confounded with where the arm starts); returns the path written."""
    target = path or str(data_path("experiences", SEED_SET))
    episodes = collect_episodes("static", SEED_EPISODES, 0, SEED_PROBES)
    write_output(target, dumps_jsonl(e.to_json() for e in episodes))
    return target
