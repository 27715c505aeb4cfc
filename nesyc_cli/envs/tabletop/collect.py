"""Experience episodes from the tabletop: the reference plan, with probing grasps before it.

The shipped seed sets regenerate byte-identically (README "Environments"):

    nesyc collect --env tabletop --episodes 16 --seed 0 -o experiences/tabletop_complete.jsonl
    nesyc collect --env tabletop --episodes 16 --seed 0 --noise 0.1 -o experiences/tabletop_noisy.jsonl
    nesyc collect --env tabletop --episodes 16 --seed 0 --omit-actions IMPERFECT -o experiences/tabletop_imperfect.jsonl

with IMPERFECT as below (`write_seed_set` does the same from Python).
"""

from __future__ import annotations

import numpy as np

from nesyc_cli.data import data_path
from nesyc_cli.envs.collect import NOISE_KINDS
from nesyc_cli.envs.tabletop.env import TabletopEnv
from nesyc_cli.envs.tabletop.tasks import TASKS, reference_plan
from nesyc_cli.errors import UsageError
from nesyc_cli.formats.records import Episode, Step, dumps_jsonl, write_output

ACTIONS = ("grasp", "place", "move_to", "open_gripper", "rotate", "back_to_default_pose")

# Commands tried before the reference plan in the seed set: wrong grips, a box too wide for the
# gripper, a heavy block under a light grip, a fragile cup under the power grip, a placement
# without holding, letting go above a receptacle, covered Hanoi pieces and moves against the game's rule
# (onto a medium block and the small piece onto a small cube too, so that "no piece" is not confounded with
# a size), and a cube onto a covered piece. What happens to each is up to the simulation and the referee.
SEED_PROBES = [
    (
        "pick_place",
        [
            "grasp(wood_block_1,focus)",
            "grasp(cardboard_box_1,power)",
            "grasp(wood_block_1,power)",
            "place(wood_block_1,table)",
            "grasp(blue_cube_1,standard)",
            "move_to(goal_tray)",
            "open_gripper",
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
            "place(tile_1,wood_block_1)",
            "place(tile_1,red_cube_1)",
            "place(tile_1,peg_3)",
            "grasp(red_cube_1,standard)",
            "place(red_cube_1,tile_3)",
            "open_gripper",
            "grasp(tile_2,standard)",
            "open_gripper",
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
            "grasp(blue_cube_1,standard)",
            "move_to(trash_bin)",
            "open_gripper",
        ],
    ),
]
SEED_EPISODES = 16
NOISE = 0.1  # the share of labels the noisy set flips, as in the text envs' noisy sets
# The imperfect set never shows the arm's auxiliary skills: the four tasks' plans need only grasp and
# place, so these are the action types an experience set can lack and still hold every task.
IMPERFECT = ("move_to", "open_gripper", "rotate", "back_to_default_pose")
VARIANTS: dict[str, dict] = {"complete": {}, "noisy": {"noise": NOISE}, "imperfect": {"omit": IMPERFECT}}


def collect_episodes(
    setting: str = "static",
    episodes: int = 5,
    seed: int = 0,
    probes: list[tuple[str, list[str]]] | None = None,
    noise: float = 0.0,
    omit: tuple[str, ...] = (),
) -> list[Episode]:
    """Run `episodes` episodes (tasks in turn, seeds seed, seed+1, ...). Each runs its probing commands
    (from `probes` while they last, then random wrong grips before each expert grasp) and then the
    reference plan, lifting each object it stacks onto another off once and setting it back. Commands of
    the `omit` action types are never tried; `noise` flips that share of all labels afterwards (recorded
    per episode)."""
    unknown = set(omit) - set(ACTIONS)
    if unknown:
        raise UsageError(f"--omit-actions names unknown tabletop actions: {', '.join(sorted(unknown))}")
    rng = np.random.default_rng(seed)
    env = TabletopEnv(setting=setting)
    out = []
    try:
        for i in range(episodes):
            task, probe = probes[i] if probes and i < len(probes) else (TASKS[i % len(TASKS)], None)
            kept = None if probe is None else [c for c in probe if c.split("(")[0] not in omit]
            out.append(_episode(env, setting, task, seed + i, kept, rng, i, set(omit)))
    finally:
        env.close()
    if noise:
        NOISE_KINDS["flip"](out, noise, rng)
    return out


