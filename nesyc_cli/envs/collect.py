"""The exploring expert: follows the reference plan and, at seeded steps, tries an inadmissible action,
takes a detour to show an action type working that the plans seldom need, or (`wander`) takes an
applicable action at random.

Each episode becomes one DESIGN.md experience line, with the natural-language fields and the structured
ones (state, action_atom, next_state, statics, goal). Failed trials are recorded with affordance false.
"""

from __future__ import annotations

import itertools
import math
from collections import Counter

import numpy as np

from nesyc_cli.envs import reference_planner
from nesyc_cli.envs.generators import choice
from nesyc_cli.errors import EnvError, UsageError
from nesyc_cli.formats.records import Episode, Step

# episode seeds tried per episode wanted before --omit-actions is given up as too strict
SEEDS_TRIED_PER_EPISODE = 50
# a schema with more typed bindings than this is too big to enumerate for static near misses
MAX_TYPED_BINDINGS = 20_000

DETOUR_EXPANSIONS = 2000


def collect(
    name: str,
    setting: str = "static",
    episodes: int = 10,
    seed: int = 0,
    noise: float = 0.0,
    omit_actions: tuple[str, ...] = (),
    fail_rate: float = 0.25,
    max_steps: int | None = None,
    progress=None,
    explore: float | None = None,
    noise_kind: str = "flip",
    wander: float = 0.0,
) -> list[Episode]:
    """Episodes of the exploring expert; episode i resets the env with seed `seed + j` for the j-th try.

    `omit_actions` keeps only episodes whose plans never use those action types (and never tries them),
    so the set is imperfect on purpose. `noise` is the share of steps made wrong, in the way `noise_kind`
    names (NOISE_KINDS): a flipped affordance label, a next state with a fact missed or a spurious one,
    or an observed state with a fact missing. `explore` is
    the chance per step of starting a detour (see `_detour`); the default is 0.3 for a user PDDL
    problem, whose episodes would otherwise all be alike, and 0 for the generated worlds. `wander` is the
    chance per step of an applicable action drawn at random instead of the plan's next one (a share of
    all steps, as `fail_rate` is, so the two add up to at most 1; a step whose failure trial finds
    nothing to fail wanders at the same odds as the others): an expert's
    plans always take their steps in one order, so a fact that an earlier step of the plan adds holds at
    every success of a later one and looks like its precondition; steps out of order contrast it.
    """
    if not 0.0 <= noise <= 1.0 or not 0.0 <= fail_rate <= 1.0:
        raise UsageError("--noise and --fail-rate must lie between 0 and 1")
    if not 0.0 <= wander <= 1.0 - fail_rate:
        raise UsageError(f"--wander must lie between 0 and 1 - --fail-rate ({1.0 - fail_rate:g})")
    if noise_kind not in NOISE_KINDS:
        raise UsageError(f"unknown --noise-kind {noise_kind!r}: choose from {', '.join(NOISE_KINDS)}")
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
    succeeded: Counter = Counter()  # how often each action type has succeeded
    tries = 0
    indices = progress(range(episodes)) if progress else range(episodes)
    for index in indices:
        while True:
            episode_seed = seed + tries
            tries += 1
            if tries > SEEDS_TRIED_PER_EPISODE * (episodes + 1):
                raise UsageError("could not find episodes without the omitted actions; omit fewer")
            record = _episode(
                env,
                inner,
                name,
                setting,
                index,
                episode_seed,
                rng,
                set(omit_actions),
                fail_rate,
                (explore, wander),
                exercised,
                succeeded,
            )
            if record is not None:
                out.append(record)
                break
    _check_collected(name, out)
    if noise:
        NOISE_KINDS[noise_kind](out, noise, rng)
    return out


def _check_collected(name: str, episodes: list[Episode]) -> None:
    """Warn about episodes without a reference plan; fail when no episode has a step."""
    from nesyc_cli.console import info

    missing = Counter(
        e.extra["reference_plan_missing"] for e in episodes if "reference_plan_missing" in e.extra
    )
    for reason, count in sorted(missing.items()):
        info(f"warning: {name}: {count} of {len(episodes)} episodes have no reference plan ({reason})")
    if not any(e.trajectory for e in episodes):
        why = f": {', '.join(sorted(missing))}" if missing else ""
        raise EnvError(f"{name}: nothing was collected, every episode has 0 steps{why}")


