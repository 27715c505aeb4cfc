"""Speed benchmarks: each returns plain data; `nesyc bench speed` prints them."""

from __future__ import annotations

import random
import resource
import statistics
import subprocess
import sys
import time
from collections.abc import Callable, Iterator, Sequence
from functools import partial
from typing import TypeVar

from nesyc_cli.formats.records import Example

T = TypeVar("T")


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


def cpu_seconds() -> float:
    """CPU time of this process and of its finished children (batch solving runs in forked children)."""
    own, children = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime


def _timed(work: Callable[[], T]) -> tuple[T, float, float]:
    """work's result, wall seconds and CPU seconds."""
    wall, cpu = time.perf_counter(), cpu_seconds()
    result = work()
    return result, time.perf_counter() - wall, cpu_seconds() - cpu


def scoring_speed(
    n_examples: int = 2000,
    n_rules: int = 40,
    exact_examples: int | None = None,
    seed: int = 0,
    rounds: int = 2,
) -> dict:
    """Batch scoring (one ground and solve) against one clingo solve per example, on the same data.

    The two sides alternate (batch, exact, batch, exact, ...) so that a change in the machine's load
    falls on both; each side reports the median of its rounds, in wall and CPU seconds."""
    from nesyc_cli import asp, scoring

    text, examples = synthetic_domain(n_examples, n_rules, seed)
    program = asp.load_rules(text, "<synthetic>")
    sample = examples[: exact_examples or n_examples]
    sides: dict[str, Callable[[], list]] = {
        "batch": lambda: scoring.evaluate(program, scoring.ExampleSet(examples)),
        "exact": lambda: scoring.evaluate(program, scoring.ExampleSet(sample), exact=True),
    }
    runs: dict[str, list[tuple[float, float]]] = {"batch": [], "exact": []}
    answers = {}
    for _ in range(rounds):
        for side, work in sides.items():
            answers[side], wall_seconds, spent = _timed(work)
            runs[side].append((wall_seconds, spent))
    agree = sum(a.admitted == b.admitted for a, b in zip(answers["batch"], answers["exact"], strict=False))
    rules = len(program.rules)
    wall = {side: statistics.median(w for w, _ in runs[side]) for side in runs}
    cpu = {side: statistics.median(c for _, c in runs[side]) for side in runs}
    pairs = {"batch": rules * len(examples), "exact": rules * len(sample)}
    return {
        "examples": len(examples),
        "rules": rules,
        "rounds": rounds,
        "batch_seconds": round(wall["batch"], 4),
        "batch_cpu_seconds": round(cpu["batch"], 4),
        "exact_examples": len(sample),
        "exact_seconds": round(wall["exact"], 4),
        "exact_cpu_seconds": round(cpu["exact"], 4),
        "batch_pairs_per_s": round(pairs["batch"] / cpu["batch"]),
        "exact_pairs_per_s": round(pairs["exact"] / cpu["exact"]),
        "ratio": round(pairs["batch"] / cpu["batch"] / (pairs["exact"] / cpu["exact"]), 1),
        "ratio_wall": round(pairs["batch"] / wall["batch"] / (pairs["exact"] / wall["exact"]), 1),
        "agreement": agree / len(sample),
    }


def induction_speed(seed: int = 0) -> dict:
    """Wall and CPU seconds to induce rules from each shipped seed set (parse with the facts backend,
    then induce)."""
    from nesyc_cli.data import data_path
    from nesyc_cli.formats.records import read_episodes
    from nesyc_cli.induction import InductionConfig, induce
    from nesyc_cli.parsers import parse_episodes

    out = {}
    for path in sorted(data_path("experiences").glob("*.jsonl")):
        examples = parse_episodes(read_episodes(str(path)), "facts", source_file=str(path))
        result, wall, cpu = _timed(partial(induce, examples, InductionConfig(seed=seed)))
        out[path.stem] = {
            "examples": len(examples),
            "rules": len(result.rules),
            "seconds": round(wall, 3),
            "cpu_seconds": round(cpu, 3),
        }
    return out


