"""Learning curves: applicability quality against the number of trajectories, on classic STRIPS domains.

Each domain under `envs/strips/` has a domain file and two problems. Rules are learned from the
exploring expert's first n trajectories on `problem.pddl` (clean, or with a share of labels flipped) and
scored on held-out states exhaustively: every typed action in every state of episodes collected with
another seed, labelled by the simulator, on the same problem and on `problem2.pddl` (other objects,
other counts).
"""

from __future__ import annotations

import itertools
from collections.abc import Callable, Sequence

from nesyc_cli import asp, scoring
from nesyc_cli.bench import NOISES, LearningOptions
from nesyc_cli.bench.charts import markdown_table
from nesyc_cli.data import data_path
from nesyc_cli.formats.records import Example

FAIL_RATE = 0.3
HELD_OUT_SEED = 100
HELD_OUT_EPISODES = 3
MAX_HELD_OUT_STATES = 12


def strips_domains() -> list[str]:
    root = data_path("envs", "strips")
    return sorted(p.name for p in root.iterdir() if (p / "domain.pddl").is_file())


def env_name(domain: str, problem: str = "problem.pddl") -> str:
    folder = data_path("envs", "strips", domain)
    return f"pddl:{folder / 'domain.pddl'}:{folder / problem}"


def held_out(env: str, seed: int = HELD_OUT_SEED) -> list[Example]:
    """Every typed action over the problem's objects, in the states of episodes collected with `seed`,
    labelled by the simulator."""
    from nesyc_cli.envs import make_env
    from nesyc_cli.envs.collect import collect

    made = make_env(env)
    made.reset(seed=seed)
    task = made.unwrapped.task
    episodes = collect(env, episodes=HELD_OUT_EPISODES, seed=seed, fail_rate=FAIL_RATE)
    states = sorted({tuple(s.state or ()) for e in episodes for s in e.trajectory})
    states = states[:: max(1, len(states) // MAX_HELD_OUT_STATES)][:MAX_HELD_OUT_STATES]
    statics = sorted(task.statics)
    out = []
    for s_index, state in enumerate(states):
        ids = task.state_of(state)
        for name in task.agent_actions:
            params = task.domain.schemas[name].params
            for args in itertools.product(*(task.objects_of(t) for _, t in params)):
                atom = f"{name}({','.join(args)})" if args else name
                ground = task.actions.get(atom)
                label = int(ground is not None and task.applicable(ground, ids))
                out.append(Example(f"{s_index}:{atom}", label, atom, list(state), statics))
    made.close()
    return out


def precision_recall(program: asp.Program, examples: Sequence[Example]) -> tuple[float, float]:
    results = scoring.evaluate(program, scoring.ExampleSet(list(examples)))
    pairs = list(zip(examples, results, strict=True))
    tp = sum(bool(e.label) and r.admitted for e, r in pairs)
    fp = sum(not e.label and r.admitted for e, r in pairs)
    fn = sum(bool(e.label) and not r.admitted for e, r in pairs)
    return (tp / (tp + fp) if tp + fp else 1.0), (tp / (tp + fn) if tp + fn else 1.0)


def learn(
    env: str, trajectories: int, noise: tuple[str, float], seed: int, wander: float = 0.0
) -> tuple[asp.Program, int]:
    """Rules learned from the first `trajectories` episodes, with `noise` (kind, share) and `wander` as
    collect makes them, and the number of transitions they hold."""
    from nesyc_cli.envs.collect import collect
    from nesyc_cli.induction import InductionConfig, induce, render
    from nesyc_cli.parsers import parse_episodes

    kind, share = noise
    episodes = collect(
        env,
        episodes=trajectories,
        seed=seed,
        fail_rate=FAIL_RATE,
        noise=share,
        noise_kind=kind,
        wander=wander,
    )
    examples = parse_episodes(episodes, "facts")
    result = induce(examples, InductionConfig(seed=seed))
    return asp.load_rules(render(result)), len(examples)


def learning_curves(options: LearningOptions, say: Callable[[str], None] = lambda _m: None) -> dict:
    """Per domain, trajectory count and noise: precision and recall on the same and on the other problem."""
    domains = list(options.domains) or strips_domains()
    rows = []
    for domain in domains:
        same, other = env_name(domain), env_name(domain, "problem2.pddl")
        tests = {"same": held_out(same), "other": held_out(other)}
        for noise_name in options.noises:
            for count in options.counts:
                program, transitions = learn(same, count, NOISES[noise_name], options.seed, options.wander)
                row = {
                    "domain": domain,
                    "noise": noise_name,
                    "trajectories": count,
                    "transitions": transitions,
                }
                for where, examples in tests.items():
                    p, r = precision_recall(program, examples)
                    row[f"{where}_precision"], row[f"{where}_recall"] = round(p, 4), round(r, 4)
                say(
                    f"{domain} {noise_name} n={count}: P {row['same_precision']:.3f} R {row['same_recall']:.3f}"
                    f" (other problem P {row['other_precision']:.3f} R {row['other_recall']:.3f})"
                )
                rows.append(row)
    return {"domains": domains, "rows": rows, "mean": _means(rows)}


def _means(rows: list[dict]) -> list[dict]:
    out = []
    keys = sorted({(r["noise"], r["trajectories"]) for r in rows}, key=lambda k: (k[0], k[1]))
    for noise, count in keys:
        group = [r for r in rows if r["noise"] == noise and r["trajectories"] == count]
        mean = {"noise": noise, "trajectories": count}
        for field in ("same_precision", "same_recall", "other_precision", "other_recall"):
            mean[field] = round(sum(r[field] for r in group) / len(group), 4)
        out.append(mean)
    return out


def table(result: dict) -> list[str]:
    """The mean learning curve as markdown lines."""
    fields = ("same_precision", "same_recall", "other_precision", "other_recall")
    return markdown_table(
        ["noise", "trajectories", "P (same)", "R (same)", "P (other)", "R (other)"],
        ([m["noise"], m["trajectories"], *(f"{m[f]:.3f}" for f in fields)] for m in result["mean"]),
    )
