"""`nesyc bench`: measured speed and task performance."""

from __future__ import annotations

from enum import StrEnum

import typer

from nesyc_cli.bench import (
    NOISES,
    OPT_IN_ENTRIES,
    PLANNING_DOMAINS,
    SPEED_ENTRIES,
    LearningOptions,
    SpeedOptions,
    chosen_entries,
)
from nesyc_cli.cli import BENCH_HELP, options
from nesyc_cli.vocabulary import OFFLINE_METHODS, Method, Observability, PlanMode, Setting

app = typer.Typer(no_args_is_help=True, add_completion=False, rich_markup_mode=None, help=BENCH_HELP)

Entry = StrEnum("Entry", {name: name for name in SPEED_ENTRIES})  # type: ignore[misc]
PlanningDomain = StrEnum("PlanningDomain", {name: name for name in PLANNING_DOMAINS})  # type: ignore[misc]


@app.command("speed")
def speed(
    only: list[Entry] = typer.Option(
        [],
        "--only",
        metavar="ENTRY",
        help=f"Run only these entries (repeatable): {', '.join(SPEED_ENTRIES)}; "
        f"{', '.join(OPT_IN_ENTRIES)} only when named.",
    ),
    examples: int = typer.Option(
        SpeedOptions.examples, "--examples", min=1, help="Generated examples for the scoring entry."
    ),
    rules: int = typer.Option(
        SpeedOptions.rules, "--rules", min=1, help="Generated rules for the scoring entry."
    ),
    plan_timeout: float = typer.Option(
        SpeedOptions.plan_timeout,
        "--plan-timeout",
        metavar="S",
        min=0.1,
        help="CPU seconds per problem and planner in the planning-scale and planning-table entries (a "
        "CPU limit, so the "
        "machine's load does not decide what finishes).",
    ),
    mode: PlanMode = typer.Option(
        PlanMode(SpeedOptions.mode),
        "--mode",
        help="planning-scale: nesyc's planning mode (see nesyc plan --help); auto (not plan's optimal, on "
        "purpose: every problem gets an answer within the limit) proves shortest where it can in half the "
        "limit and labels the plans it could not prove.",
    ),
    baseline: bool = typer.Option(
        False,
        "--baseline",
        help="planning-scale: also nesyc as it planned before its restorers' cut of relevance (an add counts "
        "only where it may follow a deleter; same --mode), just before nesyc on each problem, so both sides "
        "meet the same machine load.",
    ),
    seed: int = options.SEED,
    output: str = options.OUTPUT,
    verbose: int = options.VERBOSE,
) -> None:
    """Measure speed in one run and print ratios; JSON lines on stdout, a table on stderr.

    \b
      nesyc bench speed
      nesyc bench speed --only scoring --examples 5000 -o speed.jsonl
      nesyc bench speed --only planning -v
      nesyc bench speed --only scale  # induce on 5..80 collected episodes: CPU, peak MB, growth
      nesyc bench speed --only planning-scale --plan-timeout 10 -o scale.jsonl
      nesyc bench speed --only planning-scale --baseline -v  # without the restorers' cut too
      nesyc bench speed --only planning-table -v  # issue #17's table problems, labelled
    """
    import json

    from nesyc_cli.console import info, status
    from nesyc_cli.formats.records import check_writable, write_output

    check_writable(output)
    settings = SpeedOptions(examples, rules, seed, plan_timeout, mode.value, baseline)
    lines = []
    for name in chosen_entries(only):
        entry = SPEED_ENTRIES[name]
        with status(f"bench {name}"):
            result = entry.measure(settings)
        for line in entry.describe(result, verbose):
            info(line)
        lines.append(json.dumps({"entry": name, "seed": seed, **result}))
    write_output(output, "\n".join(lines) + "\n")


