"""`nesyc plan`: the task planner Ψ_plan."""

from __future__ import annotations

from pathlib import Path

import typer

from nesyc_cli.cli import options
from nesyc_cli.vocabulary import PlanMode


def plan(
    rules: str = typer.Option(..., "--rules", metavar="R.lp", help="Rule program (DESIGN.md conventions)."),
    state: str = typer.Option(
        None,
        "--state",
        metavar="STATE",
        help="Facts file (holds(F,0). are fluents; other atoms are fluents when the rules "
        "use them inside holds/2, else statics), or a JSONL example/experience line, "
        "or - for stdin.",
    ),
    problem: str = typer.Option(
        None,
        "--problem",
        metavar="P.pddl",
        help="Plan from a PDDL problem instead of --state: its init is the state, its goal the goal.",
    ),
    domain: str = typer.Option(
        None,
        "--domain",
        metavar="D.pddl",
        help="The domain of --problem (default: domain.pddl beside the problem); it gives the types.",
    ),
    goal: str = typer.Option(
        None,
        "--goal",
        metavar="GOAL",
        help='Goal atoms ("on(a,b), clear(c)") or a file of them; with --env, an '
        'instruction. Default: the "goal" of a JSONL state line.',
    ),
    max_horizon: int = typer.Option(
        30, "--max-horizon", metavar="H", min=0, help="Longest plan searched for, in steps."
    ),
    timeout: float = typer.Option(
        120.0,
        "--timeout",
        metavar="S",
        min=0.0,
        help="Give up after this many seconds of grounding and solving; 0 for no limit.",
    ),
    ground_limit: int = options.GROUND_LIMIT,
    mode: PlanMode = options.PLAN_MODE,
    text: bool = typer.Option(
        False,
        "--text",
        help="Print one command per line instead of JSONL "
        "(rendered with the env's action templates when --env is given).",
    ),
    env: str = typer.Option(
        None,
        "--env",
        metavar="ENV",
        help="Environment name, pddl:DOMAIN.pddl:PROBLEM.pddl or a templates.yaml path, whose "
        "templates parse an instruction goal and render --text commands.",
    ),
    line: int = typer.Option(
        None,
        "--line",
        metavar="N",
        min=1,
        help="Line of a JSONL state file to plan from (needed when it has several).",
    ),
    from_end: bool = typer.Option(
        False,
        "--from-end",
        help="For an experience line: plan from the last "
        "step's next_state instead of the first step's state.",
    ),
    output: str = options.OUTPUT,
) -> None:
    """Find a shortest plan with the rules, from a state to a goal, by incremental clingo solving.

    Prints one JSON object per action, {"step": 0, "action": "unstack(c,a)"}, or with --text one
    command per line. Exits 1 with the limit hit when there is no plan.

    \b
      nesyc plan --rules blocks.lp --state state.lp --goal "on(a,b), on(b,c)"
      nesyc plan --rules learned.lp --state episode.jsonl --text --env household
      nesyc parse exp.jsonl | nesyc plan --rules r.lp --state - --line 3 --goal "holding(book_1)"
      nesyc plan --rules gripper.lp --problem tests/data/gripper/problem.pddl
      nesyc plan --rules gripper.lp --problem p.pddl --mode auto --timeout 10
    """
    from nesyc_cli import asp
    from nesyc_cli.console import info
    from nesyc_cli.envs import load_templates
    from nesyc_cli.errors import PlanningError, UsageError
    from nesyc_cli.formats.records import check_writable, dumps_jsonl, read_text, source_name, write_output
    from nesyc_cli.planning import planner

    check_writable(output)
    if (state is None) == (problem is None):
        raise UsageError("give either --state or --problem")
    if domain is not None and problem is None:
        raise UsageError("--domain goes with --problem")
    if goal == "-" and state == "-":
        raise UsageError("--state and --goal cannot both read stdin")
    if rules == "-" and "-" in (state, goal):
        raise UsageError("only one input can be - (stdin): give --rules as a file")
    options.apply_limits(timeout, ground_limit)
    program = asp.load_rule_file(rules)
    options.warn_if_no_action_rules(program, "<stdin>" if rules == "-" else rules)
    fluents = planner.translate(program).fluents
    if problem is not None:
        task = _problem_task(problem, domain)
    else:
        task = planner.read_state(
            read_text(state), source_name(state), fluents, line=line, start=not from_end
        )
    templates = load_templates(env) if env else None
    goal_atoms = _goal(goal, task, templates, env)
    result = planner.plan(
        program,
        task.state,
        task.statics,
        goal_atoms,
        max_horizon=max_horizon,
        timeout=timeout or None,
        mode=mode.value,
    )
    if not result.found:
        raise PlanningError(result.reason)
    if text:
        lines = [(templates.render_action(a) if templates else None) or a for a in result.actions]
        write_output(output, "".join(f"{c}\n" for c in lines))
    else:
        write_output(output, dumps_jsonl({"step": i, "action": a} for i, a in enumerate(result.actions)))
    if not result.actions:
        info("the goal already holds in this state: empty plan")
    else:
        n = len(result.actions)
        proof = "shortest" if result.optimal else "not proved shortest: --timeout ran out while shortening"
        info(f"plan: {n} step{'s' if n != 1 else ''} ({proof}), {result.seconds:.3f}s")


def _problem_task(problem: str, domain: str | None):
    """The init of a PDDL problem as fluents and statics (types included), and its goal."""
    from nesyc_cli.envs.pddl_engine import Task, load_domain, load_problem
    from nesyc_cli.errors import UsageError
    from nesyc_cli.planning import planner

    if domain is None:
        beside = Path(problem).parent / "domain.pddl"
        if not beside.is_file():
            raise UsageError(f"no {beside} beside the problem; give its domain with --domain D.pddl")
        domain = str(beside)
    pddl_domain = load_domain(domain)
    pddl_problem = load_problem(problem, pddl_domain)
    if pddl_problem.goal_negative:
        raise UsageError(
            f"{problem}: negative goals ({', '.join(pddl_problem.goal_negative)}) are not supported by plan; "
            "give the goal with --goal"
        )
    task = Task(pddl_domain, pddl_problem, agent_actions=[])  # the init and statics; no action is grounded
    return planner.PlanningTask(task.facts(task.init), sorted(task.statics), sorted(pddl_problem.goal))


def _goal(goal: str | None, task, templates, env: str | None) -> list[str]:
    from nesyc_cli.errors import InputError, UsageError
    from nesyc_cli.formats.records import is_file, read_text
    from nesyc_cli.planning import planner

    if goal is None:
        if task.goal is not None:
            return task.goal
        if templates is not None and task.instruction:
            goal, source = task.instruction, "<instruction>"
        else:
            raise UsageError('give --goal (the state has no "goal" field)')
    elif goal == "-" or is_file(goal):
        source, goal = ("<stdin>" if goal == "-" else goal), read_text(goal)
    else:
        source = "--goal"
    if templates is not None:
        known = [*task.state, *task.statics]
        parsed = templates.parse_instruction(goal.strip(), known)
        if parsed is not None:
            return parsed
        try:
            return planner.read_goal(goal, source)
        except InputError:
            from nesyc_cli.parsers.goal_parser import goal_parser

            filled = goal_parser(env).fill_slots(goal.strip(), known) if env else None
            if filled is not None:
                return filled
            raise InputError(f"no instruction template of --env {env} matches {goal.strip()!r}") from None
    return planner.read_goal(goal, source)


def register(app: typer.Typer) -> None:
    app.command("plan")(plan)