def _missing_plan(inner, first_plan: list[str]) -> str | None:
    """Why the episode starts without a reference plan, or None when it has one or needs none."""
    from nesyc_cli.envs.text import PLAN_EXPANSIONS

    task = inner.task
    goal = task.state_of(inner.initial_goal)
    if first_plan or task.goal_met(task.init, goal, frozenset()):
        return None
    _, exhausted = reference_planner.search(task, task.init, goal, max_expansions=PLAN_EXPANSIONS)
    if exhausted:
        return "the goal is unreachable from the initial state"
    return f"the reference planner stopped at its limit of {PLAN_EXPANSIONS} expansions"


def _episode(
    env,
    inner,
    name,
    setting,
    index,
    episode_seed,
    rng,
    omit: set[str],
    fail_rate: float,
    off_plan: tuple[float, float],
    exercised: Counter,
    succeeded: Counter,
):
    observation, info = env.reset(seed=episode_seed)
    first_plan = list(info["reference_plan"])
    if any(a.split("(")[0] in omit for a in info["reference_plan_atoms"]):
        return None
    initial, steps = observation, []
    instruction = info["instruction"]
    static_misses = _static_near_misses(inner.task, omit)
    explore, wander = off_plan  # chances per step of a detour, and of a random applicable action
    quest: list = []  # a detour that sets up, then takes, an action of a type seldom seen to succeed
    for step_index in range(inner.max_steps):
        command = None
        if quest and not reference_planner.valid(inner.task, inner.state, quest, frozenset(), frozenset()):
            quest = []
        roll = rng.random() if fail_rate or wander else 1.0
        trial = roll < fail_rate
        if trial:
            command = _inadmissible(inner, rng, omit, exercised, static_misses)
            # should nothing fail here, the step wanders at the odds of the others
            roll = fail_rate + roll / fail_rate * (1.0 - fail_rate)
        if command is None and roll < fail_rate + wander:
            command = _wander(inner, rng, omit)
        elif not trial and quest:
            command = inner.world.command(quest.pop(0).atom)
        elif not trial and explore and rng.random() < explore:
            quest = _detour(inner, rng, omit, succeeded, inner.max_steps - step_index)
            command = inner.world.command(quest.pop(0).atom) if quest else None
        if command is None:
            # a dead end ends the goal, not the experience: a wandering expert goes on wandering
            plan = inner.reference_plan() or ([_wander(inner, rng, omit)] if wander else [])
            if not plan or plan[0] is None:
                break
            command = plan[0]
        before = info
        observation_before = observation
        observation, _, terminated, truncated, info = env.step(command)
        if info["success"] and info["action_atom"]:
            succeeded[info["action_atom"].split("(")[0]] += 1
        steps.append(
            Step(
                observation=observation_before,
                action=command,
                affordance=bool(info["success"]),
                next_observation=observation,
                state=before["facts"],
                action_atom=info["action_atom"],
                next_state=info["facts"],
                statics=info["statics"],
            )
        )
        if terminated or truncated:
            break
    env_name = name.split(":")[0] if name.startswith("pddl:") else name
    extra = _pddl_files(name) | {
        "seed": episode_seed,
        "task_type": info["task_type"],
        "success": bool(info["goal_conditions_met"] == info["goal_conditions_total"]),
        "reference_plan": first_plan,
    }
    missing = _missing_plan(inner, first_plan)
    if missing:
        extra["reference_plan_missing"] = missing
    if info["perturbations"]:
        extra["perturbations"] = info["perturbations"]
    if info["instruction"] != instruction:
        extra["final_instruction"], extra["final_goal"] = info["instruction"], info["goal"]
    return Episode(
        episode=f"{_label(inner, env_name)}/{setting}/{index:04d}",
        instruction=instruction,
        initial_observation=initial,
        trajectory=steps,
        env=env_name,
        setting=setting,
        goal=sorted(inner.initial_goal),
        extra=extra,
    )