TEXT_ENVS = ["household", "virtualhome", "crafting"]
ENVS = typer.Option(TEXT_ENVS, "--env", help="Environment (repeatable).")
ROWS_OUTPUT = typer.Option(None, "-o", "--output", metavar="FILE", help="Write the rows (JSONL) here.")

EXECUTOR = typer.Option(
    "local",
    "--executor",
    help="Where sweep cells run: local (processes on this machine) or ray (pip install 'nesyc[ray]').",
)
ADDRESS = typer.Option(
    None,
    "--address",
    metavar="ADDR",
    help="Ray cluster address (ray://HOST:10001 or auto); default: start Ray here.",
)
WORKERS = typer.Option(
    1, "--workers", "-j", min=1, help="Cells run at once (processes, or Ray CPUs when local)."
)
EXPERIENCES = typer.Option(
    "complete",
    "--experiences",
    metavar="SET",
    help="Seed experience set: complete, noisy or imperfect (experiences/ENV_SET.jsonl); "
    "CLMASP, ProgPrompt and AutoGen get expert knowledge of matching quality.",
)
ACTING_MODEL = typer.Option(
    None,
    "--llm",
    metavar="MODEL",
    help="The model the LLM baselines and the Table 5 planners act with (litellm model string); "
    "with it the default methods are all of them.",
)


def _acting_model(llm: str | None, api_base: str | None, no_cache: bool, max_calls: int) -> dict | None:
    """The `LLMConfig` fields of the methods that act with a model; None without --llm."""
    if not llm:
        return None
    return {"model": llm, "api_base": api_base, "use_cache": not no_cache, "max_calls": max_calls}


@app.command("tasks")
def tasks(
    env: list[str] = ENVS,
    setting: list[Setting] = typer.Option(
        list(Setting), "--setting", help="Setting (repeatable; default all)."
    ),
    method: list[Method] = typer.Option(
        [],
        "--method",
        "-m",
        help="Method (repeatable; default nesyc, clmasp and norefine, and with --llm every method).",
    ),
    observability: list[Observability] = typer.Option(
        [Observability.PARTIAL],
        "--observability",
        help="Observability (repeatable): partial (default, the paper's POMDP: only what is in view, "
        "so the agent searches) or full (every observation says the whole state).",
    ),
    episodes: int = typer.Option(5, "--episodes", "-n", min=1, help="Episodes per seed and cell."),
    seeds: int = typer.Option(
        3,
        "--seeds",
        min=1,
        help="Seeds per cell (more than run's 1 on purpose: the table's std is over seeds).",
    ),
    seed: int = options.SEED,
    experiences: str = EXPERIENCES,
    output: str = typer.Option(
        None, "-o", "--output", metavar="FILE", help="Write the table rows (JSONL) here instead of stdout."
    ),
    tables: str = typer.Option(
        "bench-tasks",
        "--tables",
        metavar="DIR",
        help="Results folder: table1.json, .md, .png, and cells/ (one JSON per finished run; reruns skip them).",
    ),
    executor: str = EXECUTOR,
    address: str = ADDRESS,
    workers: int = WORKERS,
    verbose: int = options.VERBOSE,
    envs: str = typer.Option(None, "--envs", hidden=True, help="Old form: comma-separated --env."),
    settings: str = typer.Option(
        None, "--settings", hidden=True, help="Old form: comma-separated --setting."
    ),
    methods: str = typer.Option(None, "--methods", hidden=True, help="Old form: comma-separated --method."),
    out: str = typer.Option(None, "--out", hidden=True, help="Old name of --tables."),
    llm: str = ACTING_MODEL,
    api_base: str = options.API_BASE,
    no_cache: bool = options.NO_CACHE,
    llm_max_calls: int = options.LLM_MAX_CALLS,
) -> None:
    """Lay out the paper's Table 1 (SR/GC/Step ± std over seeds) and save JSON, markdown and a PNG chart.

    A line per table row on stderr; -v adds a line per episode, -vv every step (with --workers 1).
    Each run seed of each row is a sweep cell kept in DIR/cells/: an interrupted sweep resumes.

    \b
      nesyc bench tasks --episodes 5 --seeds 3
      nesyc bench tasks --observability partial --observability full --tables results/
      nesyc bench tasks --env household --setting high -m nesyc -m clmasp --tables results/ -o rows.jsonl
      nesyc bench tasks --env household --setting static --methods react,autogen,nesyc --llm openai/gpt-4o
      nesyc bench tasks --experiences noisy --workers 2 --tables results/
      nesyc bench tasks --executor ray --address auto --tables results/
    """
    from pathlib import Path

    from nesyc_cli.bench import tasks
    from nesyc_cli.bench.robustness import experience_file
    from nesyc_cli.bench.sweep import Executor, SweepStats, record_invocation
    from nesyc_cli.console import info
    from nesyc_cli.formats.records import check_writable, dumps_jsonl, write_output
    from nesyc_cli.vocabulary import choose

    check_writable(output)
    env = _split(envs) if envs else env
    setting = [choose(Setting, s, "setting") for s in _split(settings)] if settings else setting

    method = [choose(Method, m, "method") for m in _split(methods)] if methods else method
    method = method or (list(Method) if llm else list(OFFLINE_METHODS))
    for name in env:
        experience_file(name, experiences)
    run_on, stats, results = Executor(executor, workers, address), SweepStats(), Path(out or tables)
    rows = tasks.run_table(
        env,
        setting,
        method,
        episodes,
        seeds,
        seed,
        info,
        verbose,
        experiences,
        results,
        run_on,
        stats,
        llm=_acting_model(llm, api_base, no_cache, llm_max_calls),
        observability=observability,
    )
    for path in tasks.save(rows, results):
        info(f"wrote {path}")
    record_invocation(results, "tasks", seed, stats, run_on)
    info(f"cells: {stats.computed} run, {stats.skipped} kept from before; {stats.cpu_seconds:.1f} s CPU")
    info(tasks.markdown(rows))
    write_output(output, dumps_jsonl(rows))


