"""`nesyc run`: the continual agent (paper Algorithm 2) and its baselines on an environment."""

from __future__ import annotations

import json

import typer

from nesyc_cli.cli import options


def run(
    env: str = typer.Option(
        "household",
        "--env",
        help="household, virtualhome, crafting, tabletop or pddl:DOMAIN.pddl:PROBLEM.pddl.",
    ),
    setting: str = typer.Option("static", "--setting", help="static, low or high (dynamic)."),
    episodes: int = typer.Option(5, "--episodes", "-n", min=1, help="Episodes per seed."),
    seed: int = options.SEED,
    seeds: int = typer.Option(
        1, "--seeds", min=1, help="Run under this many consecutive seeds; std is over seeds."
    ),
    method: str = typer.Option(
        "nesyc",
        "--method",
        "-m",
        help="nesyc: learn and refine; clmasp: the env's expert static rules, never "
        "refined; norefine: rules learned once from the seed set.",
    ),
    experiences: str = typer.Option(
        None,
        "--experiences",
        metavar="EXP.jsonl",
        help="Experience set T (default: the env's shipped complete seed set).",
    ),
    rules: str = typer.Option(None, "--rules", metavar="R.lp", help="Start from these rules instead."),
    log: str = typer.Option(
        None,
        "--log",
        metavar="RUN.jsonl",
        help="Write every episode as an experience line (readable by parse and refine).",
    ),
    save_rules: str = typer.Option(
        None, "--save-rules", metavar="FILE.lp", help="Write the final rules here."
    ),
    as_json: bool = typer.Option(False, "--json", help="Print the summary and episodes as JSON on stdout."),
    alpha: float = options.ALPHA,
    lam: float = typer.Option(
        0.3,
        "--lambda",
        min=0.0,
        max=1.0,
        help="Weight of T against working memory M when refining (low favours M).",
    ),
    max_steps: int = typer.Option(40, "--max-steps", min=1, help="Actions per episode at most."),
    max_horizon: int = typer.Option(25, "--max-horizon", min=1, help="Longest plan the planner searches."),
    render_dir: str = typer.Option(
        None,
        "--render",
        metavar="DIR",
        help="tabletop: save a PNG per step and a contact sheet per episode here.",
    ),
    verbose: bool = typer.Option(False, "--verbose", "-v", help="Print every action and refinement."),
    llm: str = typer.Option(
        None, "--llm", metavar="MODEL", help="Parse observations with this model instead of the templates."
    ),
    no_cache: bool = options.NO_CACHE,
) -> None:
    """Run the NeSyC agent (or a baseline) and report SR, GC and Step (paper Table 1).

    \b
      nesyc run --env household --setting high --episodes 5 --seed 0 -v
      nesyc run --env crafting --method clmasp --seeds 3 --json > clmasp.json
      nesyc run --env household --setting low --log run.jsonl && nesyc refine rules.lp run.jsonl
    """
    from nesyc_cli.agent import agent
    from nesyc_cli.console import info
    from nesyc_cli.envs import SETTINGS, env_id_and_kwargs
    from nesyc_cli.errors import UsageError
    from nesyc_cli.formats.records import check_readable, check_writable, dumps_jsonl, write_output

    if setting not in SETTINGS:
        raise UsageError(f"unknown setting {setting!r}: choose {', '.join(SETTINGS)}")
    _, env_files = env_id_and_kwargs(env)
    for path in [*env_files.values(), *(p for p in (experiences, rules) if p)]:
        check_readable(path)
    for path in (log, save_rules):
        check_writable(path)
    config = agent.AgentConfig(
        method=method, alpha=alpha, lam=lam, max_steps=max_steps, max_horizon=max_horizon
    )
    config.validate()
    if render_dir and env != "tabletop":
        raise UsageError("--render works with --env tabletop")
    say = (
        info
        if verbose
        else (
            lambda m: (
                info(m)
                if not m.startswith("  ") or m.startswith("  SUCCESS") or m.startswith("  fail")
                else None
            )
        )
    )
    report = agent.run(
        env,
        setting,
        episodes,
        seed,
        method,
        seeds,
        experiences,
        rules,
        config,
        say,
        None,
        options.llm_client(llm, no_cache),
    )
    if render_dir:
        _render(report, render_dir, setting)
    if log:
        write_output(log, dumps_jsonl(e.log.to_json() for e in report.episodes))
    if save_rules and report.final_rules is not None:
        write_output(save_rules, report.final_rules.text)
    summary = report.summary()
    _table([summary])
    if as_json:
        write_output(
            None, json.dumps({"summary": summary, "episodes": [e.to_json() for e in report.episodes]}) + "\n"
        )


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
