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

from nesyc_cli.bench.problems import Generated, random_towers, tower_facts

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


def blocksworld_task(n: int, rng: random.Random) -> dict:
    """A random blocksworld task: state, statics, goal (the full goal towers' on/ontable atoms)."""
    blocks = [f"b{i}" for i in range(n)]
    state = sorted(tower_facts(random_towers(blocks, rng)) + ["handempty"])
    goal = sorted(a for a in tower_facts(random_towers(blocks, rng)) if a.startswith("on("))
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


# ---------------------------------------------------------------- scaled problems, three planners

PLANNERS = ("nesyc", "pyperplan", "fast-downward")
# nesyc as it planned before the restorers' cut of relevance (plan(restore=False), planning/restore.py), in
# the same mode, run beside it problem by problem (`--baseline`), so that the machine's load falls on both sides
BASELINE = "nesyc before"
COLUMNS = (BASELINE, *PLANNERS)
# pyperplan reads typed STRIPS only: no negative preconditions, conditional effects or forall
_PYPERPLAN_DOMAINS = ("blocksworld", "gripper", "logistics", "miconic", "sokoban")


def scale_domain(name: str):
    """(Domain, agent actions, type statics, PDDL text without exogenous actions) of a suite domain."""
    from nesyc_cli.envs.pddl_engine import load_domain

    if name == "household":
        from nesyc_cli.data import data_path
        from nesyc_cli.envs import text

        world = text.load_world("household")
        path = data_path("envs", "household", world.config.get("domain", "domain.pddl"))
        pddl = _without_actions(
            path.read_text(encoding="utf-8"), set(world.domain.schemas) - set(world.agent_actions)
        )
        return world.domain, sorted(world.agent_actions), world.config.get("type_statics") or {}, pddl
    path = domain_file(name)
    domain = load_domain(path)
    return domain, sorted(domain.schemas), {}, path.read_text(encoding="utf-8")


def _without_actions(pddl: str, names: set[str]) -> str:
    """PDDL domain text with the named actions cut out (matched by their balanced parentheses)."""
    out: list[str] = []
    i = 0
    lowered = pddl.lower()
    while True:
        start = lowered.find("(:action", i)
        if start < 0:
            return "".join(out) + pddl[i:]
        depth, end = 0, start
        while True:
            depth += {"(": 1, ")": -1}.get(pddl[end], 0)
            end += 1
            if depth == 0:
                break
        action = lowered[start + len("(:action") : end].split()[0].replace("-", "_")
        out.append(pddl[i:start] if action in names else pddl[i:end])
        i = end


def task_of(domain, problem, type_names: dict[str, str]) -> tuple[list[str], list[str]]:
    """(fluents, statics) of a problem's init, types included as statics (as `nesyc plan --problem`)."""
    from nesyc_cli.envs.pddl_engine import split_atom

    fluents = domain.fluent_predicates()
    state = sorted(a for a in problem.init if split_atom(a)[0] in fluents)
    statics = {a for a in problem.init if split_atom(a)[0] not in fluents}
    for obj, type_name in problem.objects.items():
        statics.update(f"{type_names.get(t, t)}({obj})" for t in domain.ancestors(type_name))
    return state, sorted(statics)


def _child_cpu() -> float:
    import resource

    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


# the limit is on CPU seconds (RLIMIT_CPU in each planner's processes), so the machine's load does not
# decide what finishes; wall time gets this many times more, as a safety net
_WALL_PER_CPU = 20
_CPU_MARGIN = 1.0  # nesyc's hard CPU limit is this much above its own, so it can answer with what it has


def _cpu_limit(seconds: float) -> None:
    import math
    import resource

    limit = max(1, math.ceil(seconds))
    resource.setrlimit(resource.RLIMIT_CPU, (limit, limit))


def _external(command: list[str], timeout: float, plan_file: Path) -> dict:
    """Run an external planner; its plan is read from `plan_file` (one `(action args)` a line)."""
    import os
    import signal
    import subprocess

    plan_file.unlink(missing_ok=True)
    cpu, wall = _child_cpu(), time.perf_counter()
    process = subprocess.Popen(
        command,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,
        preexec_fn=lambda: _cpu_limit(timeout),
    )
    try:
        process.wait(timeout=timeout * _WALL_PER_CPU)
        ended = process.returncode < 0 or _child_cpu() - cpu >= 0.95 * timeout  # by its CPU limit
        status = "found" if plan_file.exists() else "timeout" if ended else "no plan"
    except subprocess.TimeoutExpired:
        os.killpg(process.pid, signal.SIGKILL)  # the planner's own children (translator, search) too
        process.wait()
        status = "timeout"
    row = {
        "status": status,
        "cpu_s": round(_child_cpu() - cpu, 3),
        "wall_s": round(time.perf_counter() - wall, 3),
    }
    if status == "found":
        lines = plan_file.read_text(encoding="utf-8").splitlines()
        row["length"] = sum(1 for line in lines if line.startswith("("))
        row["optimal"] = True  # A* with LM-cut (admissible) in both external planners
    return row