@app.command("robustness")
def robustness(
    env: list[str] = ENVS,
    setting: Setting = typer.Option(Setting.STATIC, "--setting", help="Setting of the runs."),
    method: list[Method] = typer.Option(
        [],
        "--method",
        "-m",
        help="Method (repeatable; default nesyc, clmasp and norefine, the ones that need no model, "
        "and with --llm every method).",
    ),
    experiences: list[str] = typer.Option(
        ["complete", "noisy", "imperfect"], "--experiences", metavar="SET", help="Seed sets (repeatable)."
    ),
    episodes: int = typer.Option(5, "--episodes", "-n", min=1, help="Episodes per seed and cell."),
    seeds: int = typer.Option(
        3, "--seeds", min=1, help="Seeds per row (more than run's 1 on purpose: the std is over seeds)."
    ),
    seed: int = options.SEED,
    results: str = typer.Option(
        "bench-results", "--results", metavar="DIR", help="Results folder: table2.*, cells/, runs.jsonl."
    ),
    executor: str = EXECUTOR,
    address: str = ADDRESS,
    workers: int = WORKERS,
    output: str = typer.Option(
        None, "-o", "--output", metavar="FILE", help="Write the table rows (JSONL) here instead of stdout."
    ),
    llm: str = ACTING_MODEL,
    api_base: str = options.API_BASE,
    no_cache: bool = options.NO_CACHE,
    llm_max_calls: int = options.LLM_MAX_CALLS,
) -> None:
    """The paper's Table 2: SR/GC/Step on the complete, noisy and imperfect seed sets.

    CLMASP, ProgPrompt and AutoGen get the expert knowledge degraded the same way (see
    nesyc_cli/bench/robustness.py).

    \b
      nesyc bench robustness --episodes 5 --seeds 3 --results results/
      nesyc bench robustness --env crafting -m nesyc -m clmasp -n 2 --seeds 1 --workers 2
      nesyc bench robustness -m nesyc -m progprompt -m clmasp --llm openai/gpt-4o --results results/
    """
    from pathlib import Path

    from nesyc_cli.bench import robustness, tasks
    from nesyc_cli.bench.sweep import Executor, SweepStats, record_invocation
    from nesyc_cli.console import info
    from nesyc_cli.formats.records import check_writable, dumps_jsonl, write_output

    check_writable(output)
    for name in env:
        for quality in experiences:
            robustness.experience_file(name, quality)
    run_on, stats, folder = Executor(executor, workers, address), SweepStats(), Path(results)
    model = _acting_model(llm, api_base, no_cache, llm_max_calls)
    method = method or (list(Method) if llm else list(OFFLINE_METHODS))
    rows = []
    for quality in experiences:
        rows += tasks.run_table(
            env, [setting], method, episodes, seeds, seed, info, 0, quality, folder, run_on, stats, model
        )
    for path in robustness.save(rows, folder):
        info(f"wrote {path}")
    record_invocation(folder, "robustness", seed, stats, run_on)
    info(robustness.markdown(rows))
    write_output(output, dumps_jsonl(rows))


