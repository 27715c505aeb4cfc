"""`nesyc run`: the continual agent (paper Algorithm 2) and its baselines on an environment."""

from __future__ import annotations

import typer

from nesyc_cli.cli import options
from nesyc_cli.vocabulary import (
    OFFLINE_METHODS,
    Generator,
    HypothesisPrompt,
    Method,
    Observability,
    Parser,
    PlanMode,
    Setting,
)


def run(
    env: str = typer.Option("household", "--env", help=options.ENV_HELP),
    setting: Setting = options.SETTING,
    observability: Observability = options.OBSERVABILITY,
    episodes: int = typer.Option(5, "--episodes", "-n", min=1, help="Episodes per seed."),
    seed: int = options.SEED,
    seeds: int = typer.Option(
        1, "--seeds", min=1, help="Run under this many consecutive seeds; std is over seeds."
    ),
    method: Method = options.METHOD,
    experiences: str = typer.Option(
        None,
        "--experiences",
        metavar="EXP.jsonl",
        help="Experience set T (default: the env's shipped complete seed set).",
    ),
    rules: str = typer.Option(
        None,
        "--rules",
        metavar="R.lp",
        help="Start from these rules instead "
        "(progprompt and autogen: the expert knowledge they are given, instead of the env's true rules).",
    ),
    output: str = typer.Option(
        None,
        "-o",
        "--output",
        metavar="RUN.jsonl",
        help="Write the run log here (- for stdout): every episode as an experience line, readable by "
        "parse and refine.",
    ),
    rules_out: str = typer.Option(
        None,
        "--rules-out",
        metavar="FILE.lp",
        help="Write the final rules here, with the provenance comments and section headers of induce.",
    ),
    log: str = typer.Option(None, "--log", hidden=True, help="Old name of -o/--output."),
    save_rules: str = typer.Option(None, "--save-rules", hidden=True, help="Old name of --rules-out."),
    as_json: bool = typer.Option(False, "--json", help="Print the summary and episodes as JSON on stdout."),
    alpha: float = options.ALPHA,
    lam: float = typer.Option(
        0.3,
        "--lambda",
        min=0.0,
        max=1.0,
        help="Weight of the experience set T against working memory M when refining. Below the 0.5 of "
        "induce and refine on purpose: while acting, what just happened (M) counts for more.",
    ),
    max_steps: int = typer.Option(40, "--max-steps", min=1, help="Actions per episode at most."),
    clear_memory: bool = typer.Option(
        False,
        "--clear-memory",
        help="Algorithm 2 as written: after each refinement working memory M joins T and starts empty. "
        "Off by default: M keeps the whole episode at weight 1-λ (measured in docs/architecture.md).",
    ),
    ask: bool = typer.Option(
        False,
        "--ask",
        help="Test doubtful preconditions (kept on evidence, never contrasted by a failure) when the plan "
        "without one is shorter: the agent that asks. Off by default: a wrong answer can cost a step.",
    ),
    max_horizon: int = typer.Option(
        25,
        "--max-horizon",
        min=1,
        help="Longest plan the planner searches. Below plan's 30 on purpose: the agent replans after "
        "every surprise, and each search that fails costs up to its timeout.",
    ),
    plan_timeout: float = typer.Option(
        10.0,
        "--plan-timeout",
        metavar="S",
        help="CPU seconds each plan search may take (grounding and solving) before the agent gives up on it.",
    ),
    plan_mode: PlanMode = typer.Option(
        PlanMode.OPTIMAL,
        "--plan-mode",
        help="optimal: shortest plans, or none within --plan-timeout; anytime: a first plan, shortened "
        "until --plan-timeout; auto: optimal for half of --plan-timeout, then anytime (see nesyc plan "
        "--help).",
    ),
    render_dir: str = typer.Option(
        None,
        "--render",
        metavar="DIR",
        help="tabletop: save a PNG per step and a contact sheet per episode here.",
    ),
    verbose: int = options.VERBOSE,
    generator: Generator = options.GENERATOR,
    prompt: HypothesisPrompt = options.HYPOTHESIS_PROMPT,
    parser: Parser = typer.Option(
        Parser.TEMPLATE,
        "--parser",
        "-p",
        help="How the agent reads observations and instructions: template (the env's templates) or llm "
        "(the model given by --llm).",
    ),
    parse_batch: int = typer.Option(
        1,
        "--parse-batch",
        min=1,
        metavar="K",
        help="With --parser llm: read up to K observations in one request while the plan runs as the "
        "rules predict (the agent then notices a surprise up to K-1 steps late); 1 asks once per step.",
    ),
    llm: str = typer.Option(
        None,
        "--llm",
        metavar="MODEL",
        help="The model: the LLM baselines and nesyc-naive/cot/symbcot act with it (required for them); "
        "nesyc and norefine propose rules with it under --generator llm|hybrid, and --parser llm reads "
        "observations with it.",
    ),
    no_cache: bool = options.NO_CACHE,
    llm_timeout: float = options.LLM_TIMEOUT,
    api_base: str = options.API_BASE,
    llm_option: list[str] = options.LLM_OPTIONS,
    llm_max_calls: int = options.LLM_MAX_CALLS,
    llm_max_seconds: float = options.LLM_MAX_SECONDS,
    time_limit: float = options.TIME_LIMIT,
    ground_limit: int = options.GROUND_LIMIT,
) -> None:
    """Run the NeSyC agent (or a baseline) and report SR, GC and Step (paper Table 1).

    A line per episode on stderr; -v adds every plan, action and refinement.

    \b
      nesyc run --env household --setting high --episodes 5 --seed 0 -v
      nesyc run --env crafting --method clmasp --seeds 3 --json > clmasp.json
      nesyc run --env household --setting low -o run.jsonl --rules-out rules.lp
      nesyc run --env household --observability partial -v
      nesyc run --env pddl:ferry.pddl:p1.pddl --plan-timeout 30 --max-horizon 40
      nesyc run --env pddl:sokoban.pddl:p1.pddl --plan-mode auto --plan-timeout 10
      nesyc refine rules.lp run.jsonl -o rules2.lp
      nesyc run --env virtualhome --method react --llm openai/gpt-4o-2024-08-06 --json
      nesyc run --env household --generator hybrid --llm gpt-4o --json > hybrid.json
    """
    import json

    from nesyc_cli.agent import agent, runner
    from nesyc_cli.console import info
    from nesyc_cli.envs import env_id_and_kwargs
    from nesyc_cli.errors import UsageError
    from nesyc_cli.formats.records import STDIO, check_readable, check_writable, dumps_jsonl, write_output
    from nesyc_cli.llm import report_usage

    _, env_files = env_id_and_kwargs(env)
    for path in [*env_files.values(), *(p for p in (experiences, rules) if p)]:
        check_readable(path)
    output, rules_out = output or log, rules_out or save_rules
    if as_json and output == STDIO:
        raise UsageError("--json and -o - both write to stdout; give -o a file")
    if plan_timeout <= 0:
        raise UsageError("--plan-timeout must be more than 0 seconds")
    if render_dir and env != "tabletop":
        raise UsageError("--render works with --env tabletop")
    for path in (output, rules_out):
        check_writable(path)
    if llm and method in OFFLINE_METHODS and generator == Generator.SYMBOLIC and parser != Parser.LLM:
        raise UsageError(
            f"--llm is used by --method {method} only with --generator llm|hybrid or --parser llm; "
            "add one of them"
        )
    options.apply_limits(time_limit, ground_limit)
    config = runner.RunConfig(
        env,
        setting,
        episodes,
        seed,
        seeds,
        experiences,
        rules,
        agent.AgentConfig(
            method=method,
            alpha=alpha,
            lam=lam,
            max_steps=max_steps,
            max_horizon=max_horizon,
            plan_timeout=plan_timeout,
            plan_mode=plan_mode.value,
            generator=generator,
            prompt=prompt,
            parser=parser,
            clear_memory=clear_memory,
            ask=ask,
            parse_batch=parse_batch,
        ),
        observability=observability,
    )
    say = agent.Reporter(info, agent.EPISODES + verbose)
    client = options.llm_client(
        llm, no_cache, llm_timeout, api_base, llm_option, llm_max_calls, llm_max_seconds
    )
    report = runner.run(config, say, client)
    if render_dir:
        _render(report, render_dir, setting)
    if output:
        write_output(output, dumps_jsonl(e.log.to_json() for e in report.episodes))
    if rules_out:
        write_output(rules_out, report.final_rule_file)
    summary = report.summary()
    _table([summary])
    usage = report_usage(client)
    if as_json:
        payload = {"summary": summary, "episodes": [e.to_json() for e in report.episodes]}
        write_output(None, json.dumps({**payload, "llm": usage}) + "\n")  # null without a model


