"""Continual phases (the paper's appendix tables tab:continual:* and tab:continual:*2).

A scenario of PHASES phases per env: phase 1 is the static world; in each later phase one rule shift
of the env (env.yaml `shifts`, in name order, round robin) is in force, in the high setting. The agent
(nesyc) enters each phase with the rules it left the last one with, and its experience set is the
seed set plus every earlier phase's episodes. Per phase:

- SR and GC on the phase's own episodes;
- zero-shot SR and GC of the phase's final rules, kept fixed, on held-out static tasks;
- rule F1 against the phase's true rules (the domain with the phase's shift), behavioural, over the
  phase's examples and held-out ones;
- Δ: rules added, removed or changed against the previous phase, in % of the previous phase's rules;
- the rule file and its diff against the previous phase (written as phases/ENV/phase_K.lp and .diff,
  so that `git diff` of the folder shows the learning history).

A scenario is one sweep cell: each phase needs the one before it.
"""

from __future__ import annotations

import json
import tempfile
from pathlib import Path

from nesyc_cli.bench.charts import markdown_table, pyplot, save_figure

PHASES = 8
PAPER = (
    "appendix tab:continual:alf / tab:continual:rl (SR, GC, Δ, F1 per phase) and tab:continual:alf2 / "
    "tab:continual:rl2 (zero-shot SR, GC of each phase's rules on unseen tasks)"
)
PAPER_ALFWORLD = {
    "f1": [28.6, 28.6, 50.0, 73.7, 90.9, 90.9, 90.9, 90.9],
    "delta": [150, 0, 200, 67, 40, 0, 0, 0],
}


def phase_shifts(env: str, phases: int) -> list[str | None]:
    """None for the static first phase, then one rule shift per phase, round robin in name order."""
    from nesyc_cli.envs import make_env

    inner = make_env(env, "static").unwrapped
    names = sorted(inner.world.config.get("shifts") or {})
    later: list[str | None] = [names[(k - 1) % len(names)] if names else None for k in range(1, phases)]
    return [None, *later]


def true_rules(env: str, shift: str | None) -> str:
    from nesyc_cli.envs import make_env
    from nesyc_cli.envs.generators import shifted_domain
    from nesyc_cli.envs.ground_truth import domain_rules

    world = make_env(env, "static").unwrapped.world
    domain = shifted_domain(world.domain, world.config["shifts"][shift]) if shift else world.domain
    header = [f"% true rules of {env}" + (f" under the rule shift {shift}" if shift else " (static)")]
    return domain_rules(domain, world.agent_actions, world.config.get("type_statics") or {}, header)


def phases_cell(params: dict) -> dict:
    """Run the scenario; per phase the measures of the module docstring and the rule file."""
    from nesyc_cli import asp
    from nesyc_cli.agent.agent import AgentConfig
    from nesyc_cli.agent.runner import RunConfig, run
    from nesyc_cli.bench.rule_quality import HELD_OUT_SEED, fixed_rule_run, held_out_examples
    from nesyc_cli.compare.diff import diff, render
    from nesyc_cli.compare.f1 import rule_f1
    from nesyc_cli.data import data_path
    from nesyc_cli.parsers import parse_episodes

    env, seed = params["env"], params["seed"]
    seed_set = data_path("experiences", f"{env}_complete.jsonl").read_text(encoding="utf-8")
    held_out = held_out_examples(env, params["held_out_examples"], seed)
    logs: list[str] = []
    previous: asp.Program | None = None
    out = []
    with tempfile.TemporaryDirectory() as scratch:
        experiences, rules = Path(scratch) / "experiences.jsonl", Path(scratch) / "rules.lp"
        for index, shift in enumerate(phase_shifts(env, params["phases"])):
            experiences.write_text(seed_set + "".join(logs), encoding="utf-8")
            config = RunConfig(
                env,
                "high" if shift else "static",
                params["episodes"],
                100 * seed + index + 1,
                1,
                experiences=str(experiences),
                rules=str(rules) if previous is not None else None,
                agent=AgentConfig(method="nesyc"),
                env_kwargs={"shifts": [shift]} if shift else {},
            )
            report = run(config)
            text = report.final_rule_file
            rules.write_text(text, encoding="utf-8")
            logs += [json.dumps(e.log.to_json()) + "\n" for e in report.episodes]
            learned = asp.load_rules(text, f"<rules after phase {index + 1}>")
            mine = parse_episodes([e.log for e in report.episodes], "facts", None, "<phase episodes>")
            truth = asp.load_rules(true_rules(env, shift), "<true rules>")
            changes = diff(previous, learned) if previous is not None else []
            summary = report.summary()
            out.append(
                {
                    "phase": index + 1,
                    "shift": shift,
                    "sr": summary["sr"]["mean"],
                    "gc": summary["gc"]["mean"],
                    "refinements": summary["refinements"],
                    "zero_shot": fixed_rule_run(env, text, params["zero_shot"], HELD_OUT_SEED + seed),
                    "f1": rule_f1(learned, truth, [*mine, *held_out]),
                    "rules": _count(learned),
                    "delta": round(100 * len(changes) / _count(previous), 1) if previous else None,
                    "rule_file": text,
                    "diff": render(changes) if previous is not None else "",
                }
            )
            previous = learned
    return {"phases": out}