def _pddl_files(name: str) -> dict[str, str]:
    """For a pddl:DOMAIN:PROBLEM env, the two files, so that readers of the experiences need no --env."""
    if not name.startswith("pddl:"):
        return {}
    from nesyc_cli.envs import env_id_and_kwargs

    kwargs = env_id_and_kwargs(name)[1]
    return {"pddl_domain": kwargs["domain_file"], "pddl_problem": kwargs["problem_file"]}


def _label(inner, env_name: str) -> str:
    return f"pddl_{inner.world.domain.name}" if env_name == "pddl" else env_name


def _detour(inner, rng, omit: set[str], succeeded: Counter, steps_left: int, tries: int = 4) -> list:
    """A short plan that ends by taking an action of the type that has succeeded least so far, so that a
    complete set shows every action type working, not only the ones its tasks need. Empty when no such
    detour fits in the steps left beside the reference plan."""
    task, state = inner.task, inner.state
    actions = [ga for ga in task.action_list if ga.name not in omit]
    if not actions:
        return []
    by_type: dict[str, list] = {}
    for ga in actions:
        by_type.setdefault(ga.name, []).append(ga)
    budget = steps_left - len(inner.reference_plan()) - 2
    for name in sorted(by_type, key=lambda n: (succeeded[n], n))[:tries]:
        target = choice(rng, by_type[name])
        steps = reference_planner.plan(task, state, target.pos, target.neg, max_expansions=DETOUR_EXPANSIONS)
        if steps is not None and 2 * (len(steps) + 1) <= budget:
            return steps + [target]
    return []


def _wander(inner, rng, omit: set[str]) -> str | None:
    """An action applicable now, drawn at random (None when there is none)."""
    task = inner.task
    actions = [a for a in task.applicable_actions(inner.state) if a.name in task.agent_actions]
    actions = [a for a in actions if a.name not in omit]
    return inner.world.command(choice(rng, actions).atom) if actions else None


def _inadmissible(inner, rng, omit: set[str], exercised: Counter, static_misses: list) -> str | None:
    """A command that fails now: a near miss (exactly one precondition false, fluent or static) or a
    random mistyped miss.

    Near misses go to the (action, precondition) pairs tried least so far, so that a complete set
    exercises every precondition it can reach, not only the common ones."""
    task, state = inner.task, inner.state
    if rng.random() < 0.6:
        misses = [
            (ga.atom, _violated(task, ga, state))
            for ga in task.action_list
            if ga.name not in omit and len(ga.pos - state) + len(ga.neg & state) == 1
        ]
        misses += [(atom, key) for atom, key, pos, neg in static_misses if pos <= state and not neg & state]
        if misses:
            least = min(exercised[key] for _, key in misses)
            atom, key = choice(rng, sorted(m for m in misses if exercised[m[1]] == least))
            exercised[key] += 1
            return inner.world.command(atom)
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


def _static_near_misses(task, omit: set[str], limit: int = MAX_TYPED_BINDINGS) -> list:
    """Typed actions that fail exactly one static precondition: (atom, key, fluent must-hold ids,
    fluent must-not-hold ids). Schemas with more than `limit` typed bindings are left out."""
    out = []
    for name in task.agent_actions:
        schema = task.domain.schemas[name]
        static = [lit for lit in schema.pre if task.is_static(lit)]
        if name in omit or not static:
            continue
        pools = [task.objects_of(t) for _, t in schema.params]
        if math.prod(len(p) for p in pools) > limit:
            continue
        variables = [v for v, _ in schema.params]
        fluent = [lit for lit in schema.pre if not task.is_static(lit)]
        for values in itertools.product(*pools):
            binding = dict(zip(variables, values, strict=True))
            failed = [lit for lit in static if not task.holds_static(lit, binding)]
            if len(failed) != 1:
                continue
            pos = frozenset(task.fid(lit.ground(binding)) for lit in fluent if lit.positive)
            neg = frozenset(task.fid(lit.ground(binding)) for lit in fluent if not lit.positive)
            key = (name, failed[0].pred, failed[0].args, failed[0].positive)
            out.append((f"{name}({','.join(values)})" if values else name, key, pos, neg))
    return out


