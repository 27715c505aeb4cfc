"""Speed of the tabletop: simulation steps per second, seconds per skill, and a full pick-and-place.

Each time is given as wall and CPU seconds of this process: on a shared machine the wall time grows
with the load of others, the CPU time does not. The target for a pick-and-place is under 0.5 s of wall
time on an idle machine, which the CPU time stands in for.
"""

from __future__ import annotations

import statistics
import time

from nesyc_cli.envs.tabletop.env import TabletopEnv

PICK_AND_PLACE_TARGET_S = 0.5
PICK_AND_PLACE_SEEDS = 5


class _Clock:
    """Wall and CPU seconds since it was made."""

    def __init__(self):
        self.wall, self.cpu = time.perf_counter(), time.process_time()

    def read(self) -> tuple[float, float]:
        return time.perf_counter() - self.wall, time.process_time() - self.cpu


def bench(seed: int = 0, seeds: int = PICK_AND_PLACE_SEEDS) -> dict:
    env = TabletopEnv(setting="static", task="pick_place")
    try:
        env.reset(seed=seed)
        clock = _Clock()
        for _ in range(1000):
            env.live_sim.client.stepSimulation()
        wall, cpu = clock.read()
        skills = _skills(env, seed)
        runs = [_pick_and_place(env, s) for s in range(seed, seed + seeds)]
    finally:
        env.close()
    cpu_s = [r["cpu_s"] for r in runs]
    return {
        "sim_steps_per_s": round(1000 / wall),
        "sim_steps_per_cpu_s": round(1000 / max(cpu, 1e-9)),
        "seconds_per_skill": {k: round(v[0], 4) for k, v in skills.items()},
        "cpu_seconds_per_skill": {k: round(v[1], 4) for k, v in skills.items()},
        "pick_and_place_s": statistics.median(r["wall_s"] for r in runs),
        "pick_and_place_cpu_s": statistics.median(cpu_s),
        "pick_and_place_cpu_max_s": max(cpu_s),
        "pick_and_place_target_s": PICK_AND_PLACE_TARGET_S,
        "pick_and_place_under_target": sum(c < PICK_AND_PLACE_TARGET_S for c in cpu_s),
        "pick_and_place_runs": runs,
    }


def _skills(env: TabletopEnv, seed: int) -> dict[str, tuple[float, float]]:
    _, info = env.reset(seed=seed)
    obj = info["goal"][0][3:].split(",")[0]
    grip = env.catalog.spec(obj).grip
    timings = {}
    for skill, command in (
        ("grasp", f"grasp({obj},{grip})"),
        ("move_to", "move_to(goal_tray)"),
        ("place", f"place({obj},goal_tray)"),
        ("back_to_default_pose", "back_to_default_pose"),
    ):
        clock = _Clock()
        env.step(command)
        timings[skill] = clock.read()
    return timings


def _pick_and_place(env: TabletopEnv, seed: int) -> dict:
    """The reference plan of one pick-and-place episode (a grasp and a place), timed."""
    _, info = env.reset(seed=seed)
    steps0, done = env.live_sim.steps, False
    clock = _Clock()
    for command in info["reference_plan"]:
        _, _, done, _, info = env.step(command)
    wall, cpu = clock.read()
    return {
        "seed": seed,
        "object": info["goal"][0][3:].split(",")[0],
        "wall_s": round(wall, 4),
        "cpu_s": round(cpu, 4),
        "sim_steps": env.live_sim.steps - steps0,
        "succeeded": bool(done),
    }
