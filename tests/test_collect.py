"""`nesyc collect` and `nesyc export-rules`: experience files, their variants, and the shipped seed sets."""

from __future__ import annotations

from pathlib import Path

import pytest
from typer.testing import CliRunner

from nesyc_cli.cli import app
from nesyc_cli.envs.collect import collect
from nesyc_cli.errors import UsageError
from nesyc_cli.formats.records import dumps_jsonl, read_episodes

ROOT = Path(__file__).parents[1]
DATA = Path(__file__).parent / "data"
BLOCKS = f"pddl:{DATA}/blocksworld/domain.pddl:{DATA}/blocksworld/problem.pddl"

# The documented commands that regenerate experiences/ (README "Environments").
SEED_SETS = {
    "household": (10, "clean,heat,open"),
    "virtualhome": (15, "open,sit"),
    "crafting": (6, "craftplank,recall"),
}


def _variants(env: str):
    episodes, omitted = SEED_SETS[env]
    base = ["collect", "--env", env, "--episodes", str(episodes), "--seed", "0"]
    yield "complete", [*base, "--fail-rate", "0.6", "--explore", "0.3"]
    yield "noisy", [*base, "--fail-rate", "0.6", "--explore", "0.3", "--noise", "0.1"]
    yield "imperfect", [*base, "--omit-actions", omitted, "--fail-rate", "0.1"]


@pytest.mark.parametrize("env", sorted(SEED_SETS))
def test_shipped_seed_sets_regenerate_byte_identically(env, tmp_path):
    runner = CliRunner()
    for variant, args in _variants(env):
        out = tmp_path / f"{env}_{variant}.jsonl"
        result = runner.invoke(app, [*args, "-o", str(out)])
        assert result.exit_code == 0, result.output
        assert out.read_bytes() == (ROOT / "experiences" / f"{env}_{variant}.jsonl").read_bytes(), variant


def _lines(episodes):
    return dumps_jsonl(e.to_json() for e in episodes)


def test_experience_lines_are_consistent_and_record_failures(tmp_path):
    episodes = collect("household", "static", episodes=4, seed=1)
    path = tmp_path / "exp.jsonl"
    path.write_text(_lines(episodes))
    read = read_episodes(str(path))
    assert [e.episode for e in read] == [f"household/static/{i:04d}" for i in range(4)]
    failures = 0
    for episode in read:
        assert episode.goal and episode.instruction and episode.initial_observation
        assert episode.trajectory[0].observation == episode.initial_observation
        for prev, step in zip(episode.trajectory, episode.trajectory[1:], strict=False):
            assert step.state == prev.next_state and step.observation == prev.next_observation
        for step in episode.trajectory:
            assert step.action_atom and step.statics
            if not step.affordance:
                failures += 1
                assert step.next_state == step.state and step.next_observation.startswith("Nothing happens.")
        assert set(episode.goal) <= set(episode.trajectory[-1].next_state)
    assert failures > 0
    assert _lines(episodes) == _lines(collect("household", "static", episodes=4, seed=1))


def test_noise_flips_the_stated_share_of_labels():
    clean = collect("virtualhome", "static", episodes=5, seed=2)
    noisy = collect("virtualhome", "static", episodes=5, seed=2, noise=0.2)
    pairs = [
        (a.affordance, b.affordance)
        for x, y in zip(clean, noisy, strict=True)
        for a, b in zip(x.trajectory, y.trajectory, strict=True)
    ]
    assert sum(a != b for a, b in pairs) == round(0.2 * len(pairs))
    assert all(e.extra["label_noise"] == 0.2 for e in noisy)
    assert sum(len(e.extra["flipped_steps"]) for e in noisy) == round(0.2 * len(pairs))


def _steps(episodes):
    return [s for e in episodes for s in e.trajectory]


def test_next_state_noise_misreads_one_fact_of_the_stated_share_of_transitions():
    clean = collect("virtualhome", "static", episodes=5, seed=2)
    noisy = collect("virtualhome", "static", episodes=5, seed=2, noise=0.2, noise_kind="next-state")
    changed = [(a, b) for a, b in zip(_steps(clean), _steps(noisy), strict=True) if a != b]
    assert len(changed) == round(0.2 * len(_steps(clean)))
    recorded = {tuple(c[1:]) for e in noisy for c in e.extra["wrong_next_states"]}
    kinds = set()
    for a, b in changed:
        assert (a.state, a.affordance, a.next_observation) == (b.state, b.affordance, b.next_observation)
        (fact,) = set(a.next_state) ^ set(b.next_state)
        kind = "missed" if fact in a.next_state else "spurious"
        assert (kind, fact) in recorded
        kinds.add(kind)
    assert kinds == {"missed", "spurious"}


