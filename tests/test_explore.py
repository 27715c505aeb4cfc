"""Exploring without a constraint once more when the failure that seemed to confirm it had another cause
that is gone, and trying an action whose effect may have held already (issue 15's Table 2, household
imperfect: a put into a closed cabinet, and a sponge that was clean before it was cleaned)."""

from nesyc_cli.agent import experiment, vary
from nesyc_cli.agent.agent import AgentConfig
from nesyc_cli.agent.runner import RunConfig, run
from nesyc_cli.data import data_path
from nesyc_cli.formats.records import Example


def _example(i: int, action: str, label: int, state: list[str]) -> Example:
    return Example(f"ep{i}", label, action, sorted(state), [], sorted(state))


PUT_SUCCESSES = [
    _example(0, "put(mug_1,shelf_1)", 1, ["holding(mug_1)", "robot_at(shelf_1)", "is_open(shelf_1)"]),
    _example(1, "put(apple_1,fridge_1)", 1, ["holding(apple_1)", "robot_at(fridge_1)", "is_cold(apple_1)"]),
]


def _imperfect_run(env: str, seed: int):
    """Two static episodes from the env's imperfect seed set."""
    experiences = str(data_path("experiences", f"{env}_imperfect.jsonl"))
    return run(RunConfig(env, "static", 2, seed, experiences=experiences, agent=AgentConfig()))


def test_other_causes_are_the_failures_fluents_on_its_objects_that_no_success_of_its_kind_had():
    failure = _example(
        2,
        "put(sponge_1,cabinet_2)",
        0,
        [
            "holding(sponge_1)",
            "robot_at(cabinet_2)",
            "is_closed(cabinet_2)",
            "is_clean(sponge_1)",
            "at(pen_1,desk_1)",
        ],
    )
    # is_clean is what the constraint tests; holding and robot_at held at successes, lifted to the same
    # argument positions; at(pen_1,desk_1) is about none of the action's objects
    assert vary.other_causes(failure, PUT_SUCCESSES, {"is_clean"}) == {"is_closed(cabinet_2)"}
    # lifting keeps positions: is_open held on a success's receptacle, not on its object
    swapped = _example(3, "put(sponge_1,cabinet_2)", 0, ["is_open(sponge_1)", "is_open(cabinet_2)"])
    assert vary.other_causes(swapped, PUT_SUCCESSES, set()) == {"is_open(sponge_1)"}


def test_an_action_whose_every_success_found_a_missing_goals_kind_on_its_objects_is_masked():
    cleaned = [
        _example(0, "clean(sponge_1,sink_1)", 1, ["holding(sponge_1)", "is_clean(sponge_1)"]),
        _example(1, "clean(sponge_1,sink_1)", 1, ["holding(sponge_1)", "is_clean(sponge_1)"]),
        _example(2, "examine(sponge_1)", 1, ["holding(sponge_1)"]),
    ]
    assert experiment.masked(cleaned, ["is_clean(sponge_2)"]) == {"clean"}
    assert experiment.masked(cleaned, ["is_hot(sponge_2)"]) == set()
    dirty = [*cleaned, _example(3, "clean(cup_1,sink_1)", 1, ["holding(cup_1)"])]
    assert experiment.masked(dirty, ["is_clean(sponge_2)"]) == set()


def test_household_imperfect_put_is_retried_once_the_cabinet_is_open_and_clean_is_tried_again():
    """The imperfect seed set never shows open, close or clean succeeding, and no put of a clean thing:
    a put into the closed cabinet 2 fails and the learner blames the clean sponge. Once the agent has
    opened the cabinet by experiment, it tries the put again, which succeeds; in the
    next episode the sponge is dirty, and clean, seen to succeed only on a clean sponge, is tried."""
    report = _imperfect_run("household", 2)
    assert [e.success for e in report.episodes] == [True, True]
    first = [s.action for s in report.episodes[0].log.trajectory]
    assert first[-3:] == ["go to cabinet 2", "open cabinet 2", "put dish sponge 1 in/on cabinet 2"]
    assert "clean dish sponge 1 with bathtub basin 1" in [s.action for s in report.episodes[1].log.trajectory]


