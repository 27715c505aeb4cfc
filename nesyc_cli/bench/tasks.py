"""The paper's Table 1 laid out for our environments: methods × settings, SR/GC/Step ± std over seeds."""

from __future__ import annotations

import functools
import json
import tempfile
from collections.abc import Callable, Sequence
from pathlib import Path

from nesyc_cli.bench.charts import markdown_table, mean_std, method_grid, sr_panels
from nesyc_cli.bench.sweep import Cell, Executor, SweepStats, run_sweep
from nesyc_cli.vocabulary import Method, Observability

# the methods given expert knowledge; on a noisy or imperfect seed set it is of matching quality (Table 2)
EXPERT_METHODS = (Method.CLMASP, Method.AUTOGEN, Method.PROGPROMPT)
METRICS = (("sr", "SR"), ("gc", "GC"), ("step", "Step"))
STEP_LEGEND = (
    "SR: episodes whose goal holds (%); GC: goal conditions met (%); Step: the share of the reference "
    "action sequence matched from the start, as the paper defines it, where under partial observability "
    "a search step that is not the reference's next action is passed over (%); mean ± std over seeds."
)


def run_table(
    envs: Sequence[str],
    settings: Sequence[str],
    methods: Sequence[str],
    episodes: int,
    seeds: int,
    seed: int = 0,
    say: Callable[[str], None] | None = None,
    verbosity: int = 0,
    experiences: str = "complete",
    results: Path | None = None,
    executor: Executor | None = None,
    stats: SweepStats | None = None,
    llm: dict | None = None,
    observability: Sequence[str] = (Observability.FULL,),
) -> list[dict]:
    """One row per env, observability, setting and method, from a sweep cell per run seed (kept under
    `results`, so a rerun resumes); `say` gets a line per row, and the agent's lines up to `verbosity` (1: a line per
    episode, 2: every step) when the cells run in this process. `llm` (the `LLMConfig` fields model,
    api_base, use_cache, max_calls) is the model of the methods that act with one; only their cells
    carry it, so the others' cells stay as they were."""
    from nesyc_cli.agent.runner import check_observability, summarise
    from nesyc_cli.baselines import check_model, needs_model
    from nesyc_cli.bench.goal_parse import accuracy

    say = say or (lambda _m: None)
    for method in methods:
        check_model(method, llm)
    for env in envs:
        for view in observability:
            check_observability(env, view)
    grid = [
        (env, view, setting, method)
        for env in envs
        for view in observability
        for setting in settings
        for method in methods
    ]
    cells = [
        Cell(
            "tasks",
            cell_params(env, setting, method, episodes, s, experiences, view)
            | ({"llm": llm} if llm and needs_model(method) else {}),
        )
        for env, view, setting, method in grid
        for s in range(seed, seed + seeds)
    ]
    function = functools.partial(task_cell, verbosity=verbosity) if verbosity else task_cell
    with tempfile.TemporaryDirectory() as scratch:
        done = run_sweep(cells, function, results or Path(scratch), executor or Executor(), stats)
    rows = []
    for env in envs:
        goal_parse = {part: {k: r[k] for k in ("accuracy", "total")} for part, r in accuracy(env).items()}
        say(f"== {env}: goal parse {describe_goal_parse(goal_parse)}")
        for view, setting, method in [(v, s, m) for e, v, s, m in grid if e == env]:
            row_key = (env, str(view), str(setting), str(method))
            mine = [r for c, r in zip(cells, done, strict=True) if _row_key(c.params) == row_key]
            merged = [{**m, "seed_group": g} for g, r in enumerate(mine) for m in r["episodes"]]
            row = summarise(env, setting, method, list(range(seed, seed + seeds)), merged)
            row |= {"observability": str(view), "experiences": experiences, "goal_parse": goal_parse}
            rows.append(row)
            say(
                f"== {env} / {view} / {setting} / {method}: SR {row['sr']['mean']:.1f}±{row['sr']['std']:.1f}  "
                f"GC {row['gc']['mean']:.1f}  Step {row['step']['mean']:.1f}  refinements "
                f"{row['refinements']}  bite rate {row['bite_rate']:.2f}"
            )
    return rows