def _violated(task, action, state) -> tuple[str, str, tuple[str, ...], bool]:
    """The one precondition the action misses: its schema, predicate, arguments (as the schema writes
    them, so `door_of(?d,?from)` and `door_of(?d,?to)` count apart) and whether it must hold."""
    missing = action.pos - state
    fact = task.facts(frozenset([next(iter(missing)) if missing else next(iter(action.neg & state))]))[0]
    schema = task.domain.schemas[action.name]
    binding = dict(zip((v for v, _ in schema.params), action.args, strict=True))
    for lit in schema.pre:
        if lit.positive == bool(missing) and lit.pred != "=" and lit.ground(binding) == fact:
            return action.name, lit.pred, lit.args, lit.positive
    return action.name, fact.split("(")[0], (), bool(missing)


def _choose(episodes: list[Episode], share: float, rng, usable) -> list[tuple[int, int]]:
    """A `share` of all steps, drawn among those `usable(step)` admits, in file order."""
    where = [(e, i) for e, ep in enumerate(episodes) for i, step in enumerate(ep.trajectory) if usable(step)]
    total = sum(len(ep.trajectory) for ep in episodes)
    k = min(len(where), round(share * total))
    return (
        [where[j] for j in sorted(int(j) for j in rng.choice(len(where), size=k, replace=False))] if k else []
    )


def _flip(episodes: list[Episode], share: float, rng) -> None:
    flipped: dict[int, list[int]] = {}
    for e, i in _choose(episodes, share, rng, lambda _step: True):
        step = episodes[e].trajectory[i]
        step.affordance = not step.affordance
        flipped.setdefault(e, []).append(i)
    for e, episode in enumerate(episodes):
        episode.extra["label_noise"] = share
        episode.extra["flipped_steps"] = flipped.get(e, [])


def _wrong_next_state(episodes: list[Episode], share: float, rng) -> None:
    """Perception that misreads a transition's outcome: its next state misses one of its facts, or gains
    one seen elsewhere in the episode that was not true then (half each). The next step's own state is
    read rightly, so the error is in one transition only."""
    changed: dict[int, list[list]] = {}
    for e, i in _choose(episodes, share, rng, lambda step: step.next_state is not None):
        step = episodes[e].trajectory[i]
        after = set(step.next_state or [])
        seen = {f for s in episodes[e].trajectory for f in (s.state or [])} - after
        if after and (not seen or rng.random() < 0.5):
            fact = sorted(after)[int(rng.integers(len(after)))]
            after.discard(fact)
            changed.setdefault(e, []).append([i, "missed", fact])
        elif seen:
            fact = sorted(seen)[int(rng.integers(len(seen)))]
            after.add(fact)
            changed.setdefault(e, []).append([i, "spurious", fact])
        step.next_state = sorted(after)
    for e, episode in enumerate(episodes):
        episode.extra["next_state_noise"] = share
        episode.extra["wrong_next_states"] = changed.get(e, [])


def _missing_fact(episodes: list[Episode], share: float, rng) -> None:
    """Perception that misses a fact in an observed state: step i's state lacks it, and so does step i−1's
    next state, which is the same observation."""
    dropped: dict[int, list[list]] = {}
    for e, i in _choose(episodes, share, rng, lambda step: bool(step.state)):
        trajectory = episodes[e].trajectory
        facts = sorted(trajectory[i].state or [])
        fact = facts[int(rng.integers(len(facts)))]
        seen = [f for f in facts if f != fact]
        trajectory[i].state = seen
        before = trajectory[i - 1] if i else None
        if before is not None and before.next_state == facts:
            before.next_state = list(seen)
        dropped.setdefault(e, []).append([i, fact])
    for e, episode in enumerate(episodes):
        episode.extra["missing_fact_noise"] = share
        episode.extra["missing_facts"] = dropped.get(e, [])


NOISE_KINDS = {"flip": _flip, "next-state": _wrong_next_state, "missing-fact": _missing_fact}