def test_the_things_bound_to_an_unmet_goals_objects_are_the_places_they_are_in():
    state = {
        "inside(mug_1,kitchen_cabinet_1)",
        "closed(kitchen_cabinet_1)",
        "closed(fridge_1)",
        "on(plate_1,stove_1)",
    }
    assert experiment.bound(["inside(mug_1,fridge_1)"], state) == ["kitchen_cabinet_1"]
    # a met goal atom binds nothing, and a goal object is never its own bound thing
    assert experiment.bound(["inside(mug_1,kitchen_cabinet_1)"], state) == []


def test_virtualhome_imperfect_opens_the_cabinet_the_mug_is_in_though_open_was_seen_once_on_a_fridge():
    """The imperfect seed set never shows open succeeding. The agent learns it by opening the empty
    fridge; the rules then forbid opening what is not plugged in, and know no way to reach a mug inside
    a closed cabinet. Opening the cabinet the mug is in is the experiment that shows both wrong."""
    report = _imperfect_run("virtualhome", 0)
    second = report.episodes[1]
    assert second.success
    actions = [s.action for s in second.log.trajectory]
    assert actions.index("open kitchen cabinet 1") < actions.index("grab mug 1")
    assert report.final_rules is not None
    opens = [r.text for r in report.final_rules.rules if "action(open(" in r.text]
    assert not [t for t in opens if "plugged_in" in t]
    assert any(t.startswith("holds(close_to(") for t in opens)


def test_an_unknown_action_without_arguments_is_a_trial_though_it_names_no_focus_object():
    """virtualhome imperfect seed 2: sitting on the bed by experiment, the agent can walk nowhere, and
    stand_up, which the seed set never showed, names no object of the focus (the bed, the pillow)."""
    signatures = [
        experiment.Signature("stand_up", (), ()),
        experiment.Signature("close", ("obj",), (None,)),
    ]
    described = {"bed_1": {"sittable"}, "desk_1": {"surface"}}
    makes, rest = experiment.trials(signatures, {"stand_up", "close"}, {}, described, ["bed_1"], [])
    assert makes == []
    assert rest == ["stand_up", "close(bed_1)"]


PLACING = """% rejects=0
:- action(grasp(O,G),T), not grip(G).
% rejects=1
:- action(grasp(O,G),T), box(O).
% rejects=2
:- action(grasp(O,G),T), not holds(gripper_open,T).
% rejects=3
:- action(place(O,B),T), piece(O), not holds(clear(B),T).
% rejects=4
:- action(place(O,B),T), not holds(holding(O),T).
% rejects=5
:- action(grasp(O,G),T), large(O).
% rejects=5
:- action(grasp(O,G),T), thin(O).
% rejects=6
:- action(grasp(O,G),T), cup(O).
% rejects=15
:- action(place(O,B),T), medium(O).
holds(in(O,B),T+1) :- action(place(O,B),T), receptacle(B).
holds(gripper_open,T+1) :- action(place(O,B),T).
-holds(holding(O),T+1) :- action(place(O,B),T).
-holds(clear(B),T+1) :- action(place(O,B),T), piece(B).
holds(holding(O),T+1) :- action(grasp(O,G),T).
-holds(gripper_open,T+1) :- action(grasp(O,G),T).
holds(gripper_open,T+1) :- action(open_gripper,T).
"""


def _placing_episode(agent_, memory):
    from nesyc_cli.agent.agent import EpisodeState

    state = {"tilted(block_1)"}
    statics = {"medium(block_1)", "object(block_1)", "receptacle(tray_1)", "grip(power)", "cube(cube_1)"}
    start = frozenset(r.text for r in agent_.rules.rules if "medium" not in r.text)
    return EpisodeState(
        "e", 0, "", "", state, statics, ["in(block_1,tray_1)"], [], {}, 0.0, 0, start, memory=memory
    )


def test_a_constraint_one_failure_of_this_episode_made_is_explored_before_better_supported_ones():
    """A placement of a block failed (the world changed) and the refinement blamed every medium object:
    the rule also rejects 15 old failures, so it is no weak rule, and it explains this episode's failure,
    so it is no stale one either. Made of one failure in this episode, it is tried without first."""
    from nesyc_cli.agent.agent import Agent

    agent_ = Agent("tabletop", PLACING, [], AgentConfig())
    failed = Example("e#1", 0, "place(block_1,tray_1)", ["holding(block_1)"], ["medium(block_1)"], [], "M")
    result = agent_._explore(_placing_episode(agent_, [failed]), set())
    assert result is not None
    assert result.actions[-1] == "place(block_1,tray_1)"
    assert "grasp(block_1,power)" in result.actions
