"""Speed of the tabletop: simulation steps per second, seconds per skill, and a full pick-and-place."""

from __future__ import annotations

import time

from nesyc_cli.envs.tabletop.env import TabletopEnv


def bench(seed: int = 0) -> dict:
    env = TabletopEnv(setting="static", task="pick_place")
    env.reset(seed=seed)
    sim = env.live_sim
    start = time.perf_counter()
    for _ in range(1000):
        sim.client.stepSimulation()
    steps_per_s = 1000 / (time.perf_counter() - start)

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
        start = time.perf_counter()
        env.step(command)
        timings[skill] = time.perf_counter() - start

    _, info = env.reset(seed=seed)
    start, steps0 = time.perf_counter(), sim.steps
    for command in info["reference_plan"]:
        _, _, done, _, info = env.step(command)
    pick_place = time.perf_counter() - start
    env.close()
    return {
        "sim_steps_per_s": round(steps_per_s),
        "seconds_per_skill": {k: round(v, 4) for k, v in timings.items()},
        "pick_and_place_s": round(pick_place, 4),
        "pick_and_place_sim_steps": sim.steps - steps0,
        "pick_and_place_succeeded": bool(done),
        "object": obj,
    }
