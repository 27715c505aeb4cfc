"""`nesyc bench`: measured speed and task performance."""

from __future__ import annotations

import json
from enum import StrEnum

import typer

from nesyc_cli.bench import NOISES, SPEED_ENTRIES, LearningOptions, SpeedOptions
from nesyc_cli.cli import options
from nesyc_cli.vocabulary import Method, Setting

app = typer.Typer(no_args_is_help=True, help="Benchmarks: speed ratios from one run, and task tables.")

Entry = StrEnum("Entry", {name: name for name in SPEED_ENTRIES})  # type: ignore[misc]


@app.command("speed")
def speed(
    only: list[Entry] = typer.Option(
        [],
        "--only",
        metavar="ENTRY",
        help=f"Run only these entries (repeatable): {', '.join(SPEED_ENTRIES)}.",
    ),
    examples: int = typer.Option(
        SpeedOptions.examples, "--examples", min=1, help="Generated examples for the scoring entry."
    ),
    rules: int = typer.Option(
        SpeedOptions.rules, "--rules", min=1, help="Generated rules for the scoring entry."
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
    """
    from nesyc_cli.console import info, status
    from nesyc_cli.formats.records import check_writable, write_output

    check_writable(output)
    settings = SpeedOptions(examples, rules, seed)
    lines = []
    for name, entry in SPEED_ENTRIES.items():
        if only and name not in only:
            continue
        with status(f"bench {name}"):
            result = entry.measure(settings)
        for line in entry.describe(result, verbose):
            info(line)
        lines.append(json.dumps({"entry": name, "seed": seed, **result}))
    write_output(output, "\n".join(lines) + "\n")


TEXT_ENVS = ["household", "virtualhome", "crafting"]


@app.command("tasks")
def tasks(
    env: list[str] = typer.Option(TEXT_ENVS, "--env", help="Environment (repeatable)."),
    setting: list[Setting] = typer.Option(
        list(Setting), "--setting", help="Setting (repeatable; default all)."
    ),
    method: list[Method] = typer.Option(
        list(Method), "--method", "-m", help="Method (repeatable; default all)."
    ),
    episodes: int = typer.Option(5, "--episodes", "-n", min=1, help="Episodes per seed and cell."),
    seeds: int = typer.Option(
        3,
        "--seeds",
        min=1,
        help="Seeds per cell (more than run's 1 on purpose: the table's std is over seeds).",
    ),
    seed: int = options.SEED,
    output: str = typer.Option(
        None, "-o", "--output", metavar="FILE", help="Write the table rows (JSONL) here instead of stdout."
    ),
    tables: str = typer.Option(
        "bench-tasks", "--tables", metavar="DIR", help="Folder for table1.json, table1.md and table1.png."
    ),
    verbose: int = options.VERBOSE,
    envs: str = typer.Option(None, "--envs", hidden=True, help="Old form: comma-separated --env."),
    settings: str = typer.Option(
        None, "--settings", hidden=True, help="Old form: comma-separated --setting."
    ),
    methods: str = typer.Option(None, "--methods", hidden=True, help="Old form: comma-separated --method."),
    out: str = typer.Option(None, "--out", hidden=True, help="Old name of --tables."),
) -> None:
    """Lay out the paper's Table 1 (SR/GC/Step ± std over seeds) and save JSON, markdown and a PNG chart.

    A line per cell on stderr; -v adds a line per episode, -vv every step.

    \b
      nesyc bench tasks --episodes 5 --seeds 3
      nesyc bench tasks --env household --setting high -m nesyc -m clmasp --tables results/ -o rows.jsonl
    """
    from pathlib import Path

    from nesyc_cli.bench import tasks
    from nesyc_cli.console import info
    from nesyc_cli.formats.records import check_writable, dumps_jsonl, write_output
    from nesyc_cli.vocabulary import choose

    check_writable(output)
    env = _split(envs) if envs else env
    setting = [choose(Setting, s, "setting") for s in _split(settings)] if settings else setting
    method = [choose(Method, m, "method") for m in _split(methods)] if methods else method
    rows = tasks.run_table(env, setting, method, episodes, seeds, seed, say=info, verbosity=verbose)
    for path in tasks.save(rows, Path(out or tables)):
        info(f"wrote {path}")
    info(tasks.markdown(rows))
    write_output(output, dumps_jsonl(rows))


@app.command("goals")
def goals(
    env: list[str] = typer.Option(TEXT_ENVS, "--env", help="Environment (repeatable)."),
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
    from nesyc_cli.bench.goal_parse import accuracy
    from nesyc_cli.bench.tasks import describe_goal_parse
    from nesyc_cli.console import info
    from nesyc_cli.formats.records import check_writable, write_output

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
        help=f"Kinds of noise (repeatable): {', '.join(NOISES)}.",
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
    settings = LearningOptions(tuple(domain), tuple(trajectories), tuple(noise), seed)
    with status("bench learning"):
        result = learning_curves(settings, say=info if verbose else lambda _m: None)
    for line in table(result):
        info(line)
    write_output(output, dumps_jsonl([{"seed": seed, **row} for row in result["rows"]]))


def _split(text: str) -> list[str]:
    return [t.strip() for t in text.split(",") if t.strip()]