def _render(report, directory: str, setting: str) -> None:
    """Replay each episode's commands in a rendering env (same seed, same draws) and save the pictures."""
    from pathlib import Path

    from nesyc_cli.console import info
    from nesyc_cli.envs import make_env
    from nesyc_cli.envs.tabletop.render import render_episode

    for episode in report.episodes:
        out = Path(directory) / episode.episode.replace("/", "_")
        out.mkdir(parents=True, exist_ok=True)
        env = make_env("tabletop", setting, render_mode="rgb_array")
        try:
            env.reset(seed=episode.seed)
            paths = render_episode(env, [s.action for s in episode.log.trajectory], out)
        finally:
            env.close()
        info(f"rendered {len(paths)} pictures of {episode.episode} into {out}")


def _table(rows: list[dict]) -> None:
    from rich.table import Table

    from nesyc_cli.console import err

    table = Table(title="NeSyC results (mean ± std over " + rows[0]["std_over"] + ")")
    for column in ("env", "setting", "method", "n", "SR", "GC", "Step", "refined", "rules"):
        table.add_column(column, no_wrap=True)
    for r in rows:
        table.add_row(
            r["env"],
            r["setting"],
            r["method"],
            str(r["episodes"]),
            *(f"{r[k]['mean']:.1f}±{r[k]['std']:.1f}" for k in ("sr", "gc", "step")),
            str(r["refinements"]),
            f"{r['rules_before']}→{r['rules_after']}",
        )
    err.print(table)


def register(app: typer.Typer) -> None:
    app.command("run")(run)
