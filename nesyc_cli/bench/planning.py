"""Planning-time benchmark: `nesyc plan` on generated blocksworld and gripper tasks, against pyperplan.

Each task is planned twice: by nesyc_cli.planner with hand-written rules in DESIGN.md conventions, and by
pyperplan (A* with the admissible LM-cut heuristic, so both planners return shortest plans) on the true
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

BLOCKSWORLD_RULES = """\
:- action(pick_up(X),T), not block(X).
:- action(pick_up(X),T), not holds(clear(X),T).
:- action(pick_up(X),T), not holds(ontable(X),T).
:- action(pick_up(X),T), not holds(handempty,T).
holds(holding(X),T+1) :- action(pick_up(X),T).
-holds(ontable(X),T+1) :- action(pick_up(X),T).
-holds(clear(X),T+1) :- action(pick_up(X),T).
-holds(handempty,T+1) :- action(pick_up(X),T).
:- action(put_down(X),T), not holds(holding(X),T).
holds(ontable(X),T+1) :- action(put_down(X),T).
holds(clear(X),T+1) :- action(put_down(X),T).
holds(handempty,T+1) :- action(put_down(X),T).
-holds(holding(X),T+1) :- action(put_down(X),T).
:- action(stack(X,Y),T), not block(Y).
:- action(stack(X,Y),T), not holds(holding(X),T).
:- action(stack(X,Y),T), not holds(clear(Y),T).
holds(on(X,Y),T+1) :- action(stack(X,Y),T).
holds(clear(X),T+1) :- action(stack(X,Y),T).
holds(handempty,T+1) :- action(stack(X,Y),T).
-holds(holding(X),T+1) :- action(stack(X,Y),T).
-holds(clear(Y),T+1) :- action(stack(X,Y),T).
:- action(unstack(X,Y),T), not holds(on(X,Y),T).
:- action(unstack(X,Y),T), not holds(clear(X),T).
:- action(unstack(X,Y),T), not holds(handempty,T).
holds(holding(X),T+1) :- action(unstack(X,Y),T).
holds(clear(Y),T+1) :- action(unstack(X,Y),T).
-holds(on(X,Y),T+1) :- action(unstack(X,Y),T).
-holds(clear(X),T+1) :- action(unstack(X,Y),T).
-holds(handempty,T+1) :- action(unstack(X,Y),T).
"""

BLOCKSWORLD_PDDL = """\
(define (domain blocksworld)
  (:requirements :strips)
  (:predicates (on ?x ?y) (ontable ?x) (clear ?x) (handempty) (holding ?x) (block ?x))
  (:action pick_up :parameters (?x)
    :precondition (and (block ?x) (clear ?x) (ontable ?x) (handempty))
    :effect (and (holding ?x) (not (ontable ?x)) (not (clear ?x)) (not (handempty))))
  (:action put_down :parameters (?x)
    :precondition (holding ?x)
    :effect (and (ontable ?x) (clear ?x) (handempty) (not (holding ?x))))
  (:action stack :parameters (?x ?y)
    :precondition (and (block ?y) (holding ?x) (clear ?y))
    :effect (and (on ?x ?y) (clear ?x) (handempty) (not (holding ?x)) (not (clear ?y))))
  (:action unstack :parameters (?x ?y)
    :precondition (and (on ?x ?y) (clear ?x) (handempty))
    :effect (and (holding ?x) (clear ?y) (not (on ?x ?y)) (not (clear ?x)) (not (handempty)))))
"""

GRIPPER_RULES = """\
:- action(move(From,To),S), not holds(at_robby(From),S).
:- action(move(From,To),S), not room(To).
:- action(move(From,To),S), From = To.
holds(at_robby(To),S+1) :- action(move(From,To),S).
-holds(at_robby(From),S+1) :- action(move(From,To),S).
:- action(pick(B,R,G),S), not holds(at(B,R),S).
:- action(pick(B,R,G),S), not holds(at_robby(R),S).
:- action(pick(B,R,G),S), not holds(free(G),S).
:- action(pick(B,R,G),S), not ball(B).
holds(carry(B,G),S+1) :- action(pick(B,R,G),S).
-holds(at(B,R),S+1) :- action(pick(B,R,G),S).
-holds(free(G),S+1) :- action(pick(B,R,G),S).
:- action(drop(B,R,G),S), not holds(carry(B,G),S).
:- action(drop(B,R,G),S), not holds(at_robby(R),S).
holds(at(B,R),S+1) :- action(drop(B,R,G),S).
holds(free(G),S+1) :- action(drop(B,R,G),S).
-holds(carry(B,G),S+1) :- action(drop(B,R,G),S).
"""

GRIPPER_PDDL = """\
(define (domain gripper)
  (:requirements :strips)
  (:predicates (room ?r) (ball ?b) (gripper ?g) (at_robby ?r) (at ?b ?r) (free ?g) (carry ?b ?g))
  (:action move :parameters (?from ?to)
    :precondition (and (room ?from) (room ?to) (at_robby ?from))
    :effect (and (at_robby ?to) (not (at_robby ?from))))
  (:action pick :parameters (?b ?r ?g)
    :precondition (and (ball ?b) (room ?r) (gripper ?g) (at ?b ?r) (at_robby ?r) (free ?g))
    :effect (and (carry ?b ?g) (not (at ?b ?r)) (not (free ?g))))
  (:action drop :parameters (?b ?r ?g)
    :precondition (and (ball ?b) (room ?r) (gripper ?g) (carry ?b ?g) (at_robby ?r))
    :effect (and (at ?b ?r) (free ?g) (not (carry ?b ?g)))))
"""

DOMAINS = {"blocksworld": (BLOCKSWORLD_RULES, BLOCKSWORLD_PDDL), "gripper": (GRIPPER_RULES, GRIPPER_PDDL)}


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


def _pddl_atom(atom: str) -> str:
    from nesyc_cli.logic.terms import parse_atom

    term = parse_atom(atom)
    return f"({' '.join([term.name, *(str(a) for a in term.args)])})"


def problem_pddl(task: dict) -> str:
    from nesyc_cli.logic.terms import constants, parse_atom

    objects = sorted(
        {str(c) for a in task["state"] + task["statics"] + task["goal"] for c in constants(parse_atom(a))}
    )
    init = " ".join(_pddl_atom(a) for a in task["state"] + task["statics"])
    goal = " ".join(_pddl_atom(a) for a in task["goal"])
    return (
        f"(define (problem {task['name']}) (:domain {task['domain']})\n  (:objects {' '.join(objects)})\n"
        f"  (:init {init})\n  (:goal (and {goal})))\n"
    )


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
    from nesyc_cli.planning import planner

    tasks = generate_tasks(blocks, balls, per_size, seed)
    programs = {d: asp.load_rules(rules, f"<{d}>") for d, (rules, _) in DOMAINS.items()}
    ours: list[float] = []
    theirs: list[float] = []
    rows = []
    with tempfile.TemporaryDirectory(prefix="nesyc-bench-") as tmp:
        for name, (_, pddl) in DOMAINS.items():
            Path(tmp, f"{name}.pddl").write_text(pddl, encoding="utf-8")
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
                problem.write_text(problem_pddl(task), encoding="utf-8")
                started = time.perf_counter()
                solution = reference_plan(str(Path(tmp, f"{task['domain']}.pddl")), str(problem))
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
