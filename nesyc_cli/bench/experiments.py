"""The induction experiments as sweeps of `rule_quality.quality_cell`: rule quality per generator
(first against final interpretation step), per-category F1, ablations and scaling.

Each `run_NAME` returns the table rows; `save_NAME` writes NAME.json, NAME.md and NAME.png citing the
paper's table. Cells are shared: the categories reuse the rule-quality cells, so after one the other
costs nothing.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from nesyc_cli.bench.charts import bar_chart, markdown_table, pyplot, save_figure
from nesyc_cli.bench.rule_quality import CATEGORIES, default_params, quality_cell, save
from nesyc_cli.bench.sweep import Cell, Executor, SweepStats, run_sweep

FIRST, FINAL = 1, 8  # rounds of generate-and-interpret: the first interpretation step, and the default

PAPERS = {
    "rule_quality": "Table 3 (tab:ana:llm) and appendix tab:model-performance: rule quality per model, "
    "first interpretation step (B) against the final one (A)",
    "categories": "Figure fig:ana:cat and appendix tab:comprehensive-scores: rule F1 per dynamics-predicate "
    "category (tab:ana:cat), initial against updated",
    "ablations": "Table 5 (tab:ana:ab): ablations (the learner's own switches; with --llm also w/o l_sub "
    "and the LLM planners in place of the ASP solver)",
    "scaling": "no paper table: induction CPU time and rule quality against the number of examples",
}

# ablation name -> the induction settings it changes
ABLATIONS: dict[str, dict] = {
    "nesyc": {},
    "w/o label repair": {"trust_labels": True},
    "w/o STRIPS priors": {"strips_priors": False},
    "safe bias": {"bias": "safe"},
}
# Table 5's rows, with a model: NeSyC's generator with and without l_sub, and LLM prompting in place of
# the ASP solver in Ψ_plan
LLM_ABLATIONS: dict[str, dict] = {
    "nesyc (llm)": {"generator": "llm"},
    "w/o l_sub": {"generator": "llm", "prompt": "simple"},
    "ASP sol. → SymbCoT": {"generator": "llm", "planner": "symbcot"},
    "ASP sol. → CoT": {"generator": "llm", "planner": "cot"},
    "w/o ASP sol.": {"generator": "llm", "planner": "naive"},
    "w/o l_sub & ASP sol.": {"generator": "llm", "prompt": "simple", "planner": "naive"},
}


def _sweep(params: list[dict], results: Path, executor: Executor, stats: SweepStats):
    # every induction experiment shares one cell folder, so equal parameters are computed once
    cells = [Cell("induction", p) for p in params]
    return run_sweep(cells, quality_cell, results, executor, stats)


def _row(params: dict, result: dict, **labels) -> dict:
    keep = ("examples", "rounds", "rules", "held_out", "f1", "f1_by_category", "run")
    row = {**labels, "env": params["env"], "seed": params["seed"], **{k: result[k] for k in keep}}
    row["induction_cpu_seconds"] = result["timings"]["induction_cpu_seconds"]
    return {**row, **({"tokens": result["tokens"]} if "tokens" in result else {})}


def generators(llm: str | None) -> list[tuple[str, str | None]]:
    """(generator, model): the symbolic one, and the model-driven ones when a model is given."""
    return [("symbolic", None)] + ([("llm", llm), ("hybrid", llm)] if llm else [])


def run_rule_quality(
    envs: Sequence[str], llm: str | None, episodes: int, seed: int, results: Path, executor, stats
) -> list[dict]:
    grid = [(env, g, m, step) for env in envs for g, m in generators(llm) for step in (FIRST, FINAL)]
    params = [
        default_params(env, generator=g, llm=m, itermax=step, episodes=episodes, seed=seed)
        for env, g, m, step in grid
    ]
    done = _sweep(params, results, executor, stats)
    return [
        _row(p, r, generator=g if m is None else f"{g}:{m}", step="first" if step == FIRST else "final")
        for (env, g, m, step), p, r in zip(grid, params, done, strict=True)
    ]


def rule_quality_markdown(rows: list[dict]) -> str:
    header = "Env Generator Step TP FP TN FN Prec Rec F1 Spec Acc HI".split() + ["rule F1", "SR", "GC"]
    held = ("tp", "fp", "tn", "fn", "precision", "recall", "f1", "specificity", "accuracy")
    out = markdown_table(
        header,
        (
            [r["env"], r["generator"], r["step"], *(r["held_out"][k] for k in held)]
            + [f"{r['held_out']['hi']:.3f}", f"{100 * r['f1']['f1']:.1f}"]
            + [r["run"].get("sr", "-"), r["run"].get("gc", "-")]
            for r in rows
        ),
    )
    out.append(
        "\nHeld-out: preconditions on episodes the exploring expert collected under other seeds (admit = "
        "predict success). rule F1: behavioural match against the env's true rules. SR/GC: the learned "
        "rules kept fixed (norefine) on static episodes. Paper (ALFWorld, GPT-4, B → A): precision 66.5 → "
        "65.7, recall 91.7 → 95.5, F1 77.1 → 77.8, specificity 53.7 → 50.0, accuracy 72.7 → 72.7, "
        "HI 0.78 → 0.80."
    )
    return "\n".join(out) + "\n"


def rule_quality_chart(rows: list[dict], path: Path) -> None:
    labels = [f"{r['env']}\n{r['generator']}\n{r['step']}" for r in rows]
    bar_chart(path, labels, {"held-out F1": [r["held_out"]["f1"] for r in rows],
                         "rule F1": [100 * r["f1"]["f1"] for r in rows]}, "%")  # fmt: skip


def categories_markdown(rows: list[dict]) -> str:
    out = markdown_table(
        ["Env", "Generator", "Step", *(c.title() for c in CATEGORIES), "all"],
        (
            [r["env"], r["generator"], r["step"], *(_f1_cell(r["f1_by_category"][c]) for c in CATEGORIES)]
            + [_f1_cell(r["f1"])]
            for r in rows
        ),
    )
    out.append(
        "\nRule F1 (%) against the true rules of the rules that test (preconditions) or change (effects) a "
        "predicate of the category; (matched/reference). Categories: `predicate_categories` in each env.yaml. "
        "Paper (GPT-4, after): Attribute near 100, Status 97.4-100, Spatiality the most variable."
    )
    return "\n".join(out) + "\n"


def _f1_cell(f1: dict) -> str:
    return f"{100 * f1['f1']:.1f} ({f1['matched']}/{f1['reference']})" if f1["reference"] else "-"


def categories_chart(rows: list[dict], path: Path) -> None:
    labels = [f"{r['env']}\n{r['generator']}\n{r['step']}" for r in rows]
    series = {c.title(): [100 * r["f1_by_category"][c]["f1"] for r in rows] for c in CATEGORIES}
    bar_chart(path, labels, series, "rule F1 (%)")


def run_ablations(
    envs: Sequence[str],
    qualities: Sequence[str],
    episodes: int,
    seed: int,
    results: Path,
    executor,
    stats,
    llm: str | None = None,
    api_base: str | None = None,
) -> list[dict]:
    variants = {
        **ABLATIONS,
        **({k: {**v, "llm": llm, "api_base": api_base} for k, v in LLM_ABLATIONS.items()} if llm else {}),
    }
    grid = [(env, q, name) for env in envs for q in qualities for name in variants]
    params = [
        default_params(env, experiences=q, episodes=episodes, seed=seed, **variants[name])
        for env, q, name in grid
    ]
    done = _sweep(params, results, executor, stats)
    return [
        _row(p, r, ablation=n, experiences=q) for (env, q, n), p, r in zip(grid, params, done, strict=True)
    ]


def ablations_markdown(rows: list[dict]) -> str:
    out = markdown_table(
        ["Env", "Experiences", "Variant", "SR", "GC", "held-out F1", "HI", "rule F1", "rules", "CPU s"],
        (
            [r["env"], r["experiences"], r["ablation"], r["run"].get("sr", "-"), r["run"].get("gc", "-")]
            + [r["held_out"]["f1"], f"{r['held_out']['hi']:.3f}", f"{100 * r['f1']['f1']:.1f}"]
            + [r["rules"], r["induction_cpu_seconds"]]
            for r in rows
        ),
    )
    out.append(
        "\nVariants: without label repair = `--trust-labels` (no example set aside as mislabelled); without "
        "the STRIPS priors = no argument types, no preconditions implied by deletes and none added by "
        "their Bayes factor (InductionConfig typing, deleted, evidence = False); "
        "safe bias = `--bias safe`. SR/GC: the learned rules kept fixed on static episodes. With --llm, "
        "Table 5's rows: nesyc (llm) = `--generator llm`; w/o l_sub = `--prompt simple` (one plain prompt, "
        "no background knowledge, no θ-subsumption steps); ASP sol. → SymbCoT / CoT and w/o ASP sol. = "
        "`--method nesyc-symbcot / nesyc-cot / nesyc-naive` on the model's rules (these agents refine, "
        "as in the paper). Paper (ALFWorld static SR): 82.9, w/o l_sub 41.5, SymbCoT 71.5, CoT 69.1, "
        "w/o ASP sol. 48.8, w/o both 25.2."
    )
    return "\n".join(out) + "\n"


def ablations_chart(rows: list[dict], path: Path) -> None:
    labels = [f"{r['env']} {r['experiences']}\n{r['ablation']}" for r in rows]
    bar_chart(path, labels, {"held-out F1": [r["held_out"]["f1"] for r in rows],
                         "rule F1": [100 * r["f1"]["f1"] for r in rows]}, "%")  # fmt: skip


def run_scaling(
    envs: Sequence[str], sizes: Sequence[int], seed: int, results: Path, executor, stats
) -> list[dict]:
    """Rule quality from the cells; CPU seconds and peak MB from `scaling.curve` (a fresh `nesyc induce`
    per size, as `bench speed --only scale` measures), so both commands time induction one way."""
    from nesyc_cli.agent.runner import seed_examples
    from nesyc_cli.bench.robustness import experience_file
    from nesyc_cli.bench.scaling import curve

    grid = [(env, n) for env in envs for n in sizes]
    params = [default_params(env, examples=n, episodes=0, seed=seed) for env, n in grid]
    done = _sweep(params, results, executor, stats)
    rows = {(p["env"], r["examples"]): _row(p, r) for p, r in zip(params, done, strict=True)}
    for env in envs:  # sizes past a seed set's end all learn from the whole set: one row
        mine = [row for (name, _), row in rows.items() if name == env]
        examples = seed_examples(env, experience_file(env, "complete"))
        timing = curve((({}, examples[: row["examples"]]) for row in mine), seed)
        for row, point in zip(mine, timing["points"], strict=True):
            row.update(induction_cpu_seconds=point["cpu_seconds"], peak_mb=point["peak_mb"])
            row["exponent"] = timing["exponent"]
    return list(rows.values())


def scaling_markdown(rows: list[dict]) -> str:
    columns = ("env", "examples", "induction_cpu_seconds", "peak_mb", "rounds", "rules")
    out = markdown_table(
        ["Env", "examples", "induction CPU s", "peak MB", "rounds", "rules", "held-out F1", "HI", "rule F1"],
        (
            [*(r[k] for k in columns), r["held_out"]["f1"]]
            + [f"{r['held_out']['hi']:.3f}", f"{100 * r['f1']['f1']:.1f}"]
            for r in rows
        ),
    )
    growth = {r["env"]: r["exponent"] for r in rows}
    out.append(
        "\nThe first N examples of each env's complete seed set. CPU seconds (with the forked solver "
        "children) and peak MB of `nesyc induce` alone, in a fresh process, as `nesyc bench speed --only "
        "scale` measures; CPU grows as examples^k with k "
        + ", ".join(f"{env} {k}" for env, k in growth.items())
        + "."
    )
    return "\n".join(out) + "\n"


def scaling_chart(rows: list[dict], path: Path) -> None:
    fig, (left, right) = pyplot().subplots(1, 2, figsize=(10, 3.6))
    for env in dict.fromkeys(r["env"] for r in rows):
        mine = [r for r in rows if r["env"] == env]
        xs = [r["examples"] for r in mine]
        left.plot(xs, [r["induction_cpu_seconds"] for r in mine], marker="o", label=env)
        right.plot(xs, [100 * r["f1"]["f1"] for r in mine], marker="o", label=env)
    left.set(xlabel="examples", ylabel="induction CPU s", title="time")
    right.set(xlabel="examples", ylabel="rule F1 (%)", title="quality", ylim=(0, 100))
    left.legend(frameon=False)
    fig.tight_layout()
    save_figure(fig, path)


SAVERS = {
    "rule_quality": (rule_quality_markdown, rule_quality_chart),
    "categories": (categories_markdown, categories_chart),
    "ablations": (ablations_markdown, ablations_chart),
    "scaling": (scaling_markdown, scaling_chart),
}


def save_experiment(name: str, rows: list[dict], directory: Path) -> list[Path]:
    markdown, chart = SAVERS[name]
    return save(name, PAPERS[name], rows, markdown(rows), chart, directory)