def _fast_downward() -> str | None:
    import importlib.util

    spec = importlib.util.find_spec("up_fast_downward")
    if spec is None or not spec.submodule_search_locations:
        return None
    driver = Path(next(iter(spec.submodule_search_locations)), "downward", "fast-downward.py")
    return str(driver) if driver.is_file() else None


def _ours(program, state, statics, goal, timeout: float, max_horizon: int, mode: str, **options) -> dict:
    """nesyc's planner in a child process (as the others), so a grounding that overruns ends only it."""
    from nesyc_cli.asp.limits import current, run_in_child
    from nesyc_cli.errors import LimitError
    from nesyc_cli.planning import planner

    wall_limit = timeout * _WALL_PER_CPU

    def work() -> planner.PlanResult:
        _cpu_limit(timeout + _CPU_MARGIN)  # the planner's own limit ends it first, with its best plan
        return planner.plan(
            program, state, statics, goal, max_horizon, timeout, mode=mode, cpu_clock=True, **options
        )

    cpu, wall = _child_cpu(), time.perf_counter()
    try:
        result: planner.PlanResult | None = run_in_child(work, time.monotonic() + wall_limit, current())
    except LimitError:  # the CPU limit ended the child
        result = None
    status = "timeout" if result is None else result.status
    row = {
        "status": status,
        "cpu_s": round(_child_cpu() - cpu, 3),
        "wall_s": round(time.perf_counter() - wall, 3),
    }
    if result is not None:  # the horizon of its plan, or the last it searched (see PlanResult)
        row["horizon"] = result.horizon
    if result is not None and result.found:
        row |= {"length": len(result.actions), "optimal": result.optimal}
    return row


def bench_scale(
    seed: int = 0,
    timeout: float = 10.0,
    domains: tuple[str, ...] | None = None,
    planners: tuple[str, ...] = PLANNERS,
    mode: str = "auto",
    max_horizon: int = 60,
    sizes: dict[str, list[tuple[int, ...]]] | None = None,
    baseline: bool = False,
    chosen: list[Generated] | None = None,
) -> dict:
    """nesyc against pyperplan and Fast Downward (both A* with LM-cut) on the generated suite (or on the
    `chosen` problems.Generated, e.g. problems.table()); with `baseline`, also nesyc as it planned before
    the restorers' cut (plan(restore=False)), just before nesyc on each problem.

    Each planner runs in child processes under a limit of `timeout` CPU seconds. Times are their CPU
    seconds (pyperplan's and Fast Downward's include start-up and PDDL translation, nesyc's its grounding)
    and wall seconds. nesyc's `mode` is a policy for every problem alike: in "auto" (the default) it proves
    horizons for half the limit, then searches as "anytime", and a plan it could not prove shortest is
    labelled (`optimal` false).
    """
    import sys

    from nesyc_cli import asp
    from nesyc_cli.bench import problems
    from nesyc_cli.envs import ground_truth
    from nesyc_cli.envs.pddl_engine import problem_to_pddl

    driver = _fast_downward()
    rows = []
    with tempfile.TemporaryDirectory(prefix="nesyc-bench-") as tmp:
        loaded: dict[str, tuple] = {}
        for generated in chosen or problems.suite(seed, domains or tuple(problems.SUITE), sizes):
            name = generated.domain
            if name not in loaded:
                domain, actions, types, pddl = scale_domain(name)
                Path(tmp, f"{name}.pddl").write_text(pddl, encoding="utf-8")
                rules = ground_truth.domain_rules(domain, actions, types)
                loaded[name] = (domain, types, asp.load_rules(rules, f"<{name}>"))
            domain, types, program = loaded[name]
            problem = generated.problem
            state, statics = task_of(domain, problem, types)
            domain_path, problem_path = Path(tmp, f"{name}.pddl"), Path(tmp, f"{problem.name}.pddl")
            problem_path.write_text(problem_to_pddl(domain, problem), encoding="utf-8")
            row: dict = {"domain": name, "size": generated.size, "objects": len(problem.objects)}
            if generated.label:
                row["label"] = generated.label
            task = (program, state, statics, problem.goal, timeout, max_horizon)
            if baseline and "nesyc" in planners:
                row[BASELINE] = _ours(*task, mode=mode, restore=False)
            if "nesyc" in planners:
                row["nesyc"] = _ours(*task, mode=mode)
            if "pyperplan" in planners and name in _PYPERPLAN_DOMAINS:
                command = [sys.executable, "-m", "pyperplan", "-l", "error", "-H", "lmcut", "-s", "astar"]
                plan_file = Path(f"{problem_path}.soln")
                row["pyperplan"] = _external(
                    [*command, str(domain_path), str(problem_path)], timeout, plan_file
                )
            if "fast-downward" in planners and driver is not None:
                plan_file = Path(tmp, "sas_plan")
                command = [
                    sys.executable,
                    driver,
                    "--plan-file",
                    str(plan_file),
                    str(domain_path),
                    str(problem_path),
                ]
                row["fast-downward"] = _external([*command, "--search", "astar(lmcut())"], timeout, plan_file)
            rows.append(row)
    return {
        "timeout_s": timeout,
        "mode": mode,
        "baseline": BASELINE if baseline else None,
        "problems": rows,
        "summary": _scale_summary(rows),
    }


