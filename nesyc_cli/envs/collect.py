"""The exploring expert: follows the reference plan and, at seeded steps, tries an inadmissible action.

Each episode becomes one DESIGN.md experience line, with the natural-language fields and the structured
ones (state, action_atom, next_state, statics, goal). Failed trials are recorded with affordance false.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Iterator

import numpy as np

from nesyc_cli.envs.generators import choice
from nesyc_cli.errors import UsageError
from nesyc_cli.records import Episode, Step


def collect(name: str, setting: str = "static", episodes: int = 10, seed: int = 0, noise: float = 0.0,
            omit_actions: tuple[str, ...] = (), fail_rate: float = 0.25, max_steps: int | None = None,
            progress=None, explore: float | None = None) -> list[Episode]:
    """Episodes of the exploring expert; episode i resets the env with seed `seed + j` for the j-th try.

    `omit_actions` keeps only episodes whose plans never use those action types (and never tries them),
    so the set is imperfect on purpose. `noise` flips that share of all affordance labels. `explore` is
    the chance of a random admissible step off the plan (default 0.3 for a user PDDL problem, whose
    episodes would otherwise all be alike, and 0 for the generated worlds).
    """
    if not 0.0 <= noise <= 1.0 or not 0.0 <= fail_rate <= 1.0:
        raise UsageError("--noise and --fail-rate must lie between 0 and 1")
    from nesyc_cli.envs import make_env

    env = make_env(name, setting, seed=seed, max_steps=max_steps)
    inner = env.unwrapped
    unknown = set(omit_actions) - set(inner.world.agent_actions)
    if unknown:
        raise UsageError(f"--omit-actions names unknown actions: {', '.join(sorted(unknown))}")
    rng = np.random.default_rng(seed)
    if explore is None:
        explore = 0.3 if name.startswith("pddl:") else 0.0
    out: list[Episode] = []
    exercised: Counter = Counter()  # how often each (action, failed precondition) has been tried
    tries = 0
    indices = progress(range(episodes)) if progress else range(episodes)
    for index in indices:
        while True:
            episode_seed = seed + tries
            tries += 1
            if tries > 50 * episodes + 50:
                raise UsageError("could not find episodes without the omitted actions; omit fewer")
            record = _episode(env, inner, name, setting, index, episode_seed, rng, set(omit_actions), fail_rate,
                              explore, exercised)
            if record is not None:
                out.append(record)
                break
    if noise:
        _flip(out, noise, rng)
    return out


def _episode(env, inner, name, setting, index, episode_seed, rng, omit: set[str], fail_rate: float,
             explore: float, exercised: Counter):
    observation, info = env.reset(seed=episode_seed)
    if any(a.split("(")[0] in omit for a in info["reference_plan_atoms"]):
        return None
    initial, steps = observation, []
    instruction = info["instruction"]
    for _ in range(inner.max_steps):
        command = None
        if fail_rate and rng.random() < fail_rate:
            command = _inadmissible(inner, rng, omit, exercised)
        elif explore and rng.random() < explore:
            moves = [ga for ga in inner.task.applicable_actions(inner.state) if ga.name not in omit]
            command = inner.world.command(choice(rng, moves).atom) if moves else None
        if command is None:
            plan = inner.reference_plan()
            if not plan:
                break
            command = plan[0]
        before = info
        observation_before = observation
        observation, _, terminated, truncated, info = env.step(command)
        steps.append(Step(observation=observation_before, action=command, affordance=bool(info["success"]),
                          next_observation=observation, state=before["facts"], action_atom=info["action_atom"],
                          next_state=info["facts"], statics=info["statics"]))
        if terminated or truncated:
            break
    env_name = name.split(":")[0] if name.startswith("pddl:") else name
    extra = {"seed": episode_seed, "task_type": info["task_type"], "success": bool(info["goal_conditions_met"]
             == info["goal_conditions_total"]), "reference_plan": _first_plan(inner)}
    if info["perturbations"]:
        extra["perturbations"] = info["perturbations"]
    if info["instruction"] != instruction:
        extra["final_instruction"], extra["final_goal"] = info["instruction"], info["goal"]
    return Episode(episode=f"{_label(inner, env_name)}/{setting}/{index:04d}", instruction=instruction,
                   initial_observation=initial, trajectory=steps, env=env_name, setting=setting,
                   goal=sorted(inner.initial_goal), extra=extra)


def _first_plan(inner) -> list[str]:
    return [inner.world.command(ga.atom) for ga in inner._reset_plan]


def _label(inner, env_name: str) -> str:
    return f"pddl_{inner.world.domain.name}" if env_name == "pddl" else env_name


def _inadmissible(inner, rng, omit: set[str], exercised: Counter) -> str | None:
    """A command that fails now: a near miss (one fluent precondition false) or a mistyped/static miss.

    Near misses go to the (action, precondition) pairs tried least so far, so that a complete set
    exercises every precondition it can reach, not only the common ones."""
    task, state = inner.task, inner.state
    if rng.random() < 0.6:
        misses = [ga for ga in task.action_list
                  if ga.name not in omit and len(ga.pos - state) + len(ga.neg & state) == 1]
        if misses:
            keys = [_violated(task, ga, state) for ga in misses]
            least = min(exercised[k] for k in keys)
            pick = choice(rng, [ga for ga, k in zip(misses, keys, strict=True) if exercised[k] == least])
            exercised[_violated(task, pick, state)] += 1
            return inner.world.command(pick.atom)
    schemas = [n for n in inner.world.agent_actions if n not in omit and task.domain.schemas[n].params]
    if not schemas:
        return None
    schema = task.domain.schemas[choice(rng, schemas)]
    args = [choice(rng, task.objects_of(t) or sorted(task.objects)) for _, t in schema.params]
    atom = f"{schema.name}({','.join(args)})"
    ga = task.actions.get(atom)
    if ga is not None and task.applicable(ga, state):
        return None
    return inner.world.command(atom)


def _violated(task, action, state) -> tuple[str, str, bool]:
    """The action's name, the predicate of the one precondition it misses, and whether that is a must-hold."""
    missing = action.pos - state
    fact = next(iter(missing)) if missing else next(iter(action.neg & state))
    return action.name, task.facts(frozenset([fact]))[0].split("(")[0], bool(missing)


def _flip(episodes: list[Episode], share: float, rng) -> None:
    where = [(e, i) for e, episode in enumerate(episodes) for i in range(len(episode.trajectory))]
    k = round(share * len(where))
    chosen = sorted(int(j) for j in rng.choice(len(where), size=k, replace=False)) if k else []
    flipped: dict[int, list[int]] = {}
    for j in chosen:
        e, i = where[j]
        step = episodes[e].trajectory[i]
        step.affordance = not step.affordance
        flipped.setdefault(e, []).append(i)
    for e, episode in enumerate(episodes):
        episode.extra["label_noise"] = share
        episode.extra["flipped_steps"] = flipped.get(e, [])


def iter_records(episodes: list[Episode]) -> Iterator[dict]:
    for episode in episodes:
        yield episode.to_json()