@app.command("goals")
def goals(
    env: list[str] = ENVS,
    scenes: int = typer.Option(
        20, "--scenes", min=1, help="Generated scenes per env (a task per task type)."
    ),
    seed: int = options.SEED,
    llm: str = options.LLM_MODEL,
    no_cache: bool = options.NO_CACHE,
    output: str = options.OUTPUT,
    verbose: int = options.VERBOSE,
) -> None:
    """Goal-parse accuracy on the paraphrase bank: held-out and train phrasings, exact goal match.

    A JSON line per env on stdout; -v adds the first misreadings on stderr.

    \b
      nesyc bench goals
      nesyc bench goals --env household --scenes 50 -v
    """
    import json

    from nesyc_cli.bench.goal_parse import accuracy
    from nesyc_cli.bench.tasks import describe_goal_parse
    from nesyc_cli.console import info
    from nesyc_cli.formats.records import check_writable, write_output
    from nesyc_cli.llm import report_usage

    check_writable(output)
    client = options.llm_client(llm, no_cache)
    lines = []
    for name in env:
        result = accuracy(name, scenes, seed, client)
        info(f"{name}: goal parse {describe_goal_parse(result)}")
        for miss in [m for r in result.values() for m in r["misread"]] if verbose else []:
            info(f"  misread {miss['instruction']!r}: {miss['parsed']} (goal {miss['goal']})")
        lines.append(
            json.dumps({"env": name, "scenes": scenes, "seed": seed, "parser": llm or "offline", **result})
        )
    report_usage(client)
    write_output(output, "\n".join(lines) + "\n")


