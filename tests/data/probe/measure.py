"""Probe: how well the symbolic learner's preconditions generalise to classic PDDL domains.

For each domain (the four under tests/data/probe plus tests/data/blocksworld and tests/data/gripper), for
episodes in (3, 5, 10) and label noise in (0, 0.1): collect training episodes as tests/test_quality.py does
(seed 0, fail_rate 0.6), parse with the "facts" parser, induce, and measure precision/recall of
applicability on the exhaustive held-out set (every action x every object tuple in every state of 3
episodes collected with seed 100, labelled by the simulator: `_exhaustive` of tests/test_quality.py).
Domains whose untyped tuples per state exceed UNTYPED_LIMIT are measured over typed tuples only.

Then the learned rules plan with `nesyc plan` from the problem's initial state and from a mid-episode
held-out state to the problem's goal, and the plan is replayed in the simulator.

    /work/main/.venv/bin/python tests/data/probe/measure.py [DOMAIN ...] [--episodes 3,5,10] [--noise 0,0.1]

Writes rules and plans under /tmp/nesyc_probe/ and prints a report on stdout.
"""

from __future__ import annotations

import argparse
import itertools
import json
import os
import subprocess
import sys
import time
from collections import Counter, defaultdict
from pathlib import Path

ROOT = Path(__file__).resolve().parents[3]
sys.path.insert(0, str(ROOT))

from nesyc_cli import asp, scoring  # noqa: E402
from nesyc_cli.envs import make_env  # noqa: E402
from nesyc_cli.envs.collect import collect  # noqa: E402
from nesyc_cli.induction import InductionConfig, induce, render  # noqa: E402
from nesyc_cli.parsers import parse_episodes  # noqa: E402
from nesyc_cli.records import Example, dumps_jsonl  # noqa: E402
from tests.test_quality import _exhaustive  # noqa: E402  (held_out below generalises it; see --check)

PROBE = Path(__file__).resolve().parent
DATA = PROBE.parent
DOMAINS = {name: PROBE / name for name in ("logistics", "ferry", "miconic", "doors")} | {
    name: DATA / name for name in ("blocksworld", "gripper")}
OUT = Path(os.environ.get("NESYC_PROBE_OUT", "/tmp/nesyc_probe"))
NESYC = str(ROOT / ".venv" / "bin" / "nesyc")
UNTYPED_LIMIT = 5000      # untyped tuples per state beyond which the typed set is measured as well
UNTYPED_MAX = 250_000     # examples in the untyped set at most (states are sampled evenly beyond)
PLAN_TIMEOUT = 60
MAX_LISTED = 3


def env_name(domain: str) -> str:
    d = DOMAINS[domain]
    return f"pddl:{d}/domain.pddl:{d}/problem.pddl"