def _count(program) -> int:
    from nesyc_cli import asp

    return len(program.of_kind(asp.PRECONDITION, asp.ADD, asp.DELETE))


def rows_of(results: list[dict], envs: list[str]) -> list[dict]:
    return [{"env": env, **phase} for env, r in zip(envs, results, strict=True) for phase in r["phases"]]


def markdown(rows: list[dict]) -> str:
    out = []
    for env in dict.fromkeys(r["env"] for r in rows):
        mine = [r for r in rows if r["env"] == env]
        out.append(f"### {env}\n")
        lines = {
            "shift": [r["shift"] or "static" for r in mine],
            "SR": [r["sr"] for r in mine],
            "GC": [r["gc"] for r in mine],
            "zero-shot SR": [r["zero_shot"].get("sr", "-") for r in mine],
            "zero-shot GC": [r["zero_shot"].get("gc", "-") for r in mine],
            "Δ (%)": ["-" if r["delta"] is None else r["delta"] for r in mine],
            "F1": [round(100 * r["f1"]["f1"], 1) for r in mine],
            "rules": [r["rules"] for r in mine],
        }
        header = ["Metric"] + [f"Phase {r['phase']}" for r in mine]
        out += markdown_table(header, ([name, *values] for name, values in lines.items()))
        out.append("")
    out.append(
        "Paper, ALFWorld (8 phases): SR 1.0 and GC 1.0 in every phase; Δ (%) 150, 0, 200, 67, 40, 0, 0, 0; "
        "F1 28.6, 28.6, 50.0, 73.7, 90.9, 90.9, 90.9, 90.9; zero-shot SR of phases 1, 3, 4, 5, 8: "
        "38.3, 53.2, 74.5, 87.2, 91.5."
    )
    return "\n".join(out) + "\n"


def chart(rows: list[dict], path: Path) -> None:
    fig, (left, right) = pyplot().subplots(1, 2, figsize=(10, 3.6))
    for env in dict.fromkeys(r["env"] for r in rows):
        mine = [r for r in rows if r["env"] == env]
        xs = [r["phase"] for r in mine]
        left.plot(xs, [r["sr"] for r in mine], marker="o", label=f"{env} SR")
        left.plot(
            xs, [r["zero_shot"].get("sr", 0) for r in mine], marker="x", ls="--", label=f"{env} zero-shot"
        )
        right.plot(xs, [100 * r["f1"]["f1"] for r in mine], marker="o", label=env)
    left.set(xlabel="phase", ylabel="SR (%)", ylim=(0, 105), title="success")
    right.set(xlabel="phase", ylabel="rule F1 (%)", ylim=(0, 105), title="rules against the phase's truth")
    left.legend(frameon=False, fontsize=7)
    right.legend(frameon=False, fontsize=7)
    fig.tight_layout()
    save_figure(fig, path)


def save(rows: list[dict], directory: Path) -> list[Path]:
    directory.mkdir(parents=True, exist_ok=True)
    paths = [directory / "phases.json", directory / "phases.md", directory / "phases.png"]
    table = [{k: v for k, v in r.items() if k not in ("rule_file", "diff")} for r in rows]
    paths[0].write_text(json.dumps({"paper": PAPER, "rows": table}, indent=1) + "\n")
    paths[1].write_text(f"Paper: {PAPER}.\n\n{markdown(rows)}")
    chart(rows, paths[2])
    for r in rows:
        folder = directory / "phases" / r["env"]
        folder.mkdir(parents=True, exist_ok=True)
        (folder / f"phase_{r['phase']}.lp").write_text(r["rule_file"], encoding="utf-8")
        if r["phase"] > 1:
            (folder / f"phase_{r['phase']}.diff").write_text(r["diff"], encoding="utf-8")
            paths.append(folder / f"phase_{r['phase']}.diff")
    return paths
