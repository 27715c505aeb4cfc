"""`nesyc run --ask` (issue 16): the agent tests a precondition the learner only guessed, and the rule is
then right."""

import json

import pytest
from typer.testing import CliRunner

from nesyc_cli.cli import app
from nesyc_cli.data import data_path

HABIT = ":- action(get_pop(P),T), not holds(have_dip,T)."
POP_ONLY = """(define (problem movie-pop)
  (:domain movie)
  (:objects c1 c2 - chips d1 d2 - dip p1 p2 - pop z1 z2 - cheese k1 k2 - crackers)
  (:init (counter-at-two-hours))
  (:goal (have-pop)))
"""


@pytest.fixture(scope="module")
def movie(tmp_path_factory):
    """The movie domain's expert always fetches the dip before the pop, so the learner keeps
    `have_dip` as a precondition of get_pop on its Bayes factor alone: no failure contrasted it. The
    task asks for the pop only."""
    folder = tmp_path_factory.mktemp("movie")
    domain = data_path("envs", "strips", "movie", "domain.pddl")
    experiences = folder / "movie.jsonl"
    collect = ["collect", "--env", f"pddl:{domain}:{domain.parent / 'problem.pddl'}", "-n", "10"]
    result = CliRunner().invoke(app, [*collect, "--fail-rate", "0.3", "-o", str(experiences)])
    assert result.exit_code == 0, result.output
    (folder / "pop.pddl").write_text(POP_ONLY)
    return folder, f"pddl:{domain}:{folder / 'pop.pddl'}", experiences


def _run(runner, movie, *extra):
    folder, env, experiences = movie
    rules = folder / f"rules{len(extra)}.lp"
    args = ["run", "--env", env, "--experiences", str(experiences), "-n", "1", "--json"]
    result = runner.invoke(app, [*args, "--rules-out", str(rules), *extra])
    assert result.exit_code == 0, result.output
    return json.loads(result.stdout)["episodes"][0], rules.read_text()


def test_an_agent_that_asks_takes_the_shorter_plan_and_drops_the_habit(runner, movie):
    episode, rules = _run(runner, movie, "--ask", "-vv")
    assert episode["sr"] == 1 and episode["steps"] == 1  # get_pop at once
    assert HABIT not in rules
    get_pop = [line for line in rules.splitlines() if line.startswith(":- action(get_pop(")]
    assert not any("holds(" in line for line in get_pop), get_pop  # no fluent: as the domain says


def test_an_agent_that_does_not_ask_keeps_the_habit_and_its_longer_plan(runner, movie):
    episode, rules = _run(runner, movie)
    assert episode["sr"] == 1 and episode["steps"] > 1
    assert HABIT in rules
