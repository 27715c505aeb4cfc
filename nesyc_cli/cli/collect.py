"""`nesyc collect`: experience files from the exploring expert."""

from __future__ import annotations

import typer

from nesyc_cli.cli import options
from nesyc_cli.vocabulary import Setting


def collect(
    env: str = typer.Option(
        ...,
        "--env",
        help="household, virtualhome, crafting, tabletop (--fail-rate, --explore, --wander and --max-steps "
        "do not apply: it probes grips) or pddl:DOMAIN.pddl:PROBLEM.pddl.",
    ),
    setting: Setting = options.SETTING,
    episodes: int = typer.Option(
        10,
        "--episodes",
        "-n",
        min=1,
        help="How many episodes to write (more than run's 5 on purpose: a seed set needs many failures).",
    ),
    seed: int = options.SEED,
    output: str = options.OUTPUT,
    noise: float = typer.Option(
        0.0,
        "--noise",
        min=0.0,
        max=1.0,
        help="Share of all steps to make wrong, as --noise-kind says (a noisy experience set).",
    ),
    noise_kind: str = typer.Option(
        "flip",
        "--noise-kind",
        help="flip: the affordance label is flipped; next-state: the next state misses one of its facts "
        "or gains a spurious one; missing-fact: an observed state misses one fact.",
    ),
    omit_actions: str = typer.Option(
        "",
        "--omit-actions",
        metavar="A,B",
        help="Keep only episodes that never use these action types (imperfect set).",
    ),
    fail_rate: float = typer.Option(
        0.25,
        "--fail-rate",
        min=0.0,
        max=1.0,
        help="Chance per step that the expert tries an inadmissible action.",
    ),
    max_steps: int = typer.Option(
        None, "--max-steps", min=1, help="Step limit per episode (default: the env's)."
    ),
    explore: float = typer.Option(
        None,
        "--explore",
        min=0.0,
        max=1.0,
        help="Chance per step of a detour off the plan that ends in an action of the "
        "type seen to succeed least so far (default 0.3 for pddl:..., else 0).",
    ),
    wander: float = typer.Option(
        0.0,
        "--wander",
        min=0.0,
        max=1.0,
        help="Chance per step of an applicable action drawn at random instead of the plan's next one, "
        "so that the plan's habits (one order of its steps) are contrasted; a share of all steps, as "
        "--fail-rate is (the two add up to at most 1). A wandering expert goes on past a dead end.",
    ),
    verbose: int = options.VERBOSE,
) -> None:
    """Write experience episodes (JSONL, one a line) of an expert that follows the reference plan and
    sometimes tries an action that fails. The same options always give byte-identical output.
    -v prints a line per episode.

    \b
      nesyc collect --env household --episodes 10 --fail-rate 0.6 --explore 0.3 -o complete.jsonl
      nesyc collect --env household --noise 0.1 -o noisy.jsonl
      nesyc collect --env household --noise 0.1 --noise-kind missing-fact -o unseen.jsonl
      nesyc collect --env crafting --omit-actions recall,craftplank -o imperfect.jsonl
      nesyc collect --env pddl:tests/data/blocksworld/domain.pddl:tests/data/blocksworld/problem.pddl
    """
    from nesyc_cli.console import info, track
    from nesyc_cli.envs.collect import collect as run_collect
    from nesyc_cli.formats.records import check_writable, dumps_jsonl, write_output

    check_writable(output)
    omitted = tuple(a.strip() for a in omit_actions.split(",") if a.strip())
    if env == "tabletop":  # the scripted probes first, then other grips tried one at a time
        from nesyc_cli.envs.tabletop.collect import SEED_PROBES, collect_episodes
        from nesyc_cli.errors import UsageError

        if noise_kind != "flip":
            raise UsageError("the tabletop's noisy sets flip labels only: drop --noise-kind")

        records = collect_episodes(setting, episodes, seed, SEED_PROBES, noise, omitted)
    else:
        records = run_collect(
            env,
            setting,
            episodes,
            seed,
            noise,
            omitted,
            fail_rate,
            max_steps,
            progress=lambda items: track(items, "collecting", total=episodes),
            explore=explore,
            noise_kind=noise_kind,
            wander=wander,
        )
    write_output(output, dumps_jsonl(e.to_json() for e in records))
    steps = sum(len(e.trajectory) for e in records)
    failed = sum(not s.affordance for e in records for s in e.trajectory)
    if verbose:
        for e in records:
            failures = sum(not s.affordance for s in e.trajectory)
            info(f"  {e.episode}: {len(e.trajectory)} steps, {failures} failed: {e.instruction}")
    unplanned = sum("reference_plan_missing" in e.extra for e in records)
    note = f", {unplanned} without a reference plan" if unplanned else ""
    info(f"collected {len(records)} episodes, {steps} steps ({failed} labelled failed{note})")


def register(app: typer.Typer) -> None:
    app.command("collect")(collect)