@app.command("learning")
def learning(
    domain: list[str] = typer.Option(
        [], "--domain", "-d", help="A STRIPS domain under envs/strips (repeatable; default all)."
    ),
    trajectories: list[int] = typer.Option(
        list(LearningOptions.counts), "--trajectories", "-n", min=1, help="Trajectory counts (repeatable)."
    ),
    noise: list[str] = typer.Option(
        list(LearningOptions.noises),
        "--noise",
        help=f"Kinds of noise (repeatable): {', '.join(NOISES)}; each but clean makes 10 % of the steps "
        "wrong (collect --noise-kind).",
    ),
    wander: float = typer.Option(
        LearningOptions.wander,
        "--wander",
        min=0.0,
        max=1.0,
        help="Chance per training step of an applicable action drawn at random instead of the plan's "
        "next one (collect --wander, whose default is 0: the plain expert; this one differs on purpose); "
        "the held-out states are collected without. "
        "0 gives the plain expert, whose steps in one fixed order leave habits (a fact an earlier step "
        "adds holds at every later success) that learning offline cannot tell from preconditions.",
    ),
    seed: int = options.SEED,
    output: str = options.OUTPUT,
    verbose: int = options.VERBOSE,
) -> None:
    """Learning curves: precision and recall of learned preconditions against the number of trajectories.

    Rules learned from the first N trajectories on each domain's problem.pddl are scored exhaustively on
    held-out states of the same problem and of problem2.pddl (other objects). A JSON line per domain, noise
    and count on stdout, and the mean table on stderr; -v adds a line per domain.

    \b
      nesyc bench learning
      nesyc bench learning -d hanoi -d spanner -n 2 -n 10 --noise clean -o curves.jsonl
      nesyc bench learning -n 10 --wander 0
    """
    from nesyc_cli.bench.learning import learning_curves, strips_domains, table
    from nesyc_cli.console import info, status
    from nesyc_cli.errors import UsageError
    from nesyc_cli.formats.records import check_writable, dumps_jsonl, write_output

    check_writable(output)
    unknown = sorted(set(domain) - set(strips_domains())) + sorted(set(noise) - set(NOISES))
    if unknown:
        raise UsageError(
            f"unknown domain or noise {', '.join(unknown)}: choose from {', '.join(strips_domains())} "
            f"and {', '.join(NOISES)}"
        )
    settings = LearningOptions(tuple(domain), tuple(trajectories), tuple(noise), seed, wander)
    with status("bench learning"):
        result = learning_curves(settings, say=info if verbose else lambda _m: None)
    for line in table(result):
        info(line)
    rows = [{"seed": seed, "wander": wander, **row} for row in result["rows"]]
    write_output(output, dumps_jsonl(rows))


def _split(text: str) -> list[str]:
    return [t.strip() for t in text.split(",") if t.strip()]


RESULTS = typer.Option(
    "bench-results",
    "--results",
    metavar="DIR",
    help="Results folder: NAME.json, .md, .png, cells/ (one JSON per finished cell; reruns skip them), runs.jsonl.",
)
HELD_OUT_HELP = (
    "Static episodes to run the learned rules on, kept fixed (SR/GC); 0 skips the runs. Fewer than "
    "run's 5 on purpose: each cell's point is its rules, the runs only check them."
)
HELD_OUT_EPISODES = typer.Option(3, "--episodes", "-n", min=0, help=HELD_OUT_HELP)
GENERATOR_MODEL = typer.Option(
    None, "--llm", metavar="MODEL", help="Also the llm and hybrid generators with this litellm model."
)


def _finish(name: str, rows: list[dict], folder, seed: int, stats, run_on, output: str | None) -> None:
    from nesyc_cli.bench.experiments import save_experiment
    from nesyc_cli.bench.sweep import record_invocation
    from nesyc_cli.console import info
    from nesyc_cli.formats.records import dumps_jsonl, write_output

    for path in save_experiment(name, rows, folder):
        info(f"wrote {path}")
    record_invocation(folder, name, seed, stats, run_on)
    info(f"cells: {stats.computed} run, {stats.skipped} kept from before; {stats.cpu_seconds:.1f} s CPU")
    info((folder / f"{name}.md").read_text(encoding="utf-8"))
    write_output(output, dumps_jsonl(rows))


def _setup(output: str | None, results: str, executor: str, workers: int, address: str | None):
    from pathlib import Path

    from nesyc_cli.bench.sweep import Executor, SweepStats
    from nesyc_cli.formats.records import check_writable

    check_writable(output)
    return Path(results), Executor(executor, workers, address), SweepStats()