def _episode(env: TabletopEnv, setting: str, task: str, seed: int, probe, rng, index: int, omit) -> Episode:
    obs, info = env.reset(seed=seed, options={"task": task})
    record = _Recorder(env, obs, info)
    for command in probe or []:
        record.run(command)
    lost: set[str] = set()  # objects a trial spoilt: the expert tries each once more, then gives up
    laddered: set[str] = set()  # kinds of object whose grips were tried in turn in this episode
    for _ in range(2):  # a second plan after a goal change or a perturbation
        for command in reference_plan(env.catalog, env.facts, env.goal, env.pegs):
            if _object(command) in lost:
                continue
            kind = env.catalog.spec(_object(command)).kind if command.startswith("grasp(") else ""
            if probe is None and kind and kind not in laddered:
                laddered.add(kind)
                _ladder(env, record, _object(command), omit)
            elif probe is None:
                for trial in _trials(env, command, rng):
                    if command.startswith("grasp(") and _holding(env) or _spoilt(env, command):
                        break
                    if trial.split("(")[0] not in omit:
                        record.run(trial)
                if _holding(env) and command.startswith("grasp("):
                    continue
            if command.split("(")[0] in omit:
                continue
            spoilt = _spoilt(env, command)
            record.run(command)
            if spoilt and record.steps and not record.steps[-1].affordance:
                lost.add(_object(command))
            if probe is None and _stacked(env, command, record):
                obj = _object(command)
                record.run(f"grasp({obj},{env.catalog.spec(obj).grip})")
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


def _ladder(env: TabletopEnv, record: _Recorder, obj: str, omit: set[str]) -> None:
    """Try every grip on `obj` in turn, gentle to strong, putting it back where it lay after each grasp
    that holds (or, every second time for a box on the table, opening the hand: what letting go does):
    one grip varied at a time, the rest of the scene the same, so that which grips a kind of object
    takes is not confounded with anything else (until a grip spoils the object)."""
    holds = 0
    for grip in sorted(env.catalog.grips, key=lambda g: env.catalog.grips[g].force):
        if _spoilt(env, obj) or _holding(env) or record.over:
            return
        back = next((f[:-1].split(",")[1] for f in env.facts if f.startswith(f"on({obj},")), None)
        back = back or next((f[:-1].split(",")[1] for f in env.facts if f.startswith(f"in({obj},")), "table")
        record.run(f"grasp({obj},{grip})")
        if f"holding({obj})" in env.facts:
            holds += 1
            # every second hold of a box-shaped object on the table is let go where it is lifted
            drop = back == "table" and env.catalog.spec(obj).shape == "box" and holds % 2 == 0
            record.run("open_gripper" if drop and "open_gripper" not in omit else f"place({obj},{back})")


