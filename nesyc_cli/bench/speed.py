"""Speed benchmarks: each returns plain data; `nesyc bench speed` prints them."""

from __future__ import annotations

import random
import time

from nesyc_cli.formats.records import Example


def synthetic_domain(n_examples: int, n_rules: int, seed: int = 0) -> tuple[str, list[Example]]:
    """Random transitions and random precondition/effect rules over a made-up vocabulary."""
    rng = random.Random(seed)
    objects = [f"o{i}" for i in range(30)]
    actions = [f"a{i}" for i in range(5)]
    unary, binary, statics = (
        [f"p{i}" for i in range(4)],
        [f"q{i}" for i in range(4)],
        [f"s{i}" for i in range(4)],
    )
    rules: list[str] = []
    while len(rules) < n_rules:
        act = rng.choice(actions)
        neg = "not " if rng.random() < 0.5 else ""
        kind = rng.random()
        if kind < 0.3:
            body = f"{neg}holds({rng.choice(unary)}({rng.choice('XY')}),T)"
        elif kind < 0.6:
            body = f"{neg}holds({rng.choice(binary)}(X,Y),T)"
        elif kind < 0.8:
            body = f"{neg}{rng.choice(statics)}({rng.choice('XY')})"
        else:
            body = f"holds({rng.choice(binary)}(X,Z),T), Z != Y"
        rules.append(f":- action({act}(X,Y),T), {body}.")
        if rng.random() < 0.2:
            rules.append(f"holds({rng.choice(unary)}(X),T+1) :- action({act}(X,Y),T).")
    examples = []
    for i in range(n_examples):
        state = sorted(
            {f"{rng.choice(unary)}({rng.choice(objects)})" for _ in range(12)}
            | {f"{rng.choice(binary)}({rng.choice(objects)},{rng.choice(objects)})" for _ in range(12)}
        )
        static = sorted({f"{rng.choice(statics)}({rng.choice(objects)})" for _ in range(10)})
        action = f"{rng.choice(actions)}({rng.choice(objects)},{rng.choice(objects)})"
        examples.append(
            Example(
                id=f"syn#{i}",
                label=rng.randint(0, 1),
                action=action,
                state=state,
                statics=static,
                next_state=state,
            )
        )
    return "\n".join(rules[:n_rules]) + "\n", examples


def scoring_speed(
    n_examples: int = 2000, n_rules: int = 40, exact_examples: int | None = None, seed: int = 0
) -> dict:
    """Batch scoring (one ground and solve) against one clingo solve per example, on the same data."""
    from nesyc_cli import asp, scoring

    text, examples = synthetic_domain(n_examples, n_rules, seed)
    program = asp.load_rules(text, "<synthetic>")
    started = time.perf_counter()
    batch = scoring.evaluate(program, scoring.ExampleSet(examples))
    batch_seconds = time.perf_counter() - started
    sample = examples[: exact_examples or n_examples]
    started = time.perf_counter()
    exact = scoring.evaluate(program, scoring.ExampleSet(sample), exact=True)
    exact_seconds = time.perf_counter() - started
    agree = sum(a.admitted == b.admitted for a, b in zip(batch, exact, strict=False))
    rules = len(program.rules)
    batch_rate = rules * len(examples) / batch_seconds
    exact_rate = rules * len(sample) / exact_seconds
    return {
        "examples": len(examples),
        "rules": rules,
        "batch_seconds": round(batch_seconds, 4),
        "exact_examples": len(sample),
        "exact_seconds": round(exact_seconds, 4),
        "batch_pairs_per_s": round(batch_rate),
        "exact_pairs_per_s": round(exact_rate),
        "ratio": round(batch_rate / exact_rate, 1),
        "agreement": agree / len(sample),
    }


def induction_speed(seed: int = 0) -> dict:
    """Seconds to induce rules from each shipped seed set (parse with the facts backend, then induce)."""
    from nesyc_cli.data import data_path
    from nesyc_cli.formats.records import read_episodes
    from nesyc_cli.induction import InductionConfig, induce
    from nesyc_cli.parsers import parse_episodes

    out = {}
    for path in sorted(data_path("experiences").glob("*.jsonl")):
        examples = parse_episodes(read_episodes(str(path)), "facts", source_file=str(path))
        started = time.perf_counter()
        result = induce(examples, InductionConfig(seed=seed))
        out[path.stem] = {
            "examples": len(examples),
            "rules": len(result.rules),
            "seconds": round(time.perf_counter() - started, 3),
        }
    return out


def env_speed(seed: int = 0, steps: int = 2000) -> dict:
    from nesyc_cli.bench.envs import env_steps_per_second

    return {
        name: round(env_steps_per_second(name, steps=steps, seed=seed))
        for name in ("household", "virtualhome", "crafting")
    }