@app.command("rule-quality")
def rule_quality(
    env: list[str] = ENVS,
    llm: str = GENERATOR_MODEL,
    episodes: int = HELD_OUT_EPISODES,
    seed: int = options.SEED,
    results: str = RESULTS,
    executor: str = EXECUTOR,
    address: str = ADDRESS,
    workers: int = WORKERS,
    output: str = ROWS_OUTPUT,
) -> None:
    """Rule quality per generator (paper Table 3 and its appendix table): TP/FP/TN/FN, precision,
    recall, F1, specificity, accuracy and HI on held-out examples, rule F1 against the true rules and
    SR/GC, after the first interpretation step and after the last.

    \b
      nesyc bench rule-quality --results results/
      nesyc bench rule-quality --env household --llm ollama/llama3 --workers 2
    """
    from nesyc_cli.bench import experiments

    folder, run_on, stats = _setup(output, results, executor, workers, address)
    rows = experiments.run_rule_quality(env, llm, episodes, seed, folder, run_on, stats)
    _finish("rule_quality", rows, folder, seed, stats, run_on, output)


@app.command("categories")
def categories(
    env: list[str] = ENVS,
    llm: str = GENERATOR_MODEL,
    episodes: int = HELD_OUT_EPISODES,
    seed: int = options.SEED,
    results: str = RESULTS,
    executor: str = EXECUTOR,
    address: str = ADDRESS,
    workers: int = WORKERS,
    output: str = ROWS_OUTPUT,
) -> None:
    """Rule F1 per dynamics-predicate category (Attribute, Status, Spatiality; the paper's
    tab:ana:cat and fig:ana:cat), initial (first step) against updated (last step). Shares its cells
    with rule-quality.

    \b
      nesyc bench categories --results results/
    """
    from nesyc_cli.bench import experiments

    folder, run_on, stats = _setup(output, results, executor, workers, address)
    rows = experiments.run_rule_quality(env, llm, episodes, seed, folder, run_on, stats)
    _finish("categories", rows, folder, seed, stats, run_on, output)


@app.command("ablations")
def ablations(
    env: list[str] = ENVS,
    experiences: list[str] = typer.Option(
        ["complete", "noisy"], "--experiences", metavar="SET", help="Seed sets (repeatable)."
    ),
    episodes: int = HELD_OUT_EPISODES,
    seed: int = options.SEED,
    results: str = RESULTS,
    executor: str = EXECUTOR,
    address: str = ADDRESS,
    workers: int = WORKERS,
    output: str = ROWS_OUTPUT,
    llm: str = typer.Option(
        None,
        "--llm",
        metavar="MODEL",
        help="Also Table 5's model rows with this litellm model: the llm generator with and without "
        "l_sub, and the LLM planners in place of the ASP solver.",
    ),
    api_base: str = options.API_BASE,
) -> None:
    """Ablations (paper Table 5's layout): without label repair, without the STRIPS priors (types,
    deletes, the Bayes factor), the safe bias against the general one; with --llm also w/o l_sub and
    the LLM planners in place of the ASP solver. Rule quality and SR/GC on static episodes.

    \b
      nesyc bench ablations --results results/
      nesyc bench ablations --env household --experiences noisy -n 5
      nesyc bench ablations --env household --experiences complete --llm openai/gpt-4o
    """
    from nesyc_cli.bench import experiments
    from nesyc_cli.bench.robustness import experience_file

    for name in env:
        for quality in experiences:
            experience_file(name, quality)
    folder, run_on, stats = _setup(output, results, executor, workers, address)
    rows = experiments.run_ablations(
        env, experiences, episodes, seed, folder, run_on, stats, llm=llm, api_base=api_base
    )
    _finish("ablations", rows, folder, seed, stats, run_on, output)


