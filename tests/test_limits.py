"""Bounded clingo: rule files clingo cannot read, exploding groundings, Ctrl-C, unsatisfiable programs,
and planning tasks that cannot start. Each case ends with one line on stderr that says what to fix."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from nesyc_cli import asp
from nesyc_cli.asp import limits
from nesyc_cli.cli import app, options
from nesyc_cli.errors import LimitError, RuleError
from nesyc_cli.planning import planner

DATA = Path(__file__).parent / "data"
EXAMPLES = str(DATA / "golden" / "examples.jsonl")
PICKUP = str(DATA / "golden" / "pickup.lp")
BLOCKS = DATA / "planner" / "blocksworld.lp"
SUSSMAN = str(DATA / "planner" / "sussman.lp")
RECURSIVE = "p(0).\np(X) :- p(Y), X=Y+1, X<100000000.\n"
SILENT = "n(1..3000).\n:- n(X), n(Y), n(Z), X+Y+Z < 0.\n"  # 2.7e10 combinations, no ground rule output


@pytest.fixture(autouse=True)
def _default_limits():
    yield
    limits.set_current(None)  # a command sets its limits for the process; tests run many commands


def _lp(tmp_path: Path, name: str, text: str | bytes) -> str:
    path = tmp_path / name
    path.write_bytes(text if isinstance(text, bytes) else text.encode())
    return str(path)


def _one_line_error(result, code: int = 1) -> str:
    """The one error line of a failed command (after any warnings)."""
    assert (result.exit_code, result.stdout) == (code, ""), result.stderr
    *warnings, error = result.stderr.splitlines()
    assert all(w.startswith("warning: ") for w in warnings), result.stderr
    assert error.startswith("nesyc: error: "), result.stderr
    return error.removeprefix("nesyc: error: ")


# ---------------------------------------------------------------- text clingo cannot read


def test_non_ascii_names_are_refused_with_file_and_line_by_every_command_that_loads_rules(runner, tmp_path):
    cafe = _lp(tmp_path, "cafe.lp", ":- action(pick_up(O,L),T), not holds(at(O,L),T).\nrobot_at(café).\n")
    run_log = tmp_path / "run.jsonl"
    experiences = Path(__file__).parents[1] / "experiences" / "household_complete.jsonl"
    run_log.write_text(experiences.read_text().splitlines()[0] + "\n")
    commands = [
        ["score", cafe, EXAMPLES],
        ["plan", "--rules", cafe, "--state", SUSSMAN, "--goal", "on(a,b)"],
        ["refine", cafe, str(run_log)],
        ["induce", EXAMPLES, "--rules", cafe],
        ["run", "--rules", cafe, "--episodes", "1"],
    ]
    for command in commands:
        assert _one_line_error(runner.invoke(app, command)) == (
            f"{cafe}:2: non-ASCII character 'é' in column 13: clingo names are ASCII; "
            'rename it (e.g. cafe) or quote it as a string ("café")'
        ), command


def test_non_ascii_text_in_strings_and_comments_is_fine_and_a_bom_is_ignored(runner, tmp_path):
    plain = Path(PICKUP).read_text()
    bom = _lp(tmp_path, "bom.lp", b"\xef\xbb\xbf" + plain.encode())
    quoted = _lp(tmp_path, "quoted.lp", plain + '% café\nlabel("café").\n')
    scores = [runner.invoke(app, ["score", path, EXAMPLES, "--json"]) for path in (PICKUP, bom, quoted)]
    assert [s.exit_code for s in scores] == [0, 0, 0]
    assert scores[0].stdout == scores[1].stdout == scores[2].stdout
    assert [r.text for r in asp.load_rules(plain).rules] == [r.text for r in asp.load_rule_file(bom).rules]


# ---------------------------------------------------------------- exploding groundings


@pytest.mark.parametrize(
    ("program", "line", "rule"),
    [
        ("p(1..10000000).\n", 1, "p(1..10000000)."),
        ("n(1..2000).\nq(X,Y) :- n(X), n(Y).\n", 2, "q(X,Y) :- n(X), n(Y)."),
        (RECURSIVE, 2, "p(X) :- p(Y), X=Y+1, X<100000000."),
        (  # grounded once per example, since it depends on the example's action
            "n(1..2000).\nq(O,X,Y) :- action(pick_up(O,L),T), n(X), n(Y).\n",
            2,
            "q(O,X,Y) :- action(pick_up(O,L),T), n(X), n(Y).",
        ),
    ],
)
def test_score_stops_an_exploding_grounding_at_the_ground_limit_and_names_the_rule(
    runner, tmp_path, program, line, rule
):
    path = _lp(tmp_path, "explode.lp", program)
    result = runner.invoke(app, ["score", path, EXAMPLES, "--ground-limit", "100000", "--json"])
    assert _one_line_error(result) == (
        f"{path}:{line}: grounding passed --ground-limit 100000 ground rules, mostly from the rule "
        f"`{rule}`; raise --ground-limit or bound the rule's variables"
    )


def test_the_time_limit_stops_grounding_in_score_and_plan(runner, tmp_path):
    path = _lp(tmp_path, "recursive.lp", RECURSIVE)
    result = runner.invoke(app, ["score", path, EXAMPLES, "--time-limit", "1", "--ground-limit", "0"])
    assert _one_line_error(result) == (
        f"{path}:2: grounding passed --time-limit 1s, mostly from the rule "
        "`p(X) :- p(Y), X=Y+1, X<100000000.`; raise --time-limit or bound the rule's variables"
    )
    rules = _lp(tmp_path, "blocks.lp", BLOCKS.read_text() + RECURSIVE)
    result = runner.invoke(
        app, ["plan", "--rules", rules, "--state", SUSSMAN, "--goal", "on(a,b)", "--timeout", "1"]
    )
    assert _one_line_error(result) == (
        "no plan found within --timeout 1s (grounding or solving was still running); raise --timeout"
    )


def test_plan_stops_at_the_ground_limit_and_names_the_rule(tmp_path):
    rules = asp.load_rule_file(_lp(tmp_path, "blocks.lp", BLOCKS.read_text() + RECURSIVE))
    state = planner.read_facts(Path(SUSSMAN).read_text(), SUSSMAN, planner.translate(rules).fluents)
    with pytest.raises(LimitError) as error:
        planner.plan(rules, state.state, state.statics, ["on(a,b)"], ground_limit=50_000)
    assert str(error.value) == (
        f"{tmp_path / 'blocks.lp'}:37: grounding passed --ground-limit 50000 ground rules, mostly from "
        "the rule `p(X) :- p(Y), X=Y+1, X<100000000.`; raise --ground-limit or bound the rule's variables"
    )


def test_the_ground_limit_counts_the_rules_a_clingo_observer_sees_and_stops_past_them():
    import clingo
    import clingo.backend

    text = "p(1..300). {q(X)} :- p(X). r(X) :- q(X), not q(X+1). s :- 2 #sum { 1,X : q(X) }. :- r(4), s."

    class Seen(clingo.backend.Observer):
        rules = 0

        def rule(self, choice, head, body):
            self.rules += 1

        def weight_rule(self, choice, head, lower, body):
            self.rules += 1

    control, seen = clingo.Control(["--warn=none"]), Seen()
    control.register_observer(seen)
    control.add("base", [], text)
    control.ground([("base", [])])
    solver = asp.Solver(limits=limits.Limits(ground_rules=seen.rules))
    solver.add(text)
    solver.ground([("base", [])])  # exactly at the limit
    solver = asp.Solver(limits=limits.Limits(ground_rules=seen.rules - 1))
    solver.add(text)
    with pytest.raises(LimitError, match=f"grounding passed --ground-limit {seen.rules - 1} ground rules"):
        solver.ground([("base", [])])


def test_a_ctrl_c_that_surfaces_in_the_ground_counter_reaches_the_caller(monkeypatch):
    def interrupted(self, *args):
        raise KeyboardInterrupt

    monkeypatch.setattr(limits.GroundCounter, "_rule", interrupted)
    solver = asp.Solver()
    solver.add("p(1..10).")
    with pytest.raises(KeyboardInterrupt):
        solver.ground([("base", [])])


def test_a_rule_without_example_atoms_is_grounded_once_not_once_per_example(runner, tmp_path):
    path = _lp(tmp_path, "many.lp", "p(1..100000).\n:- action(pick_up(O,L),T), not holds(at(O,L),T).\n")
    result = runner.invoke(app, ["score", path, EXAMPLES, "--ground-limit", "150000", "--json"])
    assert result.exit_code == 0, result.stderr  # six examples: 600,000 ground rules if once per example
    assert json.loads(result.stdout)["examples"] == 6


def test_loading_a_rule_file_grounds_nothing(tmp_path):
    program = asp.load_rules("p(1..100000000).\nq(X,Y) :- p(X), p(Y).\n", "big.lp")  # a safety check only
    assert [r.text for r in program.rules] == ["p(1..100000000).", "q(X,Y) :- p(X), p(Y)."]
    with pytest.raises(RuleError, match=r"^unsafe.lp:2: unsafe variable Y"):
        asp.load_rules("p(1..100000000).\nq(X) :- p(X), not r(Y).\n", "unsafe.lp")


def test_facts_that_mean_the_same_in_every_example_are_grounded_once():
    program = asp.load_rules(
        "n(1..1000).\nbig(X) :- pickupable(X), n(1000).\n:- action(pick_up(O,L),T), not big(O).\n", "r.lp"
    )
    facts = asp.batch_facts([(["at(a,t)"], "pick_up(a,t)", ["pickupable(a)"]), ([], "pick_up(b,t)", [])])
    dependent = asp.batch.dependent_predicates(program.rules, facts)
    assert ("n", 1) not in dependent and {("big", 1), ("pickupable", 1)} <= dependent
    outcome = asp.evaluate_batch(program.rules, facts)
    assert outcome.violations == {0: set(), 1: set(), 2: {1}}


def test_limit_defaults_agree_between_the_cli_and_asp():
    assert (options.TIME_LIMIT.default, options.GROUND_LIMIT.default) == (
        limits.DEFAULT_SECONDS,
        limits.DEFAULT_GROUND_RULES,
    )


# ---------------------------------------------------------------- Ctrl-C


def _default_sigint() -> None:
    # as a terminal starts it: a runner that started the suite in the background (`cmd &` without job
    # control) ignores SIGINT, and Python keeps an ignored SIGINT ignored
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def _interrupt(argv: list[str], tmp_path: Path) -> tuple[int, str, float]:
    """Start nesyc, let it get into clingo, send SIGINT, and measure how long it takes to exit."""
    env = dict(os.environ, LITELLM_LOCAL_MODEL_COST_MAP="True", PYTHONPATH=str(Path(__file__).parents[1]))
    process = subprocess.Popen(
        [sys.executable, "-m", "nesyc_cli", *argv],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        env=env,
        cwd=tmp_path,
        preexec_fn=_default_sigint,
    )
    time.sleep(2.5)  # imports, reading, and well into grounding
    assert process.poll() is None, process.communicate()
    process.send_signal(signal.SIGINT)
    sent = time.monotonic()
    try:
        _, err = process.communicate(timeout=30)
    except subprocess.TimeoutExpired:
        process.kill()
        _, err = process.communicate()
    return process.returncode, err.decode(), time.monotonic() - sent


@pytest.mark.parametrize("program", [RECURSIVE, SILENT], ids=["grounding", "silent-grounding"])
def test_ctrl_c_stops_score_and_plan_within_two_seconds(tmp_path, program):
    rules = _lp(tmp_path, "r.lp", BLOCKS.read_text() + program)
    unbounded = ["--ground-limit", "0"]
    for argv in (
        ["score", rules, EXAMPLES, "--time-limit", "0", *unbounded],
        ["plan", "--rules", rules, "--state", SUSSMAN, "--goal", "on(a,b)", "--timeout", "0", *unbounded],
    ):
        code, err, seconds = _interrupt(argv, tmp_path)
        assert (code, err) == (130, "nesyc: interrupted\n"), argv
        assert seconds < 2.0, argv


def test_ctrl_c_as_the_child_is_forked_still_ends_the_child(monkeypatch):
    """The race that once left a `score` child grounding after Ctrl-C: SIGINT right after the fork."""
    forked: list[int] = []
    fork = os.fork

    def fork_then_interrupt() -> int:
        pid = fork()
        if pid:
            forked.append(pid)
            signal.raise_signal(signal.SIGINT)
        return pid

    monkeypatch.setattr(os, "fork", fork_then_interrupt)
    outer = signal.signal(signal.SIGINT, signal.default_int_handler)  # even where the runner ignores it
    try:
        with pytest.raises(KeyboardInterrupt):
            limits.run_in_child(lambda: time.sleep(60), None, limits.Limits())
        assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
        with pytest.raises(ChildProcessError):  # ended and reaped
            os.waitpid(forked[0], os.WNOHANG)
    finally:
        signal.signal(signal.SIGINT, outer)
        for pid in forked:
            try:
                os.kill(pid, signal.SIGKILL)
                os.waitpid(pid, 0)
            except (ProcessLookupError, ChildProcessError):
                pass


def test_a_deferred_ctrl_c_is_raised_at_raise_now_or_at_the_exit_and_the_handler_comes_back():
    outer = signal.signal(signal.SIGINT, signal.default_int_handler)  # even where the runner ignores it
    body_ended = False
    try:
        with pytest.raises(KeyboardInterrupt):
            with limits._DeferredInterrupt() as interrupt:
                signal.raise_signal(signal.SIGINT)  # deferred: nothing raised yet
                with pytest.raises(KeyboardInterrupt):
                    interrupt.raise_now()
                with pytest.raises(KeyboardInterrupt):  # no longer deferred
                    signal.raise_signal(signal.SIGINT)
                interrupt.defer()
                signal.raise_signal(signal.SIGINT)  # deferred again: raised by the exit
                body_ended = True
        assert body_ended
        assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
    finally:
        signal.signal(signal.SIGINT, outer)


def test_a_grounding_that_never_outputs_still_stops_at_the_time_limit(tmp_path):
    rules = _lp(tmp_path, "r.lp", BLOCKS.read_text() + SILENT)
    env = dict(os.environ, LITELLM_LOCAL_MODEL_COST_MAP="True", PYTHONPATH=str(Path(__file__).parents[1]))
    base = [sys.executable, "-m", "nesyc_cli"]
    for argv, message in (
        (
            ["plan", "--rules", rules, "--state", SUSSMAN, "--goal", "on(a,b)", "--timeout", "1"],
            "nesyc: error: grounding passed --timeout 1s; raise --timeout or bound the rule's variables "
            "(clingo did not stop in time)",
        ),
        (
            ["score", rules, EXAMPLES, "--time-limit", "1"],
            "nesyc: error: grounding passed --time-limit 1s; raise --time-limit or bound the rule's variables",
        ),
    ):
        done = subprocess.run([*base, *argv], capture_output=True, text=True, env=env, timeout=60)
        assert (done.returncode, done.stdout, done.stderr.splitlines()) == (1, "", [message])


# ---------------------------------------------------------------- programs that say nothing useful


def test_an_unsatisfiable_program_is_an_error_naming_the_constraint(runner, tmp_path):
    path = _lp(tmp_path, "unsat.lp", "a.\n:- a.\n:- action(pick_up(O,L),T), not holds(at(O,L),T).\n")
    assert _one_line_error(runner.invoke(app, ["score", path, EXAMPLES])) == (
        f"{path}:2: the constraint `:- a.` is violated whatever the example, so the program has no answer "
        "set; fix or remove it"
    )
    rules = asp.Program([*asp.load_rule_file(str(BLOCKS)).rules, *asp.load_rule_file(path).rules])
    result = planner.plan(rules, ["ontable(a)", "clear(a)", "handempty"], ["block(a)"], ["holding(a)"])
    assert (result.status, result.reason) == (
        "inconsistent",
        "the rules have no answer set whatever the state (a constraint such as `:- a.` always fires); "
        "check the rules' constraints and facts",
    )


def test_a_rule_file_without_action_rules_gets_a_warning(runner, tmp_path):
    path = _lp(tmp_path, "statics.lp", "object(mug_1).\n")
    result = runner.invoke(app, ["score", path, EXAMPLES, "--json"])
    assert result.exit_code == 0 and json.loads(result.stdout)["fpr"] == 1.0
    assert result.stderr.splitlines()[0] == (
        f"warning: {path}: no rule is about an action (none has action(A,T) in its body), so every action "
        "is admitted and none changes anything"
    )


def test_only_one_input_can_be_stdin(runner):
    result = runner.invoke(app, ["score", "-", "-"], input=Path(PICKUP).read_text())
    assert (
        _one_line_error(result, 2) == "only one input can be - (stdin): give RULES.lp or EXAMPLES as a file"
    )
    result = runner.invoke(app, ["plan", "--rules", "-", "--state", "-", "--goal", "on(a,b)"], input="")
    assert _one_line_error(result, 2) == "only one input can be - (stdin): give --rules as a file"


# ---------------------------------------------------------------- examples and planning tasks


@pytest.mark.parametrize(
    ("field", "atom", "variable"),
    [
        ("state", "at(X,countertop_1)", "X"),
        ("state", "at(_,countertop_1)", "_"),
        ("statics", "table(T1)", "T1"),
    ],
)
def test_example_atoms_with_variables_name_the_file_line_and_field(runner, tmp_path, field, atom, variable):
    rows = [json.loads(line) for line in Path(EXAMPLES).read_text().splitlines()]
    rows[3][field] = [*rows[3][field], atom]
    path = tmp_path / "examples.jsonl"
    path.write_text("".join(json.dumps(r) + "\n" for r in rows))
    for command in (["score", PICKUP, str(path)], ["induce", str(path)]):
        assert _one_line_error(runner.invoke(app, command)) == (
            f"{path}:4: field \"{field}\": atom '{atom}' has the variable {variable}; these atoms are ground: "
            "write names in lowercase, without _"
        )


def test_plan_says_when_the_state_is_empty_the_goal_is_empty_or_names_unknown_objects(runner, tmp_path):
    empty = _lp(tmp_path, "empty.lp", "% nothing\n")
    base = ["plan", "--rules", str(BLOCKS)]
    result = runner.invoke(app, [*base, "--state", empty, "--goal", "on(a,b)"])
    assert (
        _one_line_error(result)
        == "the state is empty (no fluents and no statics): give the facts to plan from"
    )
    result = runner.invoke(app, [*base, "--state", SUSSMAN, "--goal", ""])
    assert _one_line_error(result) == 'the goal is empty: give at least one goal atom, e.g. --goal "on(a,b)"'
    result = runner.invoke(app, [*base, "--state", SUSSMAN, "--goal", "on(watch,sofa)"])
    assert _one_line_error(result) == (
        "the goal names sofa, watch, which no state or static fact mentions; "
        "check the spelling (a plan can only use objects of the state)"
    )


def test_an_isolated_plan_whose_grounding_never_outputs_is_a_timeout_not_an_exit():
    """The agent plans isolated: the watchdog would end the whole run, the child alone is ended."""
    rules = asp.Program([*asp.load_rule_file(str(BLOCKS)).rules, *asp.load_rules(SILENT).rules])
    state = ["ontable(a)", "clear(a)", "ontable(b)", "clear(b)", "handempty"]
    result = planner.plan(
        rules,
        state,
        ["block(a)", "block(b)"],
        ["on(a,b)"],
        timeout=1,
        timeout_option="--plan-timeout",
        isolate=True,
    )
    assert (result.status, result.reason) == (
        "timeout",
        "no plan found within --plan-timeout 1s (grounding or solving was still running); raise --plan-timeout",
    )
    found = planner.plan(
        asp.load_rule_file(str(BLOCKS)), state, ["block(a)", "block(b)"], ["on(a,b)"], isolate=True
    )
    assert found.actions == ["pick_up(a)", "stack(a,b)"]