def _trials(env: TabletopEnv, command: str, rng) -> list[str]:
    """What the explorer tries before an expert step: other grips one at a time before a grasp (until
    one holds); before a placement, sometimes a grasp of another object with the hand full, and before one
    into a receptacle sometimes hovering over it and letting go instead; before a Hanoi piece is placed, a
    move the game forbids, each kind alike (onto a smaller piece; off the pegs onto the table or a
    receptacle; onto a loose object that is no piece; letting the piece drop); and sometimes a near
    miss, onto something covered."""
    name, args = command.split("(")[0], command[:-1].split("(")[-1].split(",")
    if name == "grasp":
        others = [g for g in env.catalog.grips if g != args[1]]
        picked = rng.permutation(others)[: int(rng.integers(1, 4))]
        return [f"grasp({args[0]},{g})" for g in picked]
    if name != "place":
        return []
    clear = [n for n in env.names if f"clear({n})" in env.facts and n != args[0]]
    movable = [n for n in clear if env.catalog.spec(n).movable]
    trials = []
    if movable and rng.random() < 0.3:
        grip = list(env.catalog.grips)[int(rng.integers(len(env.catalog.grips)))]
        trials.append(f"grasp({movable[int(rng.integers(len(movable)))]},{grip})")
    into = args[1] in env.names and env.catalog.spec(args[1]).receptacle
    if into and not env.catalog.spec(args[0]).piece and rng.random() < 0.5:
        return [*trials, f"move_to({args[1]})", "open_gripper"]  # let it drop in: the placement then fails
    covered = _covered_targets(env, args[0])
    if covered and rng.random() < 0.5:
        trials.append(f"place({args[0]},{covered[int(rng.integers(len(covered)))]})")
    if env.catalog.spec(args[0]).piece and rng.random() < 0.8:
        off = [n for n in env.names if env.catalog.spec(n).receptacle]
        smaller = [p for p in clear if f"smaller({p},{args[0]})" in env.statics]
        loose = [n for n in movable if not env.catalog.spec(n).piece]
        kinds = [k for k in (smaller, ["table", *off], loose, ["open_gripper"]) if k]
        wrong = kinds[int(rng.integers(len(kinds)))]
        pick = wrong[int(rng.integers(len(wrong)))]
        trials.append(pick if pick == "open_gripper" else f"place({args[0]},{pick})")
    return trials


def _covered_targets(env: TabletopEnv, obj: str) -> list[str]:
    """Near misses: things `obj` could go onto but for what lies on them already (for a Hanoi piece,
    a peg or a larger piece, so that the game allows the move and only the cover forbids it)."""
    spec = env.catalog.spec(obj)
    out = []
    for name in env.names:
        other = env.catalog.spec(name)
        if name == obj or f"clear({name})" in env.facts or not (other.movable or other.kind == "peg"):
            continue
        if not spec.piece or other.kind == "peg" or (other.piece and f"smaller({obj},{name})" in env.statics):
            out.append(name)
    return out


def _stacked(env: TabletopEnv, command: str, record: _Recorder) -> bool:
    """`command` just set an object onto another loose object that is no Hanoi piece: lifting it off
    again shows that what lay below is clear once more, for objects as for pieces."""
    if not command.startswith("place(") or not record.steps or not record.steps[-1].affordance:
        return False
    target = command[:-1].split(",")[1]
    spec = env.catalog.spec(target) if target in env.names else None
    return spec is not None and spec.movable and not spec.piece


def _object(command: str) -> str:
    """The object a command names first ("" for one without arguments)."""
    return command[:-1].split("(")[1].split(",")[0] if "(" in command else ""


def _spoilt(env: TabletopEnv, command: str) -> bool:
    """A trial broke or toppled the object (named or named first by `command`): more trials would only
    repeat the damage."""
    obj = _object(command) if "(" in command else command
    return f"broken({obj})" in env.facts or f"tilted({obj})" in env.facts


def _holding(env: TabletopEnv) -> bool:
    return any(f.startswith("holding(") for f in env.facts)


def write_seed_set(path: str | None = None, variant: str = "complete") -> str:
    """Write experiences/tabletop_VARIANT.jsonl (SEED_EPISODES static episodes from seed 0: the scripted
    probes, then episodes that try other grips one at a time and moves the game forbids, so that a
    grasp's outcome is not confounded with where the arm starts); returns the path written."""
    target = path or str(data_path("experiences", f"tabletop_{variant}.jsonl"))
    episodes = collect_episodes("static", SEED_EPISODES, 0, SEED_PROBES, **VARIANTS[variant])
    write_output(target, dumps_jsonl(e.to_json() for e in episodes))
    return target