@app.command("scaling")
def scaling(
    env: list[str] = ENVS,
    sizes: list[int] = typer.Option(
        [25, 50, 100, 200, 400],
        "--examples",
        min=1,
        help="Numbers of seed-set examples to learn from (repeatable).",
    ),
    planning: bool = typer.Option(
        True,
        "--planning/--no-planning",
        help="Also the planning curves (planning_scaling.json, .md, .png): CPU time against objects and "
        "plan length, nesyc beside pyperplan and Fast Downward; minutes at the default --plan-timeout.",
    ),
    planning_domain: list[PlanningDomain] = typer.Option(
        list(PlanningDomain),
        "--planning-domain",
        help="Domains of the planning curves (repeatable; default all).",
    ),
    plan_timeout: float = typer.Option(
        10.0, "--plan-timeout", metavar="S", min=0.1, help="CPU seconds per problem and planner."
    ),
    seed: int = options.SEED,
    results: str = RESULTS,
    executor: str = EXECUTOR,
    address: str = ADDRESS,
    workers: int = WORKERS,
    output: str = ROWS_OUTPUT,
) -> None:
    """Induction CPU time and rule quality against the number of examples, and planning time against
    objects and plan length (tables and plots).

    \b
      nesyc bench scaling --results results/
      nesyc bench scaling --env household --examples 50 --examples 200 --no-planning
      nesyc bench scaling --planning-domain gripper --plan-timeout 5
    """
    from nesyc_cli.bench import experiments

    folder, run_on, stats = _setup(output, results, executor, workers, address)
    rows = experiments.run_scaling(env, sizes, seed, folder, run_on, stats)
    if planning:
        curves = experiments.run_planning_scaling(planning_domain, plan_timeout, seed)
        _save_only("planning_scaling", curves, folder)
    _finish("scaling", rows, folder, seed, stats, run_on, output)


def _save_only(name: str, rows: list[dict], folder) -> None:
    from nesyc_cli.bench.experiments import save_experiment
    from nesyc_cli.console import info

    for path in save_experiment(name, rows, folder):
        info(f"wrote {path}")
    info((folder / f"{name}.md").read_text(encoding="utf-8"))


@app.command("phases")
def phases(
    env: list[str] = ENVS,
    count: int = typer.Option(8, "--phases", min=1, help="Phases per scenario (the paper has 8)."),
    episodes: int = typer.Option(
        2, "--episodes", "-n", min=1, help="Episodes per phase (fewer than run's 5 on purpose: 8 phases)."
    ),
    zero_shot: int = typer.Option(
        3, "--zero-shot", min=0, help="Held-out static tasks for each phase's fixed rules; 0 skips them."
    ),
    held_out: int = typer.Option(
        4, "--held-out", min=1, help="Held-out episodes whose examples the rule F1 is measured on."
    ),
    seed: int = options.SEED,
    results: str = RESULTS,
    executor: str = EXECUTOR,
    address: str = ADDRESS,
    workers: int = WORKERS,
    output: str = ROWS_OUTPUT,
) -> None:
    """Continual phases: per phase SR/GC, zero-shot SR/GC on held-out tasks, rule F1 against the
    phase's true rules and Δ; each phase's rules and diff as phases/ENV/phase_K.lp and .diff.

    \b
      nesyc bench phases --results results/
      nesyc bench phases --env crafting --phases 4 -n 1 --workers 2
    """
    from nesyc_cli.bench import phases as scenario
    from nesyc_cli.bench.sweep import Cell, record_invocation, run_sweep
    from nesyc_cli.console import info
    from nesyc_cli.formats.records import dumps_jsonl, write_output

    folder, run_on, stats = _setup(output, results, executor, workers, address)
    cells = [
        Cell(
            "phases",
            {
                "env": name,
                "phases": count,
                "episodes": episodes,
                "zero_shot": zero_shot,
                "held_out_examples": held_out,
                "seed": seed,
            },
        )  # fmt: skip
        for name in env
    ]
    rows = scenario.rows_of(run_sweep(cells, scenario.phases_cell, folder, run_on, stats), env)
    for path in scenario.save(rows, folder):
        info(f"wrote {path}")
    record_invocation(folder, "phases", seed, stats, run_on)
    info(scenario.markdown(rows))
    write_output(output, dumps_jsonl({k: v for k, v in r.items() if k != "rule_file"} for r in rows))
