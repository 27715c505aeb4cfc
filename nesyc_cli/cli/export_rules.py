"""`nesyc export-rules`: an environment's true preconditions and effects as clingo rules."""

from __future__ import annotations

import typer

from nesyc_cli.cli import options
from nesyc_cli.vocabulary import Setting


def export_rules(
    env: str = typer.Option(
        ..., "--env", help="household, virtualhome, crafting or pddl:DOMAIN.pddl:PROBLEM.pddl."
    ),
    setting: Setting = options.SETTING,
    seed: int = options.SEED,
    output: str = options.OUTPUT,
) -> None:
    """Write the ground-truth rules (expert knowledge for CLMASP, reference for rule F1), sorted by
    action, then kind (precondition, add, delete), then text. With --setting high, the rules include the
    rule shifts in force at reset of the episode --seed draws (later shifts come mid-episode).

    \b
      nesyc export-rules --env household -o rules/household.lp
      nesyc export-rules --env household --setting high --seed 3 -o shifted.lp
      nesyc export-rules --env pddl:tests/data/gripper/domain.pddl:tests/data/gripper/problem.pddl
    """
    from nesyc_cli.envs.ground_truth import expert_rules
    from nesyc_cli.formats.records import check_writable, write_output

    check_writable(output)
    write_output(output, expert_rules(env, setting, seed))


def register(app: typer.Typer) -> None:
    app.command("export-rules")(export_rules)
