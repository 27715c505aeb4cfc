"""The paper's Table 1 laid out for our environments: methods × settings, SR/GC/Step ± std over seeds."""

from __future__ import annotations

import json
from collections.abc import Callable, Sequence
from pathlib import Path

METRICS = (("sr", "SR"), ("gc", "GC"), ("step", "Step"))


def run_table(
    envs: Sequence[str],
    settings: Sequence[str],
    methods: Sequence[str],
    episodes: int,
    seeds: int,
    seed: int = 0,
    say: Callable[[str], None] | None = None,
    verbosity: int = 0,
    observability: str = "partial",
) -> list[dict]:
    """One run per env, setting and method; `say` gets a line per cell, and the agent's lines up to
    `verbosity` (1: a line per episode, 2: every step). Table 1 runs under partial observability, as
    the paper's POMDP; `observability="full"` shows the agent every fact."""
    from nesyc_cli.agent.agent import AgentConfig, Reporter
    from nesyc_cli.agent.runner import RunConfig, run
    from nesyc_cli.bench.goal_parse import accuracy

    say = say or (lambda _m: None)
    agent_says = Reporter(say, verbosity)
    rows = []
    for env in envs:
        goal_parse = {part: {k: r[k] for k in ("accuracy", "total")} for part, r in accuracy(env).items()}
        say(f"== {env}: goal parse {describe_goal_parse(goal_parse)}")
        for setting in settings:
            for method in methods:
                say(f"== {env} / {setting} / {method}")
                config = RunConfig(
                    env,
                    setting,
                    episodes,
                    seed,
                    seeds,
                    agent=AgentConfig(method=method),
                    observability=observability,
                )
                summary = run(config, agent_says).summary()
                rows.append({**summary, "observability": observability, "goal_parse": goal_parse})
                r = rows[-1]
                say(
                    f"   SR {r['sr']['mean']:.1f}±{r['sr']['std']:.1f}  GC {r['gc']['mean']:.1f}  "
                    f"Step {r['step']['mean']:.1f}  refinements {r['refinements']}  bite rate {r['bite_rate']:.2f}"
                )
    return rows


def describe_goal_parse(goal_parse: dict) -> str:
    """`held-out 1.000 (574), train 1.000 (328)`, or that the env has no paraphrase bank."""
    parts = [
        f"{part.replace('_', '-')} {r['accuracy']:.3f} ({r['total']})"
        for part, r in goal_parse.items()
        if r["total"]
    ]
    return ", ".join(reversed(parts)) or "(no paraphrase bank)"


def markdown(rows: list[dict]) -> str:
    out = []
    for env in dict.fromkeys(r["env"] for r in rows):
        settings = list(dict.fromkeys(r["setting"] for r in rows if r["env"] == env))
        observed = next((r.get("observability") for r in rows if r["env"] == env), None)
        out.append(f"### {env}" + (f" ({observed} observability)" if observed else "") + "\n")
        out.append(
            "| Method | " + " | ".join(f"{s} {label}" for s in settings for _, label in METRICS) + " |"
        )
        out.append("|---|" + "---|" * (len(settings) * len(METRICS)))
        for method in dict.fromkeys(r["method"] for r in rows if r["env"] == env):
            cells = []
            for s in settings:
                row = next(
                    (r for r in rows if (r["env"], r["setting"], r["method"]) == (env, s, method)), None
                )
                cells += [f"{row[k]['mean']:.1f} ± {row[k]['std']:.1f}" if row else "-" for k, _ in METRICS]
            out.append(f"| {method} | " + " | ".join(cells) + " |")
        out.append(
            "\nSR: episodes with every goal condition met; GC: the share of goal conditions met; Step: the "
            "share of the reference action sequence matched from the start (the paper's definition; the "
            "reference plan is the omniscient expert's, so searching lowers Step under partial observability)."
        )
        goal_parse = next((r["goal_parse"] for r in rows if r["env"] == env and "goal_parse" in r), None)
        if goal_parse:
            out.append(f"\nGoal-parse accuracy (offline, exact goal): {describe_goal_parse(goal_parse)}")
        out.append("")
        bites = [
            f"{r['setting']} {r['method']} {r['bite_rate']:.2f}"
            for r in rows
            if r["env"] == env and "bite_rate" in r
        ]
        if bites:
            out.append(
                "Bite rate (share of episodes where a rule shift broke the fixed-rule plan): "
                + ", ".join(bites)
            )
            out.append("")
    return "\n".join(out)


def chart(rows: list[dict], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    envs = list(dict.fromkeys(r["env"] for r in rows))
    fig, axes = plt.subplots(1, len(envs), figsize=(5 * len(envs), 3.6), squeeze=False)
    for ax, env in zip(axes[0], envs, strict=True):
        subset = [r for r in rows if r["env"] == env]
        settings = list(dict.fromkeys(r["setting"] for r in subset))
        methods = list(dict.fromkeys(r["method"] for r in subset))
        width = 0.8 / max(len(methods), 1)
        for i, method in enumerate(methods):
            values = [
                next((r["sr"]["mean"] for r in subset if (r["setting"], r["method"]) == (s, method)), 0)
                for s in settings
            ]
            errors = [
                next((r["sr"]["std"] for r in subset if (r["setting"], r["method"]) == (s, method)), 0)
                for s in settings
            ]
            ax.bar(
                [x + i * width for x in range(len(settings))],
                values,
                width,
                yerr=errors,
                label=method,
                capsize=3,
            )
        ax.set_xticks([x + width * (len(methods) - 1) / 2 for x in range(len(settings))], settings)
        ax.set_ylim(0, 100)
        ax.set_title(env)
        ax.set_ylabel("SR (%)")
    handles, labels = axes[0][0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="upper center", ncol=len(labels), frameon=False)
    fig.tight_layout(rect=(0, 0, 1, 0.9))
    fig.savefig(path, dpi=110)
    plt.close(fig)


def save(rows: list[dict], directory: Path) -> list[Path]:
    directory.mkdir(parents=True, exist_ok=True)
    paths = [directory / "table1.json", directory / "table1.md", directory / "table1.png"]
    paths[0].write_text(json.dumps(rows, indent=1) + "\n")
    paths[1].write_text(markdown(rows))
    chart(rows, paths[2])
    return paths
