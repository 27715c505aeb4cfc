"""Learned rules against held-out experience and the true rules: one induction per sweep cell.

A cell learns from a seed set (or the first N of its examples, for scaling) with one induction
configuration, then measures:

- the preconditions on held-out examples, from episodes the exploring expert collects under other
  seeds (HELD_OUT_SEED + seed): TP, FP, TN, FN, precision, recall, F1, specificity, accuracy, HI;
- rule F1 against the env's true rules, behavioural as in `compare/f1.py`, over all rules and per
  predicate category (Attribute, Status, Spatiality: `predicate_categories` of the env's env.yaml);
- SR and GC of the learned rules kept fixed (the norefine agent) on a few static episodes;
- the induction's CPU time, rounds and rules.

The paper's "first interpretation step" is the hypothesis after one round (itermax 1); the final
one is after the default rounds.
"""

from __future__ import annotations

import functools
import json
import tempfile
from pathlib import Path

from nesyc_cli.formats.records import Example

HELD_OUT_SEED = 50_000  # far from the seed sets' episode seeds (0 onward) and the runs' (run seed * 1000)
HELD_OUT_EPISODES = 8
HELD_OUT_FAIL_RATE = 0.6
CATEGORIES = ("attribute", "status", "spatiality")


def default_params(env: str, **overrides) -> dict:
    params = {
        "env": env,
        "experiences": "complete",
        "generator": "symbolic",
        "llm": None,
        "api_base": None,
        "prompt": "subsumption",  # the model generator's prompt; simple is Table 5's "w/o l_sub"
        "planner": "asp",  # Ψ_plan of the runs: the ASP solver, or a model (naive, cot, symbcot)
        "itermax": 8,
        "bias": "general",
        "strips_priors": True,  # typing, deleted and evidence (InductionConfig)
        "trust_labels": False,
        "examples": None,  # learn from only the first N examples of the seed set
        "episodes": 3,  # static episodes to measure SR/GC of the fixed rules
        "held_out": HELD_OUT_EPISODES,
        "seed": 0,
    }
    unknown = set(overrides) - set(params)
    assert not unknown, unknown
    return {**params, **overrides}


def quality_cell(params: dict) -> dict:
    """Learn with the cell's configuration and measure the rules (see the module docstring)."""
    from nesyc_cli import asp
    from nesyc_cli.agent.runner import seed_examples
    from nesyc_cli.bench.robustness import experience_file
    from nesyc_cli.bench.speed import cpu_seconds
    from nesyc_cli.induction import InductionConfig, induce, render

    env, seed = params["env"], params["seed"]
    examples = seed_examples(env, experience_file(env, params["experiences"]))
    if params["examples"] is not None:
        examples = examples[: params["examples"]]
    config = InductionConfig(
        generator=params["generator"],
        bias=params["bias"],
        itermax=params["itermax"],
        typing=params["strips_priors"],
        deleted=params["strips_priors"],
        evidence=params["strips_priors"],
        trust_labels=params["trust_labels"],
        seed=seed,
    )
    client = _client(params)
    proposer = _proposer(params, examples, client)
    cpu = cpu_seconds()  # with the forked children that solve the batches
    result = induce(examples, config, proposer=proposer)
    seconds = cpu_seconds() - cpu
    text = render(result)
    learned = asp.load_rules(text, f"<rules learned for {env}>")
    held_out = held_out_examples(env, params["held_out"], seed)
    out = {
        "examples": len(examples),
        "rounds": len(result.rounds),
        "rules": len(learned.of_kind(asp.PRECONDITION, asp.ADD, asp.DELETE)),
        "held_out": precondition_quality(learned, held_out),
        **reference_f1(env, learned, held_out, seed),
        "run": fixed_rule_run(env, text, params["episodes"], seed, params["planner"], client),
        "rule_file": text,
        "timings": {"induction_cpu_seconds": round(seconds, 3)},
    }
    if client is not None:
        out["tokens"] = {"prompt_tokens": client.tokens_in, "completion_tokens": client.tokens_out}
    return out


def _client(params: dict):
    if params["generator"] == "symbolic" and params["planner"] == "asp":
        return None
    from nesyc_cli.llm import Client, LLMConfig

    return Client(LLMConfig(model=params["llm"], api_base=params["api_base"]))


def _proposer(params: dict, examples: list[Example], client):
    if params["generator"] == "symbolic":
        return None
    from nesyc_cli.induction.llm_generator import LLMGenerator

    return LLMGenerator(client, examples, None, prompt=params["prompt"])


@functools.lru_cache(maxsize=8)
def _held_out(env: str, episodes: int, seed: int) -> tuple[Example, ...]:
    from nesyc_cli.envs.collect import collect
    from nesyc_cli.parsers import parse_episodes

    collected = collect(env, "static", episodes, HELD_OUT_SEED + seed, fail_rate=HELD_OUT_FAIL_RATE)
    return tuple(parse_episodes(collected, "facts", None, f"<held-out episodes of {env}>"))


