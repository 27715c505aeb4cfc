"""Benchmarks. `nesyc bench speed` runs the entries of SPEED_ENTRIES; `nesyc bench tasks` lays out Table 1;
`nesyc bench learning` draws learning curves (LearningOptions).

Each entry measures one thing (data, for the JSON line) and says it for a human (lines for stderr). The
measuring modules are imported only when an entry runs, so listing the entries is cheap.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

# the domains of bench/problems.py's SUITE, named here so that the CLI need not import the generators
PLANNING_DOMAINS = ("blocksworld", "gripper", "logistics", "miconic", "sokoban", "household")


@dataclass(frozen=True)
class SpeedOptions:
    examples: int = 2000  # generated examples for the scoring entry
    rules: int = 40  # generated rules for the scoring entry
    seed: int = 0
    plan_timeout: float = 10.0  # CPU seconds per problem and planner for the planning-scale entry
    mode: str = "auto"  # nesyc's planning mode in the planning-scale entry (planner.MODES)
    baseline: bool = False  # planning-scale: also nesyc without its mutexes, in the same run


# (collect's noise kind, share of steps): flipped affordance labels, and perception's two errors
NOISES = {
    "clean": ("flip", 0.0),
    "flipped": ("flip", 0.1),
    "next-state": ("next-state", 0.1),
    "missing-fact": ("missing-fact", 0.1),
}


@dataclass(frozen=True)
class LearningOptions:
    """`nesyc bench learning` (bench/learning.py): learning curves on the STRIPS domains of envs/strips."""

    domains: tuple[str, ...] = ()  # empty: every shipped domain
    counts: tuple[int, ...] = (1, 2, 5, 10)
    noises: tuple[str, ...] = tuple(NOISES)
    seed: int = 0
    # collect's chance per step of a random applicable action, in training only: an expert that always
    # takes its plan's steps in one order leaves habits that no offline learner can tell from
    # preconditions (collect's own default stays 0)
    wander: float = 0.5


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
        f"one solve per example {r['exact_pairs_per_s']:,} pairs/s (CPU), ratio {r['ratio']}x CPU, "
        f"{r['ratio_wall']}x wall (median of {r['rounds']} alternating rounds; batch "
        f"{r['batch_cpu_seconds']:.3f} s CPU {r['batch_seconds']:.3f} s wall; agreement {r['agreement']:.3f})"
    ]


def _induction(options: SpeedOptions) -> dict:
    from nesyc_cli.bench import speed

    return {"seed_sets": speed.induction_speed(options.seed)}


def _describe_induction(r: dict, verbose: int) -> list[str]:
    return [
        f"induction: {name}: {row['examples']} examples -> {row['rules']} rules in {row['cpu_seconds']:.2f} s "
        f"CPU, {row['seconds']:.2f} s wall"
        for name, row in r["seed_sets"].items()
    ]


def _scale(options: SpeedOptions) -> dict:
    from nesyc_cli.bench import speed

    return speed.induction_scale(seed=options.seed)


def _describe_scale(r: dict, verbose: int) -> list[str]:
    lines = []
    for env, curve in r["envs"].items():
        points = ", ".join(
            f"{p['episodes']} ep/{p['examples']} ex {p['cpu_seconds']:.2f} s {p['peak_mb']:.0f} MB"
            for p in curve["points"]
        )
        lines.append(f"induction scale: {env}: {points}; CPU grows as examples^{curve['exponent']}")
    return lines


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


def _planning_scale(options: SpeedOptions) -> dict:
    from nesyc_cli.bench.planning import bench_scale

    return bench_scale(
        seed=options.seed, timeout=options.plan_timeout, mode=options.mode, baseline=options.baseline
    )


def _planning_table(options: SpeedOptions) -> dict:
    from nesyc_cli.bench import problems
    from nesyc_cli.bench.planning import bench_scale

    result = bench_scale(
        timeout=options.plan_timeout, mode=options.mode, baseline=options.baseline, chosen=problems.table()
    )
    return {"issue": 17, **result}


def _cell(row: dict, planner: str) -> str:
    cell = row.get(planner)
    if cell is None:
        return f"{planner}: -"
    if cell["status"] != "found":
        proved = f", none up to horizon {cell['horizon']}" if "horizon" in cell else ""
        return f"{planner}: {cell['status']} ({cell['cpu_s']:.2f} s{proved})"
    label = "" if cell["optimal"] else ", not proved shortest"
    return f"{planner}: {cell['length']} steps{label} in {cell['cpu_s']:.2f} s"


def _describe_planning_scale(r: dict, verbose: int) -> list[str]:
    from nesyc_cli.bench.planning import BASELINE, COLUMNS

    title = f"issue #{r['issue']}'s table problems" if "issue" in r else "planning at scale"
    lines = [f"{title} (CPU seconds, limit {r['timeout_s']:g} s CPU, nesyc {r['mode']}):"]
    for name, s in r["summary"].items():
        lines.append(f"  {name}: solved {s['solved']}/{s['ran']}, median {s['median_cpu_s']:.3f} s")
    for row in r["problems"]:
        cells = "; ".join(_cell(row, p) for p in COLUMNS if p != BASELINE or p in row)
        name = f"{row['label']}: " if "label" in row else ""
        lines.append(f"  {name}{row['domain']} {row['size']} ({row['objects']} objects): {cells}")
    if verbose:  # the same table as `bench scaling`'s planning_scaling.md
        from nesyc_cli.bench.planning import curve_rows, curves_markdown

        lines += curves_markdown(curve_rows(r)).splitlines()
    return lines


def _tabletop(options: SpeedOptions) -> dict:
    from nesyc_cli.bench.tabletop import bench

    return bench(seed=options.seed)


def _describe_tabletop(r: dict, verbose: int) -> list[str]:
    runs = r["pick_and_place_runs"]
    lines = [
        f"tabletop: {r['sim_steps_per_s']:,} sim steps/s wall, {r['sim_steps_per_cpu_s']:,} per CPU s; "
        f"pick-and-place median {r['pick_and_place_s']:.3f} s wall, {r['pick_and_place_cpu_s']:.3f} s CPU "
        f"(max {r['pick_and_place_cpu_max_s']:.3f}; {r['pick_and_place_under_target']}/{len(runs)} under "
        f"{r['pick_and_place_target_s']:g} s CPU)",
        "  skills (wall/CPU s): "
        + ", ".join(
            f"{k} {v:.3f}/{r['cpu_seconds_per_skill'][k]:.3f}" for k, v in r["seconds_per_skill"].items()
        ),
    ]
    if verbose:
        lines += [
            f"  seed {x['seed']} {x['object']}: {x['wall_s']:.3f} s wall, {x['cpu_s']:.3f} s CPU, "
            f"{x['sim_steps']} sim steps, {'ok' if x['succeeded'] else 'FAILED'}"
            for x in runs
        ]
    return lines


def _startup(options: SpeedOptions) -> dict:
    from nesyc_cli.bench import speed

    return speed.startup_speed()


def _describe_startup(r: dict, verbose: int) -> list[str]:
    floor = r["floor"]
    return [
        f"start-up (median of {r['runs']} fresh processes, wall/CPU ms): {r['under_target']}/"
        f"{len(r['commands'])} --help under {r['target_ms']} ms wall, slowest {r['slowest']}; floor "
        f"(python -c 'import typer') {floor['wall_ms']}/{floor['cpu_ms']}",
        *(f"  {c['command']}: {c['wall_ms']}/{c['cpu_ms']}" for c in r["commands"]),
    ]


SPEED_ENTRIES: dict[str, SpeedEntry] = {
    "scoring": SpeedEntry(_scoring, _describe_scoring),
    "induction": SpeedEntry(_induction, _describe_induction),
    "scale": SpeedEntry(_scale, _describe_scale),
    "envs": SpeedEntry(_envs, _describe_envs),
    "planning": SpeedEntry(_planning, _describe_planning),
    "planning-scale": SpeedEntry(_planning_scale, _describe_planning_scale),
    "planning-table": SpeedEntry(_planning_table, _describe_planning_scale),
    "tabletop": SpeedEntry(_tabletop, _describe_tabletop),
    "startup": SpeedEntry(_startup, _describe_startup),
}
# entries that run only when named with --only: they take minutes
OPT_IN_ENTRIES = ("planning-table",)


def chosen_entries(only: Sequence[str]) -> list[str]:
    """The entries `bench speed --only` names, in SPEED_ENTRIES' order; without any, all but the opt-in."""
    return [name for name in SPEED_ENTRIES if name in only or not only and name not in OPT_IN_ENTRIES]