SCALE_ENVS = ("household", "virtualhome")
SCALE_EPISODES = (5, 10, 20, 40, 80)
SCALE_COLLECT = {"fail_rate": 0.6, "explore": 0.3}  # as the shipped complete seed sets


def induction_scale(
    envs: Sequence[str] = SCALE_ENVS, episodes: Sequence[int] = SCALE_EPISODES, seed: int = 0
) -> dict:
    """`nesyc induce` on growing collected sets (`scaling.curve`): CPU seconds, wall seconds and peak MB
    per point, each in a fresh process, and the exponent of CPU time against examples."""
    from nesyc_cli.bench.scaling import curve
    from nesyc_cli.envs.collect import collect
    from nesyc_cli.parsers import parse_episodes

    def collected(env: str) -> Iterator[tuple[dict, list[Example]]]:
        for n in episodes:
            runs = collect(env, episodes=n, seed=seed, **SCALE_COLLECT)  # type: ignore[arg-type]
            yield {"episodes": n}, parse_episodes(runs, "facts", None, f"<{env}, {n} episodes>")

    return {
        "collect": {**SCALE_COLLECT, "seed": seed},
        "envs": {env: curve(collected(env), seed) for env in envs},
    }


def env_speed(seed: int = 0, steps: int = 2000) -> dict:
    from nesyc_cli.bench.envs import env_steps_per_second

    return {
        name: round(env_steps_per_second(name, steps=steps, seed=seed))
        for name in ("household", "virtualhome", "crafting")
    }


STARTUP_RUNS = 11  # fresh processes per command; the median is reported
STARTUP_TARGET_MS = 100


def help_commands() -> list[tuple[str, ...]]:
    """Every command and bench subcommand, as the CLI lists them."""
    import typer.main

    from nesyc_cli.cli import app

    def walk(group, prefix: tuple[str, ...]) -> Iterator[tuple[str, ...]]:
        for name in group.list_commands(None):
            yield (*prefix, name)
            sub = group.get_command(None, name)
            if hasattr(sub, "list_commands"):
                yield from walk(sub, (*prefix, name))

    return list(walk(typer.main.get_command(app), ()))


def startup_speed(runs: int = STARTUP_RUNS, commands: Sequence[tuple[str, ...]] | None = None) -> dict:
    """Median wall and CPU milliseconds of `nesyc ... --help` in a fresh Python for each command (the
    top level first), beside the floor: Python importing typer. The commands take turns, run by run,
    so a change in the machine's load falls on all alike."""
    paths = [(), *(help_commands() if commands is None else commands)]
    argvs = {
        "python -c 'import typer'": [sys.executable, "-c", "import typer"],
        **{
            " ".join(["nesyc", *p, "--help"]): [sys.executable, "-m", "nesyc_cli", *p, "--help"]
            for p in paths
        },
    }
    times: dict[str, list[tuple[float, float]]] = {name: [] for name in argvs}
    for _ in range(runs):
        for name, argv in argvs.items():
            times[name].append(_child_ms(argv))
    medians = {
        name: {"wall_ms": _median_ms(t[0] for t in ts), "cpu_ms": _median_ms(t[1] for t in ts)}
        for name, ts in times.items()
    }
    floor = medians.pop("python -c 'import typer'")
    slowest = max(medians, key=lambda name: medians[name]["wall_ms"])
    return {
        "runs": runs,
        "target_ms": STARTUP_TARGET_MS,
        "floor": floor,
        "commands": [{"command": name, **m} for name, m in medians.items()],
        "slowest": slowest,
        "under_target": sum(m["wall_ms"] < STARTUP_TARGET_MS for m in medians.values()),
    }


def _child_ms(argv: list[str]) -> tuple[float, float]:
    """Wall and CPU milliseconds of one child process, run to its end with its output dropped."""
    before, wall = resource.getrusage(resource.RUSAGE_CHILDREN), time.perf_counter()
    subprocess.run(argv, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=True)
    wall, after = time.perf_counter() - wall, resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = after.ru_utime + after.ru_stime - before.ru_utime - before.ru_stime
    return wall * 1000, cpu * 1000


def _median_ms(values: Iterator[float]) -> float:
    return round(statistics.median(values), 1)
