"""asp/shape.py's projection of an action's own variables out of an effect: the step grounds actions plus
fluents instead of their product, and the plans stay the same."""

from __future__ import annotations

from nesyc_cli import asp
from nesyc_cli.planning import planner

GO = "-holds(at(X),T+1) :- action(go(R),T), place(X), holds(at(X),T).\nholds(at(R),T+1) :- action(go(R),T).\n"


def test_a_delete_of_wherever_the_robot_was_is_grounded_over_the_projected_action():
    rule = "__del(at(X),(t+1)) :- action(go(R),t); place(X); holds(at(X),t)."
    assert asp.project_action(rule) == [
        "__pa_go_1_(t) :- action(go(R),t).",
        "__del(at(X),(t+1)) :- __pa_go_1_(t); place(X); holds(at(X),t).",
    ]


def test_rules_whose_head_names_only_the_action_s_variables_stay_as_they_are():
    for rule in (
        "holds(at(R),(t+1)) :- action(go(R),t).",  # nothing else in the body
        "__del(at(R),(t+1)) :- action(go(R,S),t); holds(at(R),t).",  # the head names only R
        "holds(p(X),(t+1)) :- action(a(X),t); holds(q(X),t).",  # no variable of its own
    ):
        assert asp.project_action(rule) == [rule]


def test_plans_over_the_projection_are_the_plans_of_the_rules():
    program = asp.load_rules(GO + ":- action(go(R),T), holds(at(R),T).\n", "<rules>")
    assert "__pa_go_1_" in planner.translate(program).step
    statics = ["place(a)", "place(b)", "place(c)"]
    result = planner.plan(program, ["at(a)"], statics, ["at(c)"])
    assert result.found and result.actions == ["go(c)"]
    # the robot is in one place at a time: without the projected delete it could be in two
    result = planner.plan(program, ["at(a)"], statics, ["at(b)", "at(c)"], max_horizon=6)
    assert result.status == "horizon"