def held_out_examples(env: str, episodes: int, seed: int) -> list[Example]:
    return list(_held_out(env, episodes, seed))


def precondition_quality(program, examples: list[Example]) -> dict:
    """The confusion counts of the preconditions (admit = predict success) and the rates from them."""
    from nesyc_cli import scoring

    results = scoring.evaluate(program, scoring.ExampleSet(examples))
    summary = scoring.summarize(examples, results)
    tp, fp, tn, fn = (summary[k] for k in ("tp", "fp", "tn", "fn"))
    return {
        "tp": tp,
        "fp": fp,
        "tn": tn,
        "fn": fn,
        "precision": _pct(tp, tp + fp),
        "recall": _pct(tp, tp + fn),
        "f1": _pct(2 * tp, 2 * tp + fp + fn),
        "specificity": _pct(tn, tn + fp),
        "accuracy": _pct(tp + tn, tp + tn + fp + fn),
        "hi": summary["hi"],
    }


def _pct(a: float, b: float) -> float:
    return round(100.0 * a / b, 1) if b else 0.0


def reference_f1(env: str, learned, examples: list[Example], seed: int) -> dict:
    """Rule F1 against the true rules, overall and per predicate category."""
    from nesyc_cli import asp
    from nesyc_cli.compare.f1 import rule_f1
    from nesyc_cli.envs.ground_truth import expert_rules

    reference = asp.load_rules(expert_rules(env, "static", seed), f"<true rules of {env}>")
    categories = predicate_categories(env)
    per = {}
    for category in CATEGORIES:
        mine = asp.Program([r for r in learned.rules if category in rule_categories(r, categories)])
        true = asp.Program([r for r in reference.rules if category in rule_categories(r, categories)])
        per[category] = rule_f1(mine, true, examples)
    return {"f1": rule_f1(learned, reference, examples), "f1_by_category": per}


def predicate_categories(env: str) -> dict[str, str]:
    """Predicate name -> category, from the env's env.yaml (`predicate_categories`)."""
    import yaml

    from nesyc_cli.data import data_path

    path = data_path("envs", env, "env.yaml")
    config = yaml.safe_load(path.read_text(encoding="utf-8")) if path.is_file() else {}
    groups = (config or {}).get("predicate_categories") or {}
    return {pred: category for category, preds in groups.items() for pred in preds}


def rule_categories(rule, categories: dict[str, str]) -> set[str]:
    """The categories of the predicates a rule tests (a precondition) or changes (an effect)."""
    from nesyc_cli.logic import rules

    try:
        parsed = rules.parse_rule(rule.text)
    except rules.RuleSyntaxError:
        return set()
    literals = list(parsed.conditions) if parsed.head is None else [parsed.head]
    found = set()
    for literal in literals:
        atom = literal.atom.args[0] if literal.atom.name == "-" else literal.atom
        fluent = atom.args[0] if atom.name == "holds" and atom.args else atom
        name = getattr(fluent, "name", None)
        if name in categories:
            found.add(categories[name])
    return found


def fixed_rule_run(env: str, text: str, episodes: int, seed: int, planner: str = "asp", client=None) -> dict:
    """SR and GC (percent) of the rules kept fixed (the norefine agent) on static episodes; with a model
    planner, the Table 5 agent nesyc-PLANNER (which refines its rules, as in the paper)."""
    from nesyc_cli.agent.agent import AgentConfig
    from nesyc_cli.agent.runner import RunConfig, run
    from nesyc_cli.vocabulary import Method

    if not episodes:
        return {}
    with tempfile.TemporaryDirectory() as scratch:
        path = Path(scratch) / "rules.lp"
        path.write_text(text, encoding="utf-8")
        config = RunConfig(env, "static", episodes, seed, 1, rules=str(path))
        config.agent = AgentConfig(method=Method.NOREFINE if planner == "asp" else Method(f"nesyc-{planner}"))
        summary = run(config, None, client if planner != "asp" else None).summary()
    return {"sr": summary["sr"]["mean"], "gc": summary["gc"]["mean"], "episodes": episodes}


def save(name: str, paper: str, rows: list[dict], markdown: str, chart, directory: Path) -> list[Path]:
    directory.mkdir(parents=True, exist_ok=True)
    paths = [directory / f"{name}.json", directory / f"{name}.md", directory / f"{name}.png"]
    paths[0].write_text(json.dumps({"paper": paper, "rows": rows}, indent=1) + "\n")
    paths[1].write_text(f"Paper: {paper}.\n\n{markdown}")
    chart(rows, paths[2])
    return paths