def held_out(name: str, seed: int, typed: bool = False, max_examples: int | None = None) -> list[Example]:
    """`_exhaustive` of tests/test_quality.py; with `typed`, each parameter ranges over the objects of its PDDL
    type only; with `max_examples`, every k-th state only (k as small as keeps the set under the bound)."""
    env = make_env(name)
    env.reset(seed=seed)
    task = env.unwrapped.task
    states = sorted({tuple(s.state) for e in collect(name, episodes=3, seed=seed, fail_rate=0.3)
                     for s in e.trajectory})
    objects = sorted(task.objects)
    pools = {schema: [task.objects_of(t) if typed else objects for _, t in task.domain.schemas[schema].params]
             for schema in task.agent_actions}
    per_state = sum(len(list(itertools.product(*p))) for p in pools.values())
    stride = 1 if not max_examples else max(1, -(-len(states) * per_state // max_examples))
    examples = []
    for s_index, state in enumerate(states):
        if s_index % stride:
            continue
        ids = task.state_of(state)
        for schema in task.agent_actions:
            for args in itertools.product(*pools[schema]):
                atom = f"{schema}({','.join(args)})" if args else schema
                ga = task.actions.get(atom)
                label = int(ga is not None and task.applicable(ga, ids))
                examples.append(Example(f"{s_index}:{atom}", label, atom, list(state), sorted(task.statics)))
    env.close()
    held_out.note = f"{len(states[::stride])}/{len(states)} states, {'typed' if typed else 'untyped'} tuples"
    return examples


def untyped_size(name: str) -> int:
    env = make_env(name)
    env.reset(seed=0)
    task = env.unwrapped.task
    n = len(task.objects)
    size = sum(n ** len(task.domain.schemas[s].params) for s in task.agent_actions)
    env.close()
    return size


def true_preconditions(name: str) -> dict[str, str]:
    env = make_env(name)
    env.reset(seed=0)
    domain = env.unwrapped.task.domain
    out = {}
    for s, schema in domain.schemas.items():
        params = ", ".join(f"{v}:{t}" for v, t in schema.params)
        lits = " & ".join(("" if lit.positive else "not ") + f"{lit.pred}({','.join(lit.args)})" for lit in schema.pre)
        out[s] = f"{s}({params}) <- {lits}"
    env.close()
    return out


def confusion(program: asp.Program, examples: list[Example]):
    results = scoring.evaluate(program, scoring.ExampleSet(examples))
    tp = fp = fn = 0
    wrong: dict[str, dict[str, list]] = defaultdict(lambda: {"fp": [], "fn": [], "fn_blockers": Counter()})
    for e, r in zip(examples, results, strict=True):
        schema = scoring.action_name(e.action)
        if e.label and r.admitted:
            tp += 1
        elif not e.label and r.admitted:
            fp += 1
            wrong[schema]["fp"].append(e)
        elif e.label and not r.admitted:
            fn += 1
            wrong[schema]["fn"].append(e)
            wrong[schema]["fn_blockers"].update(program.rules[i].text for i in r.blocked_by)
    precision = tp / (tp + fp) if tp + fp else float("nan")
    recall = tp / (tp + fn) if tp + fn else float("nan")
    return precision, recall, wrong


def truth_rules(name: str) -> dict[str, list[asp.Rule]]:
    from nesyc_cli.envs.ground_truth import expert_rules

    out: dict[str, list[asp.Rule]] = defaultdict(list)
    for rule in asp.load_rules(expert_rules(name)).of_kind(asp.PRECONDITION):
        out[rule.action].append(rule)
    return out


def rejected(rule: asp.Rule, examples: list[Example]) -> list[bool]:
    if not examples:
        return []
    results = scoring.evaluate(asp.Program([rule]), scoring.ExampleSet(examples))
    return [not r.admitted for r in results]


def diagnose(schema: str, wrong: dict, truth: list[asp.Rule], program: asp.Program, train: list[Example]) -> None:
    """Which true preconditions the false positives violate, and what the training data said about them."""
    fp = wrong["fp"]
    mine = [e for e in train if scoring.action_name(e.action) == schema]
    admitted = [r.admitted for r in scoring.evaluate(program, scoring.ExampleSet(mine))] if mine else []
    for rule in truth:
        hits = sum(rejected(rule, fp))
        if not hits:
            continue
        rej = rejected(rule, mine)
        neg = sum(1 for e, x in zip(mine, rej, strict=True) if x and not e.label)
        new = sum(1 for e, x, a in zip(mine, rej, admitted, strict=True) if x and not e.label and a)
        pos = sum(1 for e, x in zip(mine, rej, strict=True) if x and e.label)
        print(f"    missing {rule.text}  blocks {hits}/{len(fp)} FP; in training rejects {neg} failed "
              f"({new} of them admitted by the learned rules), rejects {pos} positives")
    for text, k in wrong["fn_blockers"].most_common(MAX_LISTED):
        print(f"    FN blocked by {text}  ({k}/{len(wrong['fn'])})")


def rule_section(rule_text: str, schema: str) -> list[str]:
    """The precondition rules (with their provenance comment) of one action in a rendered rule file."""
    out, inside, comment = [], False, ""
    for line in rule_text.splitlines():
        if line.startswith("% ---- "):
            inside = line[7:].split("/")[0] == schema
            continue
        if not inside:
            continue
        if line.startswith("%"):
            comment = line
        elif line.startswith(":-"):
            out.append(f"{line}   {comment}")
    return out


def plan_and_check(name: str, rules_path: Path, tag: str, held_episode, from_step: int) -> str:
    """Plan with `nesyc plan` from a held-out state to the goal and replay the plan in the simulator."""
    env = make_env(name)
    _, info = env.reset(seed=100)
    for step in held_episode.trajectory[:from_step]:   # replay the held-out prefix to reach its state
        _, _, _, _, info = env.step(step.action)
    state, statics, goal = info["facts"], info["statics"], info["goal"]
    state_path = OUT / f"{tag}.state{from_step}.jsonl"
    state_path.write_text(dumps_jsonl([{"id": "s", "label": 1, "action": "none", "state": state,
                                        "statics": statics, "goal": goal}]))
    t = time.time()
    proc = subprocess.run([NESYC, "plan", "--rules", str(rules_path), "--state", str(state_path),
                           "--timeout", str(PLAN_TIMEOUT), "--max-horizon", "40"],
                          capture_output=True, text=True)
    seconds = time.time() - t
    if proc.returncode != 0:
        env.close()
        return f"no plan ({seconds:.1f}s): {proc.stderr.strip().splitlines()[-1] if proc.stderr.strip() else proc.returncode}"
    actions = [json.loads(line)["action"] for line in proc.stdout.splitlines() if line.strip()]
    for i, a in enumerate(actions):
        _, _, terminated, _, info = env.step(a)
        if not info["success"]:
            env.close()
            return f"plan of {len(actions)} INVALID at step {i}: {a} not applicable"
    met = info["goal_conditions_met"] == info["goal_conditions_total"] if actions else True
    env.close()
    return f"plan of {len(actions)} {'valid, reaches goal' if met else 'applicable but goal NOT reached'} ({seconds:.1f}s)"


def brief(example: Example) -> str:
    return f"{example.action} in [{' '.join(example.state)}]"


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("domains", nargs="*", default=list(DOMAINS))
    parser.add_argument("--episodes", default="3,5,10")
    parser.add_argument("--noise", default="0,0.1")
    parser.add_argument("--no-plan", action="store_true")
    parser.add_argument("--check", action="store_true", help="check held_out against tests' _exhaustive, then exit")
    parser.add_argument("--bias", default="general", choices=("general", "safe"))
    args = parser.parse_args()
    for var in ("SUPPORT", "ONLYFLUENT"):   # experiment switches in the induction working copy
        if os.environ.get(var):
            print(f"warning: {var}={os.environ[var]} is set and changes induction", file=sys.stderr)
    if args.check:
        for domain in args.domains:
            mine, theirs = held_out(env_name(domain), 100), _exhaustive(env_name(domain), 100)
            same = [(e.id, e.label, e.state) for e in mine] == [(e.id, e.label, e.state) for e in theirs]
            print(f"{domain}: held_out {'==' if same else '!='} _exhaustive ({len(mine)} examples)")
        return
    OUT.mkdir(parents=True, exist_ok=True)
    episode_counts = [int(x) for x in args.episodes.split(",")]
    noises = [float(x) for x in args.noise.split(",")]
    table = []
    for domain in args.domains:
        name = env_name(domain)
        size = untyped_size(name)
        held = held_out(name, 100, max_examples=UNTYPED_MAX)
        note = held_out.note
        extra = {}
        if size > UNTYPED_LIMIT:   # the state-sampled untyped set, and the typed set over every state
            extra["typed"] = held_out(name, 100, typed=True)
            note += f"; typed set {len(extra['typed'])} examples ({held_out.note})"
        held_episode = collect(name, episodes=1, seed=100, fail_rate=0.0)[0]
        mid = len(held_episode.trajectory) // 2
        truth = true_preconditions(name)
        truth_by_schema = truth_rules(name)
        print(f"\n##### {domain}: held-out {len(held)} examples ({sum(e.label for e in held)} positive), "
              f"{note}; {size} untyped tuples per state")
        for n, noise in itertools.product(episode_counts, noises):
            tag = f"{domain}_e{n}_n{noise:g}_{args.bias}"
            t = time.time()
            try:
                episodes = collect(name, episodes=n, seed=0, fail_rate=0.6, noise=noise)
                examples = parse_episodes(episodes, "facts")
                text = render(induce(examples, InductionConfig(bias=args.bias)))
                program = asp.load_rules(text)
            except Exception as exc:  # report and go on
                import traceback

                print(f"--- {tag}: CRASH\n{traceback.format_exc()}")
                table.append((domain, n, noise, None, None, "crash", "", ""))
                continue
            learn_s = time.time() - t
            rules_path = OUT / f"{tag}.lp"
            rules_path.write_text(text)
            precision, recall, wrong = confusion(program, held)
            fails = Counter(e.label for e in examples)
            also = ""
            for label, examples_extra in extra.items():
                p2, r2, _ = confusion(program, examples_extra)
                also += f"  [{label}: P={p2:.3f} R={r2:.3f}]"
            print(f"--- {tag}: P={precision:.3f} R={recall:.3f}{also}  train {len(examples)} examples "
                  f"({fails[0]} failed)  learn {learn_s:.1f}s  rules {rules_path}")
            for schema in sorted(wrong):
                fp, fn = wrong[schema]["fp"], wrong[schema]["fn"]
                if not fp and not fn:
                    continue
                print(f"  {schema}: {len(fp)} FP, {len(fn)} FN    truth: {truth[schema]}")
                for rule in rule_section(text, schema) or ["(no precondition rules)"]:
                    print(f"    learned {rule}")
                diagnose(schema, wrong[schema], truth_by_schema[schema], program, examples)
                for e in fp[:MAX_LISTED]:
                    print(f"    FP {brief(e)}")
                for e in fn[:MAX_LISTED]:
                    print(f"    FN {brief(e)}")
            plans = ["-", "-"]
            if not args.no_plan:
                plans = [plan_and_check(name, rules_path, tag, held_episode, k) for k in (0, mid)]
                print(f"  plan from init: {plans[0]}\n  plan from held-out step {mid}: {plans[1]}")
            bad = ",".join(sorted(s for s in wrong if wrong[s]["fp"] or wrong[s]["fn"]))
            table.append((domain, n, noise, precision, recall, bad, *plans))
    print(f"\n##### summary (bias {args.bias})")
    print(f"{'domain':12} {'ep':>3} {'noise':>5} {'P':>6} {'R':>6}  {'wrong schemas':28} plan(init) | plan(mid)")
    for domain, n, noise, p, r, bad, p0, p1 in table:
        ps = "  crash" if p is None else f"{p:6.3f} {r:6.3f}"
        short = [s.split(" (")[0] for s in (p0, p1)]
        print(f"{domain:12} {n:3d} {noise:5.2f} {ps}  {bad:28} {short[0]} | {short[1]}")


if __name__ == "__main__":
    main()
