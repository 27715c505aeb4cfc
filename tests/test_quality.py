"""Learned rules against ground truth (issue: rule reformulation quality).

PDDL domains: preconditions learned from 5 episodes must predict the applicability of every action in
held-out states exactly. Seed sets: applicability on transitions collected with another seed.
"""

import itertools

import pytest

from nesyc_cli import asp, scoring
from nesyc_cli.envs import make_env
from nesyc_cli.envs.collect import collect
from nesyc_cli.formats.records import Example, read_episodes
from nesyc_cli.induction import InductionConfig, induce, render
from nesyc_cli.induction.labels import contradicted
from nesyc_cli.parsers import parse_episodes
from tests.conftest import DATA, ROOT

PDDL = {
    name: f"pddl:{DATA}/{name}/domain.pddl:{DATA}/{name}/problem.pddl"
    for name in ("blocksworld", "gripper", "ferry")
}


def _learn(episodes, **config) -> asp.Program:
    examples = parse_episodes(episodes, "facts")
    return asp.load_rules(render(induce(examples, InductionConfig(**config))))


def _exhaustive(env_name: str, seed: int) -> list[Example]:
    """Every action over every tuple of objects, in every state of held-out episodes, labelled by the simulator."""
    env = make_env(env_name)
    env.reset(seed=seed)
    task = env.unwrapped.task
    states = {
        tuple(s.state) for e in collect(env_name, episodes=3, seed=seed, fail_rate=0.3) for s in e.trajectory
    }
    objects = sorted(task.objects)
    examples = []
    for s_index, state in enumerate(sorted(states)):
        ids = task.state_of(state)
        for schema in task.agent_actions:
            arity = len(task.domain.schemas[schema].params)
            for args in itertools.product(objects, repeat=arity):
                atom = f"{schema}({','.join(args)})" if args else schema
                ga = task.actions.get(atom)
                label = int(ga is not None and task.applicable(ga, ids))
                examples.append(Example(f"{s_index}:{atom}", label, atom, list(state), sorted(task.statics)))
    env.close()
    return examples


def _precision_recall(program: asp.Program, examples: list[Example]) -> tuple[float, float]:
    results = scoring.evaluate(program, scoring.ExampleSet(examples))
    tp = sum(e.label and r.admitted for e, r in zip(examples, results, strict=True))
    fp = sum(not e.label and r.admitted for e, r in zip(examples, results, strict=True))
    fn = sum(e.label and not r.admitted for e, r in zip(examples, results, strict=True))
    return tp / (tp + fp), tp / (tp + fn)


@pytest.mark.parametrize("domain, noise", [(d, n) for d in sorted(PDDL) for n in (0.0, 0.1)])
def test_pddl_preconditions_are_exact_on_held_out_states(domain, noise):
    rules = _learn(collect(PDDL[domain], episodes=5, seed=0, fail_rate=0.6, noise=noise))
    held_out = _exhaustive(PDDL[domain], seed=100)
    assert len(held_out) > 500 and sum(e.label for e in held_out) > 20
    assert _precision_recall(rules, held_out) == (1.0, 1.0)


def test_blocksworld_effects_match_the_domain():
    rules = _learn(collect(PDDL["blocksworld"], episodes=5, seed=0, fail_rate=0.6))
    effects = {r.text for r in rules.of_kind(asp.ADD, asp.DELETE) if r.action == "unstack"}
    assert effects == {
        "holds(clear(B2),T+1) :- action(unstack(B,B2),T), not holds(clear(B2),T).",
        "holds(holding(B),T+1) :- action(unstack(B,B2),T).",
        "-holds(clear(B),T+1) :- action(unstack(B,B2),T), holds(clear(B),T).",
        "-holds(handempty,T+1) :- action(unstack(B,B2),T).",
        "-holds(on(B,B2),T+1) :- action(unstack(B,B2),T).",
    }


@pytest.fixture(scope="module")
def held_out():
    return {
        env: parse_episodes(collect(env, episodes=20, seed=100), "facts") for env in ("household", "crafting")
    }


def _seed_set(env: str, noise: float):
    """The shipped complete and noisy sets; the 20 % set by the same command with --noise 0.2."""
    if noise in (0.0, 0.1):
        return read_episodes(str(ROOT / "experiences" / f"{env}_{'noisy' if noise else 'complete'}.jsonl"))
    episodes = {"household": 10, "crafting": 6, "virtualhome": 15}[env]
    return collect(env, episodes=episodes, seed=0, fail_rate=0.6, explore=0.3, noise=noise)


@pytest.mark.slow
@pytest.mark.parametrize(
    "env, noise, floor",
    [
        ("household", 0.0, 0.98),
        ("crafting", 0.0, 0.98),
        ("household", 0.1, 0.95),
        ("crafting", 0.1, 0.95),
        ("household", 0.2, 0.90),
        ("crafting", 0.2, 0.90),
    ],
)
def test_seed_set_applicability_on_held_out_transitions(held_out, env, noise, floor):
    rules = _learn(_seed_set(env, noise))
    precision, recall = _precision_recall(rules, held_out[env])
    assert min(precision, recall) >= floor, (precision, recall)


@pytest.mark.parametrize("env", ["household", "crafting", "virtualhome"])
def test_labels_that_contradict_their_transitions_are_the_flipped_ones(env):
    episodes = _seed_set(env, 0.1)
    flipped = {f"{e.episode}#{i}" for e in episodes for i in e.extra["flipped_steps"]}
    examples = parse_episodes(episodes, "facts")
    flagged = {examples[i].id for i in contradicted(examples)}
    assert len(flagged) >= 0.6 * len(flipped)
    assert len(flagged - flipped) <= 0.05 * len(flagged)


def test_a_complete_set_has_no_contradicted_labels():
    examples = parse_episodes(read_episodes(str(ROOT / "experiences" / "household_complete.jsonl")), "facts")
    assert contradicted(examples) == []


@pytest.mark.slow
@pytest.mark.parametrize("env", ["household", "crafting", "virtualhome"])
def test_learned_effects_predict_held_out_next_states_exactly(env):
    """virtualhome's walk deletes close_to of everything not held: an effect bound through the state with
    a condition on the bound object, `not holds(holding(Y1),T)`."""
    rules = _learn(_seed_set(env, 0.1))
    held = parse_episodes(collect(env, episodes=20, seed=100), "facts")
    quality = scoring.effect_quality(held, scoring.evaluate(rules, scoring.ExampleSet(held)))
    assert quality["examples"] > 50 and quality["exact"] == 1.0, quality


def test_a_fluent_the_action_deletes_is_learned_as_its_precondition():
    """In the doors domain every failed `move` that lacks at(FROM) also has the robot at TO, so the rule
    `holds(at(R2),T)` alone rejects them; that `move` deletes at(FROM) is what says it needs it."""
    doors = f"pddl:{DATA}/doors/domain.pddl:{DATA}/doors/problem.pddl"
    rules = _learn(collect(doors, episodes=5, seed=0, fail_rate=0.6))
    move = {r.text: r.comment for r in rules.of_kind(asp.PRECONDITION) if r.action == "move"}
    assert move.get(":- action(move(R,R2,D),T), not holds(at(R),T).", "").endswith(" deleted")
