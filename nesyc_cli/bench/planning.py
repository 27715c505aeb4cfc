"""Planning-time benchmark: `nesyc plan` on generated blocksworld and gripper tasks, against pyperplan.

Each task is planned twice: by nesyc_cli.planner with the domain's rules (ground_truth.domain_rules of the
PDDL file in envs/planning/), and by pyperplan (A* with the admissible LM-cut heuristic, so both planners return shortest plans) on the true
PDDL domain and a problem file written to a temporary folder. Times are wall-clock per task and include
parsing and grounding on both sides. `ratio` is the reference planner's median time over nesyc's: above 1
nesyc is faster.
"""

from __future__ import annotations

import random
import statistics
import tempfile
import time
from pathlib import Path

DOMAINS = ("blocksworld", "gripper")  # PDDL files shipped in envs/planning/


def domain_file(name: str) -> Path:
    from nesyc_cli.data import data_path

    return data_path("envs", "planning", f"{name}.pddl")


def domain_rules(name: str) -> str:
    """The domain's true preconditions and effects as rules, in the conventions of DESIGN.md."""
    from nesyc_cli.envs import ground_truth
    from nesyc_cli.envs.pddl_engine import load_domain

    domain = load_domain(domain_file(name))
    return ground_truth.domain_rules(domain, sorted(domain.schemas), {}, [f"% ground truth of {name}"])


def _towers(blocks: list[str], rng: random.Random) -> list[list[str]]:
    order = blocks[:]
    rng.shuffle(order)
    towers: list[list[str]] = []
    for b in order:
        if towers and rng.random() < 0.6:
            rng.choice(towers).append(b)
        else:
            towers.append([b])
    return towers


def _tower_facts(towers: list[list[str]]) -> list[str]:
    facts = []
    for tower in towers:
        facts.append(f"ontable({tower[0]})")
        facts += [f"on({upper},{lower})" for lower, upper in zip(tower, tower[1:], strict=False)]
        facts.append(f"clear({tower[-1]})")
    return facts


def blocksworld_task(n: int, rng: random.Random) -> dict:
    """A random blocksworld task: state, statics, goal (the full goal towers' on/ontable atoms)."""
    blocks = [f"b{i}" for i in range(n)]
    state = sorted(_tower_facts(_towers(blocks, rng)) + ["handempty"])
    goal = sorted(a for a in _tower_facts(_towers(blocks, rng)) if a.startswith("on("))
    if set(goal) <= set(state) or not goal:
        return blocksworld_task(n, rng)
    return {
        "domain": "blocksworld",
        "name": f"blocks{n}",
        "state": state,
        "statics": [f"block({b})" for b in blocks],
        "goal": goal,
    }


def gripper_task(n: int, rng: random.Random) -> dict:
    """A gripper task: n balls spread over two rooms, all to be carried to one room."""
    rooms, balls = ["rooma", "roomb"], [f"ball{i}" for i in range(n)]
    where = {b: rng.choice(rooms) for b in balls}
    target = rng.choice(rooms)
    if all(r == target for r in where.values()):
        where[balls[0]] = rooms[1 - rooms.index(target)]
    state = sorted(
        [f"at_robby({rng.choice(rooms)})", "free(left)", "free(right)"]
        + [f"at({b},{r})" for b, r in where.items()]
    )
    statics = sorted(
        [f"room({r})" for r in rooms] + [f"ball({b})" for b in balls] + ["gripper(left)", "gripper(right)"]
    )
    return {
        "domain": "gripper",
        "name": f"gripper{n}",
        "state": state,
        "statics": statics,
        "goal": sorted(f"at({b},{target})" for b in balls),
    }


def generate_tasks(
    blocks: tuple[int, ...] = (3, 4, 5, 6),
    balls: tuple[int, ...] = (2, 3, 4),
    per_size: int = 3,
    seed: int = 0,
) -> list[dict]:
    rng = random.Random(seed)
    tasks = [blocksworld_task(n, rng) for n in blocks for _ in range(per_size)]
    tasks += [gripper_task(n, rng) for n in balls for _ in range(per_size)]
    return tasks