def test_missing_fact_noise_drops_a_fact_from_an_observed_state_and_the_transition_into_it():
    clean = collect("household", "static", episodes=3, seed=1)
    noisy = collect("household", "static", episodes=3, seed=1, noise=0.1, noise_kind="missing-fact")
    for x, y in zip(clean, noisy, strict=True):
        for i, fact in y.extra["missing_facts"]:
            assert set(x.trajectory[i].state) - set(y.trajectory[i].state) == {fact}
            if i:
                assert fact not in y.trajectory[i - 1].next_state
    dropped = sum(len(e.extra["missing_facts"]) for e in noisy)
    assert dropped == round(0.1 * len(_steps(clean)))
    assert [s.affordance for s in _steps(clean)] == [s.affordance for s in _steps(noisy)]


def test_the_realised_shares_of_wandering_and_failing_steps_are_the_asked_ones(monkeypatch):
    """A step whose failure trial found nothing to fail took the plan's next step and never rolled for a
    wander, and the detours and failures were rolled before it: 0.5 asked gave 0.17 of the steps."""
    from nesyc_cli.envs import collect as collect_module

    wandered = []
    draw = collect_module._wander
    monkeypatch.setattr(collect_module, "_wander", lambda *a: wandered.append(draw(*a)) or wandered[-1])
    episodes = collect(BLOCKS, "static", episodes=10, seed=0, fail_rate=0.3, wander=0.5)
    steps = _steps(episodes)
    assert len(steps) > 300
    assert 0.45 < sum(c is not None for c in wandered) / len(steps) < 0.55
    assert 0.25 < sum(not s.affordance for s in steps) / len(steps) <= 0.3


def test_a_wandering_expert_goes_on_past_a_dead_end():
    """A random step can leave the goal unreachable (parking's car put behind itself); the episode ended
    there, however few its steps (two of the first two). It now wanders on while any action applies."""
    from nesyc_cli.bench.learning import env_name
    from nesyc_cli.envs import make_env

    episodes = collect(env_name("parking"), episodes=10, seed=0, fail_rate=0.3, wander=0.5)
    env = make_env(env_name("parking"))
    env.reset(seed=0)
    task = env.unwrapped.task
    stuck = [e for e in episodes if not e.extra["success"]]
    assert stuck
    for episode in stuck:
        last = task.state_of(episode.trajectory[-1].next_state)
        assert len(episode.trajectory) == 100 or not task.applicable_actions(last)
    assert len(episodes[0].trajectory) > 2


def test_wandering_and_failing_shares_above_one_are_refused():
    with pytest.raises(UsageError, match=r"--wander must lie between 0 and 1 - --fail-rate \(0.6\)"):
        collect("household", "static", episodes=1, fail_rate=0.4, wander=0.7)


def test_an_unknown_noise_kind_is_refused():
    with pytest.raises(
        UsageError, match=r"unknown --noise-kind 'blur': choose from flip, next-state, missing-fact"
    ):
        collect("household", "static", episodes=1, noise=0.1, noise_kind="blur")


def test_omitted_actions_never_appear():
    episodes = collect("crafting", "static", episodes=4, seed=0, omit_actions=("craftplank", "recall"))
    atoms = [s.action_atom for e in episodes for s in e.trajectory]
    assert atoms and not any(a.startswith(("craftplank(", "recall(")) for a in atoms)


def test_low_setting_records_perturbations():
    episodes = collect("household", "low", episodes=6, seed=0, fail_rate=0.0)
    assert any(e.extra.get("perturbations") for e in episodes)


def test_user_pddl_collect_explores_and_fails():
    episodes = collect(BLOCKS, "static", episodes=3, seed=0)
    steps = [s for e in episodes for s in e.trajectory]
    assert {s.affordance for s in steps} == {True, False}
    assert episodes[0].episode == "pddl_blocksworld/static/0000"
    assert len({_lines([e]).split('"trajectory"')[1] for e in episodes}) == 3


def test_cli_errors_are_one_line(tmp_path):
    runner = CliRunner()
    result = runner.invoke(app, ["collect", "--env", "household", "--omit-actions", "fly"])
    assert result.exit_code != 0 and "unknown actions: fly" in result.output
    result = runner.invoke(app, ["collect", "--env", "household", "-o", str(tmp_path / "no" / "x.jsonl")])
    assert result.exit_code != 0 and "does not exist" in result.output


def test_export_rules_cli_writes_valid_rules(tmp_path):
    from nesyc_cli.asp import load_rule_file

    out = tmp_path / "household.lp"
    result = CliRunner().invoke(app, ["export-rules", "--env", "household", "-o", str(out)])
    assert result.exit_code == 0, result.output
    assert out.read_text() == (ROOT / "rules" / "household.lp").read_text()
    assert load_rule_file(str(out)).rules
