"""The paper's Table 2 (robustness to experience quality): Table 1's runs on the complete, noisy and
imperfect seed sets, with the expert knowledge of CLMASP, ProgPrompt and AutoGen degraded to match each
set (ProgPrompt's skills and AutoGen's text are said from the degraded rules).

How the rules of matching quality are made from the env's true rules (`expert_rules`):

- complete: the true rules as they are.
- imperfect: without every rule of an action that the imperfect seed set never shows succeeding
  (the expert never saw those actions, so it knows nothing of them).
- noisy: without a seeded random share of the rules, the share being the label noise that the noisy
  seed set records (`label_noise`, 10 % for the shipped sets): as many rules wrong as labels.
"""

from __future__ import annotations

import json

import numpy as np

from nesyc_cli.bench.charts import markdown_table, mean_std, method_grid, sr_panels
from nesyc_cli.errors import UsageError

QUALITIES = ("complete", "noisy", "imperfect")
PAPER_TABLE = "Table 2 (tab:ana:as): robustness to experience incompleteness"


def experience_file(env: str, quality: str) -> str | None:
    """The env's shipped seed set of that quality; None for complete (the run's own default)."""
    from nesyc_cli.data import data_path

    if quality not in QUALITIES:
        raise UsageError(f"unknown experience set {quality!r}: choose one of {', '.join(QUALITIES)}")
    if quality == "complete":
        return None
    path = data_path("experiences", f"{env}_{quality}.jsonl")
    if not path.is_file():
        raise UsageError(f"env {env!r} ships no {quality} seed set (experiences/{env}_{quality}.jsonl)")
    return str(path)


def expert_rules_of_quality(env: str, quality: str, seed: int) -> str:
    """The true rules, degraded as the module docstring says."""
    from nesyc_cli import asp
    from nesyc_cli.envs.ground_truth import expert_rules
    from nesyc_cli.formats.records import read_episodes

    text = expert_rules(env, "static", seed)
    path = experience_file(env, quality)
    if path is None:
        return text
    program = asp.load_rules(text, f"<expert rules of {env}>")
    episodes = read_episodes(path)
    if quality == "imperfect":
        seen = {
            _action_name(s.action_atom or s.action) for e in episodes for s in e.trajectory if s.affordance
        }
        kept = [r for r in program.rules if r.action is None or r.action in seen]
        note = f"without the rules of actions the seed set never shows: {_absent(program, seen)}"
    else:
        share = max(float(e.extra.get("label_noise", 0.0)) for e in episodes)
        dropped = _drawn(len(program.rules), share, seed)
        kept = [r for i, r in enumerate(program.rules) if i not in dropped]
        note = f"without {len(dropped)} of {len(program.rules)} rules drawn at random (share {share}, seed {seed})"
    header = [line for line in text.splitlines() if line.startswith("%")]
    return "\n".join([*header, f"% {quality} expert knowledge: {note}", ""] + [r.text for r in kept]) + "\n"


def _action_name(atom: str) -> str:
    from nesyc_cli.scoring import action_name

    return action_name(atom)


def _absent(program, seen: set[str]) -> str:
    return ", ".join(sorted({r.action for r in program.rules if r.action and r.action not in seen})) or "none"


def _drawn(count: int, share: float, seed: int) -> set[int]:
    k = round(share * count)
    rng = np.random.default_rng(seed)
    return {int(i) for i in rng.choice(count, size=k, replace=False)} if k else set()


def markdown(rows: list[dict]) -> str:
    out = [f"Paper: {PAPER_TABLE}.\n"]
    for env, section in _by_env(rows).items():
        sets = list(dict.fromkeys(r["experiences"] for r in section))
        out.append(f"### {env} ({', '.join(dict.fromkeys(r['setting'] for r in section))})\n")
        header = ["Method"] + [f"{q} {m}" for q in sets for m in ("SR", "GC", "Step")]
        out += markdown_table(header, method_grid(section, sets, _cells))
        out.append("")
    out.append(
        "Paper (ALFWorld, SR complete / noisy / imperfect): NeSyC 90.9 / 90.9 / 84.9, CLMASP 97.0 / 69.7 / "
        "54.6, ProgPrompt 72.7 / 48.5 / 48.5, AutoGen 54.6 / 54.6 / 57.6. CLMASP's rules here are degraded "
        "to match each set (docs/experiments.md).\n"
    )
    return "\n".join(out)


def _by_env(rows: list[dict]) -> dict[str, list[dict]]:
    out: dict[str, list[dict]] = {}
    for r in rows:
        out.setdefault(r["env"], []).append(r)
    return out


def _cells(rows: list[dict], experiences) -> list[str]:
    row = next((r for r in rows if r["experiences"] == experiences), None)
    return [mean_std(row, k) for k in ("sr", "gc", "step")]


def chart(rows: list[dict], path) -> None:
    sr_panels(
        {f"{env}: SR by experience set": section for env, section in _by_env(rows).items()},
        "experiences",
        path,
    )


def save(rows: list[dict], directory) -> list:
    directory.mkdir(parents=True, exist_ok=True)
    paths = [directory / "table2.json", directory / "table2.md", directory / "table2.png"]
    paths[0].write_text(json.dumps({"paper": PAPER_TABLE, "rows": rows}, indent=1) + "\n")
    paths[1].write_text(markdown(rows))
    chart(rows, paths[2])
    return paths