def problem_pddl(task: dict, domain) -> str:
    """The task as a PDDL problem of `domain`; objects are typed by the statics that name a type."""
    from nesyc_cli.envs.pddl_engine import Problem, problem_to_pddl, split_atom

    facts = task["state"] + task["statics"]
    objects = {}
    for fact in facts:
        pred, args = split_atom(fact)
        if pred in domain.types and len(args) == 1:
            objects[args[0]] = pred
    return problem_to_pddl(domain, Problem(task["name"], objects, set(facts), list(task["goal"])))


def _percentile(values: list[float], q: float) -> float:
    ordered = sorted(values)
    index = min(len(ordered) - 1, max(0, round(q * (len(ordered) - 1))))
    return ordered[index]


def _summary(values: list[float]) -> dict:
    return {
        "median_s": round(statistics.median(values), 6),
        "p95_s": round(_percentile(values, 0.95), 6),
        "mean_s": round(statistics.fmean(values), 6),
        "max_s": round(max(values), 6),
    }


def reference_plan(domain_file: str, problem_file: str) -> list[str] | None:
    """pyperplan's A* with LM-cut on PDDL files: a shortest plan as action names, or None."""
    import logging

    from pyperplan.heuristics.lm_cut import LmCutHeuristic
    from pyperplan.planner import search_plan
    from pyperplan.search import astar_search

    logging.getLogger().setLevel(logging.WARNING)
    solution = search_plan(domain_file, problem_file, astar_search, LmCutHeuristic)
    return None if solution is None else [op.name for op in solution]


def bench_planning(
    blocks: tuple[int, ...] = (3, 4, 5, 6),
    balls: tuple[int, ...] = (2, 3, 4),
    per_size: int = 3,
    seed: int = 0,
    reference: bool = True,
    max_horizon: int = 40,
) -> dict:
    """Planning time per task (median, p95) for nesyc and, in the same run, pyperplan on the true PDDL."""
    from nesyc_cli import asp
    from nesyc_cli.envs.pddl_engine import load_domain
    from nesyc_cli.planning import planner

    tasks = generate_tasks(blocks, balls, per_size, seed)
    programs = {d: asp.load_rules(domain_rules(d), f"<{d}>") for d in DOMAINS}
    domains = {d: load_domain(domain_file(d)) for d in DOMAINS}
    ours: list[float] = []
    theirs: list[float] = []
    rows = []
    with tempfile.TemporaryDirectory(prefix="nesyc-bench-") as tmp:
        for index, task in enumerate(tasks):
            program = programs[task["domain"]]
            started = time.perf_counter()
            result = planner.plan(
                program, task["state"], task["statics"], task["goal"], max_horizon=max_horizon
            )
            ours.append(time.perf_counter() - started)
            row = {
                "task": task["name"],
                "domain": task["domain"],
                "length": len(result.actions),
                "found": result.found,
                "seconds": round(ours[-1], 6),
            }
            if reference:
                problem = Path(tmp, f"p{index}.pddl")
                problem.write_text(problem_pddl(task, domains[task["domain"]]), encoding="utf-8")
                started = time.perf_counter()
                solution = reference_plan(str(domain_file(task["domain"])), str(problem))
                theirs.append(time.perf_counter() - started)
                row["reference_length"] = None if solution is None else len(solution)
                row["reference_seconds"] = round(theirs[-1], 6)
            rows.append(row)
    out = {"tasks": len(tasks), "solved": sum(r["found"] for r in rows), "nesyc": _summary(ours)}
    if reference:
        out["reference"] = {"planner": "pyperplan astar lmcut", **_summary(theirs)}
        out["ratio"] = round(statistics.median(theirs) / statistics.median(ours), 2)
        out["ratio_p95"] = round(_percentile(theirs, 0.95) / _percentile(ours, 0.95), 2)
        out["same_length"] = sum(r["length"] == r["reference_length"] for r in rows)
    out["per_task"] = rows
    return out