def cell_params(
    env: str,
    setting: str,
    method: str,
    episodes: int,
    seed: int,
    experiences: str,
    observability: str = Observability.FULL,
) -> dict:
    return {
        "env": env,
        "setting": str(setting),
        "method": str(method),
        "experiences": experiences,
        "episodes": episodes,
        "seed": seed,
        "observability": str(observability),
    }


def _row_key(params: dict) -> tuple[str, str, str, str]:
    return params["env"], params["observability"], params["setting"], params["method"]


def task_cell(params: dict, verbosity: int = 0) -> dict:
    """One method's run under one seed: its episodes' metrics and the rule file it ended with."""
    from nesyc_cli.agent.agent import AgentConfig, Reporter
    from nesyc_cli.agent.runner import RunConfig, run
    from nesyc_cli.bench.robustness import experience_file, expert_rules_of_quality
    from nesyc_cli.console import info

    env, quality, seed = params["env"], params["experiences"], params["seed"]
    with tempfile.TemporaryDirectory() as scratch:
        rules = None
        if params["method"] in EXPERT_METHODS and quality != "complete":
            rules = str(Path(scratch) / "expert.lp")
            Path(rules).write_text(expert_rules_of_quality(env, quality, seed), encoding="utf-8")
        config = RunConfig(
            env,
            params["setting"],
            params["episodes"],
            seed,
            1,
            experiences=experience_file(env, quality),
            rules=rules,
            agent=AgentConfig(method=params["method"]),
            observability=params["observability"],
        )
        client = None
        if "llm" in params:
            from nesyc_cli.llm import Client, LLMConfig

            client = Client(LLMConfig(**params["llm"]))
        report = run(config, Reporter(info, verbosity) if verbosity else Reporter(), client)
    return {"episodes": [r.metrics() for r in report.episodes], "final_rules": report.final_rule_file}


def describe_goal_parse(goal_parse: dict) -> str:
    """`held-out 1.000 (574), train 1.000 (328)`, or that the env has no paraphrase bank."""
    parts = [
        f"{part.replace('_', '-')} {r['accuracy']:.3f} ({r['total']})"
        for part, r in goal_parse.items()
        if r["total"]
    ]
    return ", ".join(reversed(parts)) or "(no paraphrase bank)"


def _sections(rows: list[dict]) -> dict[tuple[str, str], list[dict]]:
    """The rows of each env and observability, in order; rows from before observability was a key are
    full observability's."""
    out: dict[tuple[str, str], list[dict]] = {}
    for r in rows:
        out.setdefault((r["env"], r.get("observability", Observability.FULL)), []).append(r)
    return out


def markdown(rows: list[dict]) -> str:
    out = []
    for (env, view), section in _sections(rows).items():
        settings = list(dict.fromkeys(r["setting"] for r in section))
        out.append(f"### {env}, {view} observability\n")
        header = ["Method"] + [f"{s} {label}" for s in settings for _, label in METRICS]
        out += markdown_table(header, method_grid(section, settings, _cells))
        out.append(f"\n{STEP_LEGEND}")
        goal_parse = next((r["goal_parse"] for r in section if "goal_parse" in r), None)
        if goal_parse:
            out.append(f"\nGoal-parse accuracy (offline, exact goal): {describe_goal_parse(goal_parse)}")
        out.append("")
        bites = [f"{r['setting']} {r['method']} {r['bite_rate']:.2f}" for r in section if "bite_rate" in r]
        if bites:
            out.append(
                "Bite rate (share of episodes where a rule shift broke the fixed-rule plan): "
                + ", ".join(bites)
            )
            out.append("")
    return "\n".join(out)


def _cells(rows: list[dict], setting) -> list[str]:
    row = next((r for r in rows if r["setting"] == setting), None)
    return [mean_std(row, k) for k, _ in METRICS]


def chart(rows: list[dict], path: Path) -> None:
    sr_panels(
        {f"{env}, {view} observability": s for (env, view), s in _sections(rows).items()}, "setting", path
    )


def save(rows: list[dict], directory: Path) -> list[Path]:
    directory.mkdir(parents=True, exist_ok=True)
    paths = [directory / "table1.json", directory / "table1.md", directory / "table1.png"]
    paths[0].write_text(json.dumps(rows, indent=1) + "\n")
    paths[1].write_text(markdown(rows))
    chart(rows, paths[2])
    return paths
