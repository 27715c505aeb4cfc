"""Benchmarks. `nesyc bench speed` runs the entries of SPEED_ENTRIES; `nesyc bench tasks` lays out Table 1;
`nesyc bench learning` draws learning curves (LearningOptions).

Each entry measures one thing (data, for the JSON line) and says it for a human (lines for stderr). The
measuring modules are imported only when an entry runs, so listing the entries is cheap.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass


@dataclass(frozen=True)
class SpeedOptions:
    examples: int = 2000  # generated examples for the scoring entry
    rules: int = 40  # generated rules for the scoring entry
    seed: int = 0


NOISES = {"clean": 0.0, "flipped": 0.1}  # share of affordance labels flipped


@dataclass(frozen=True)
class LearningOptions:
    """`nesyc bench learning` (bench/learning.py): learning curves on the STRIPS domains of envs/strips."""

    domains: tuple[str, ...] = ()  # empty: every shipped domain
    counts: tuple[int, ...] = (1, 2, 5, 10)
    noises: tuple[str, ...] = tuple(NOISES)
    seed: int = 0


@dataclass(frozen=True)
class SpeedEntry:
    measure: Callable[[SpeedOptions], dict]
    describe: Callable[[dict, int], list[str]]  # the result and the verbosity


def _scoring(options: SpeedOptions) -> dict:
    from nesyc_cli.bench import speed

    return speed.scoring_speed(options.examples, options.rules, seed=options.seed)


def _describe_scoring(r: dict, verbose: int) -> list[str]:
    return [
        f"scoring: {r['rules']} rules x {r['examples']} examples: batch {r['batch_pairs_per_s']:,} pairs/s, "
        f"one solve per example {r['exact_pairs_per_s']:,} pairs/s, ratio {r['ratio']}x "
        f"(agreement {r['agreement']:.3f})"
    ]


def _induction(options: SpeedOptions) -> dict:
    from nesyc_cli.bench import speed

    return {"seed_sets": speed.induction_speed(options.seed)}


def _describe_induction(r: dict, verbose: int) -> list[str]:
    return [
        f"induction: {name}: {row['examples']} examples -> {row['rules']} rules in {row['seconds']:.2f} s"
        for name, row in r["seed_sets"].items()
    ]


def _envs(options: SpeedOptions) -> dict:
    from nesyc_cli.bench import speed

    return {"steps_per_s": speed.env_speed(options.seed)}


def _describe_envs(r: dict, verbose: int) -> list[str]:
    return ["env steps/s: " + ", ".join(f"{k} {v:,}" for k, v in r["steps_per_s"].items())]


def _planning(options: SpeedOptions) -> dict:
    from nesyc_cli.bench.planning import bench_planning

    return bench_planning(seed=options.seed)


def _describe_planning(r: dict, verbose: int) -> list[str]:
    tasks = [
        f"  {t['task']} ({t['domain']}): {t['length']} steps in {t['seconds'] * 1000:.1f} ms; reference "
        f"{t.get('reference_length')} steps in {t.get('reference_seconds', 0) * 1000:.1f} ms"
        for t in r["per_task"]
    ]
    return [
        f"planning: {r['solved']}/{r['tasks']} tasks, nesyc median {r['nesyc']['median_s'] * 1000:.1f} ms "
        f"p95 {r['nesyc']['p95_s'] * 1000:.1f} ms; {r['reference']['planner']} median "
        f"{r['reference']['median_s'] * 1000:.1f} ms; ratio (reference/nesyc) {r['ratio']} median, "
        f"{r['ratio_p95']} p95; same plan length {r['same_length']}/{r['tasks']}",
        *(tasks if verbose else []),
    ]


def _tabletop(options: SpeedOptions) -> dict:
    from nesyc_cli.bench.tabletop import bench

    return bench(seed=options.seed)


def _describe_tabletop(r: dict, verbose: int) -> list[str]:
    return [
        f"tabletop: {r['sim_steps_per_s']:,} sim steps/s; pick-and-place {r['pick_and_place_s']:.3f} s; "
        + ", ".join(f"{k} {v:.3f} s" for k, v in r["seconds_per_skill"].items())
    ]


SPEED_ENTRIES: dict[str, SpeedEntry] = {
    "scoring": SpeedEntry(_scoring, _describe_scoring),
    "induction": SpeedEntry(_induction, _describe_induction),
    "envs": SpeedEntry(_envs, _describe_envs),
    "planning": SpeedEntry(_planning, _describe_planning),
    "tabletop": SpeedEntry(_tabletop, _describe_tabletop),
}