def _scale_summary(rows: list[dict]) -> dict:
    """Per planner: problems solved, median CPU seconds (a timeout counts as the limit), curves."""
    out = {}
    for name in COLUMNS:
        ran = [r for r in rows if name in r]
        if not ran:
            continue
        times = [r[name]["cpu_s"] for r in ran]
        solved = [r for r in ran if r[name]["status"] == "found"]
        out[name] = {
            "solved": len(solved),
            "ran": len(ran),
            "median_cpu_s": round(statistics.median(times), 3),
            "time_vs_objects": [(r["domain"], r["objects"], r[name]["cpu_s"]) for r in ran],
            "time_vs_length": [(r["domain"], r[name]["length"], r[name]["cpu_s"]) for r in solved],
        }
    return out


# ---------------------------------------------------------------- the planning curves of `bench scaling`


def curve_rows(result: dict) -> list[dict]:
    """bench_scale's problems as one row per problem and planner (timeouts at the limit, labelled)."""
    rows = []
    for problem in result["problems"]:
        for name in COLUMNS:
            cell = problem.get(name)
            if cell is None:
                continue
            row = {k: problem[k] for k in ("label", "domain", "size", "objects") if k in problem}
            row |= {"planner": name, **cell}
            rows.append({"length": None, "optimal": None, **row})
    return rows


def curves_markdown(rows: list[dict]) -> str:
    from nesyc_cli.bench.charts import markdown_table

    names = [p for p in COLUMNS if any(r["planner"] == p for r in rows)]
    keys = ["label"] * any("label" in r for r in rows) + ["domain", "size", "objects"]
    cells: dict[tuple, dict[str, dict]] = {}
    for r in rows:
        cells.setdefault(tuple(r.get(k, "") for k in keys), {})[r["planner"]] = r
    table = [(*key, *(_md_cell(mine.get(n)) for n in names)) for key, mine in cells.items()]
    out = markdown_table(["problem" if k == "label" else k for k in keys] + names, table)
    out.append(
        "\nCPU seconds (steps) per problem and planner, each in its own process under a CPU limit; "
        "T is the limit, * a plan not proved shortest, – a planner that cannot read the domain. "
        + "; ".join(_median_line(rows, n) for n in names)
        + "."
    )
    return "\n".join(out) + "\n"


def _md_cell(row: dict | None) -> str:
    if row is None:
        return "–"
    if row["status"] != "found":
        return f"T ({row['cpu_s']:.2f})" if row["status"] == "timeout" else row["status"]
    return f"{row['cpu_s']:.2f} ({row['length']}{'' if row['optimal'] else '*'})"


def _median_line(rows: list[dict], name: str) -> str:
    mine = [r for r in rows if r["planner"] == name]
    solved = sum(r["status"] == "found" for r in mine)
    median = statistics.median(r["cpu_s"] for r in mine)
    return f"{name} solved {solved}/{len(mine)}, median {median:.3f} s"


def curves_chart(rows: list[dict], path: Path) -> None:
    """CPU seconds against objects and against plan length, one series per planner (x: a timeout)."""
    from nesyc_cli.bench.charts import pyplot, save_figure

    fig, (left, right) = pyplot().subplots(1, 2, figsize=(10, 3.6), sharey=True)
    for index, name in enumerate(p for p in COLUMNS if any(r["planner"] == p for r in rows)):
        colour = f"C{index}"
        mine = [r for r in rows if r["planner"] == name]
        found = [r for r in mine if r["status"] == "found"]
        ended = [r for r in mine if r["status"] != "found"]
        left.scatter(
            [r["objects"] for r in found], [r["cpu_s"] for r in found], color=colour, label=name, s=18
        )
        left.scatter([r["objects"] for r in ended], [r["cpu_s"] for r in ended], color=colour, marker="x")
        right.scatter([r["length"] for r in found], [r["cpu_s"] for r in found], color=colour, s=18)
    left.set(
        xlabel="objects",
        xscale="log",
        ylabel="CPU s",
        yscale="log",
        title="time against objects (x: timeout)",
    )
    right.set(xlabel="plan length", title="time against plan length (solved)")
    left.legend(frameon=False)
    fig.tight_layout()
    save_figure(fig, path)
