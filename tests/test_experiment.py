"""Experiments with actions the seed set never showed succeeding (agent/experiment.py), in real envs."""

import pytest

from nesyc_cli import asp
from nesyc_cli.agent import agent, experiment, runner
from nesyc_cli.data import data_path
from nesyc_cli.envs import load_templates


def _imperfect(env, method="nesyc", episodes=2):
    path = str(data_path("experiences", f"{env}_imperfect.jsonl"))
    config = runner.RunConfig(
        env, episodes=episodes, experiences=path, agent=agent.AgentConfig(method=method)
    )
    return runner.run(config)


@pytest.mark.parametrize(
    ("env", "action", "learned"),
    [("crafting", "craftplank", "isplanks"), ("household", "clean", "is_clean")],
)
def test_an_action_the_seed_set_never_showed_is_recovered_within_the_episode(env, action, learned):
    # episode 1 of seed 0 needs the action; the imperfect seed set never shows it succeeding
    ours = _imperfect(env)
    episode = ours.episodes[1]
    assert episode.success, episode.note
    tried = [s.action_atom for s in episode.log.trajectory if s.action_atom.startswith(f"{action}(")]
    assert tried and episode.log.trajectory[-1].affordance
    adds = [r.fluent for r in ours.final_rules.of_kind(asp.ADD) if r.action == action]
    assert any(f.startswith(f"{learned}(") for f in adds), adds
    baseline = _imperfect(env, "norefine")
    assert not baseline.episodes[1].success


def _crafting_scene():
    state = {"agentat(loc_2_1)", "at(log_0,loc_0_2)", "at(grass_0,loc_1_0)", "handsfree(steve)"}
    state |= {"hypothetical(new_0)", "islog(log_0)"}
    statics = {"agent(steve)", "moveable(new_0)", "moveable(log_0)", "moveable(grass_0)", "isgrass(grass_0)"}
    statics |= {f"static(loc_{i}_{j})" for i in range(3) for j in range(3)}
    return state, statics


def test_trials_fill_every_slot_from_known_constants_and_the_agent_from_the_template():
    # the goal names only new_0: the log and the agent come from the scene and the template
    state, statics = _crafting_scene()
    signatures = experiment.Signature.all_of(load_templates("crafting"))
    slot_types = {"o": {"moveable"}, "l": {"static"}, "from": {"static"}, "to": {"static"}, "": {"agent"}}
    described = experiment.descriptors(state, statics)
    missing = ["isplanks(new_0)"]
    makes, rest = experiment.trials(
        signatures, {"craftplank", "recall"}, slot_types, described, ["new_0"], missing
    )
    trials = makes + rest
    assert makes[0] == "craftplank(steve,new_0,log_0)" and "recall(steve,new_0)" in makes
    assert all("steve" not in t.split(",", 1)[1] for t in trials if t.startswith("craftplank"))
    assert all(len(set(t[t.index("(") + 1 : -1].split(","))) == t.count(",") + 1 for t in trials)


def test_a_trial_is_staged_where_a_known_action_of_fitting_arguments_could_act():
    state, statics = _crafting_scene()
    rules = asp.load_rules(
        ":- action(equip(A,I),T), not holds(handsfree(A),T).\n"
        ":- action(equip(A,I),T), not holds(inventory(I),T).\n"
        ":- action(pick(A,M,S),T), not holds(at(M,S),T).\n",
        "<test>",
    )
    signatures = experiment.Signature.all_of(load_templates("crafting"))
    slot_types = {"o": {"moveable"}, "l": {"static"}, "": {"agent"}}
    described = experiment.descriptors(state, statics)
    goals = experiment.stagings(
        "craftplank(steve,new_0,log_0)", signatures, {"craftplank"}, rules, slot_types, described
    )
    # equip's preconditions with its item mapped onto either moveable argument; pick's place maps to none
    assert goals[:2] == [["handsfree(steve)", "inventory(new_0)"], ["handsfree(steve)", "inventory(log_0)"]]
    assert all("at(" not in g for goal in goals for g in goal)


def test_names_alike_share_a_word():
    assert experiment.named_alike("clean", "is_clean") and experiment.named_alike("craftplank", "isplanks")
    assert experiment.named_alike("log", "islog")
    assert not experiment.named_alike("recall", "isplanks") and not experiment.named_alike("heat", "is_hot")


DOUBT = "% hi=0.00 tpr=1.00 fpr=1.00 pos=3 neg=0 rejects=0 evidence\n:- action(pick(A,M,S),T), not holds(handsfree(A),T).\n"


def _holding_grass(ask):
    """A crafting agent (the expert's rules and a wrong, never contrasted `pick` precondition) that has
    equipped the grass and stands at the log, asked to take the log."""
    from nesyc_cli.agent.runner import seed_examples
    from nesyc_cli.envs import make_env
    from nesyc_cli.envs.ground_truth import expert_rules

    me = agent.Agent(
        "crafting", expert_rules("crafting") + DOUBT, seed_examples("crafting"), agent.AgentConfig(ask=ask)
    )
    env = make_env("crafting", "static")
    episode = me.perceive(env, 0, "ask")
    episode.plan = ["move(steve,loc_2_0,loc_1_0)", "pick(steve,grass_0,loc_1_0)", "equip(steve,grass_0)"]
    episode.plan.append("move(steve,loc_1_0,loc_0_1)")
    while episode.plan:
        t = me.act(env, episode)
        assert t.success, t.action
        me.refine(episode, t, me.observe(episode, t))
    episode.goal = ["inventory(log_0)"]
    return me, env, episode


def test_an_agent_that_asks_tests_a_doubtful_precondition_and_drops_it():
    me, env, episode = _holding_grass(ask=True)
    assert DOUBT.splitlines()[1] in me.rules.text
    assert me.plan(episode) and episode.plan == ["pick(steve,log_0,loc_0_1)"]
    t = me.act(env, episode)
    assert t.success and not t.admitted  # the world answers: the rules were wrong
    me.refine(episode, t, me.observe(episode, t))
    assert DOUBT.splitlines()[1] not in me.rules.text
    # one question an episode per constraint
    assert episode.asked == {DOUBT.splitlines()[1]}


def test_an_agent_that_does_not_ask_works_around_the_doubt():
    me, _env, episode = _holding_grass(ask=False)
    assert me.plan(episode) and episode.plan[0] == "recall(steve,grass_0)"


def test_what_blocked_a_failure_is_a_fluent_a_precondition_of_its_kind_forbids():
    rules = asp.load_rules(
        ":- action(put_back(O,S),T), holds(locked(S),T).\n:- action(put_back(O,S),T), not holds(holding(O),T).\n",
        "<test>",
    )
    state = {"locked(coffee_table_1)", "locked(fridge_1)", "holding(newspaper_1)", "close_to(coffee_table_1)"}
    failed = ["put_back(newspaper_1,coffee_table_1)"]
    assert experiment.blockers(failed, state, rules) == ["locked(coffee_table_1)"]


def test_a_trial_named_like_what_blocked_a_failure_on_its_object_comes_first():
    # open(kitchen_cabinet_1) failed where it is locked: of the unknown actions, unlock on the cabinet
    # is the experiment that may end the blocker (virtualhome low, seed 0 episode 1)
    signatures = experiment.Signature.all_of(load_templates("virtualhome"))
    state = {
        "close_to(kitchen_cabinet_1)",
        "close_to(apple_1)",
        "locked(kitchen_cabinet_1)",
        "closed(kitchen_cabinet_1)",
    }
    state |= {"plugged_in(fridge_1)", "on(apple_1,kitchen_table_1)"}
    statics = {
        "can_open(kitchen_cabinet_1)",
        "can_open(fridge_1)",
        "grabbable(apple_1)",
        "has_plug(fridge_1)",
    }
    described = experiment.descriptors(state, statics)
    focus = ["kitchen_cabinet_1", "apple_1", "fridge_1"]
    unknown = {"unlock", "plug_in", "close"}
    args = (signatures, unknown, {}, described, focus, [])
    _, plain = experiment.trials(*args)
    _, rest = experiment.trials(*args, ["locked(kitchen_cabinet_1)"])
    assert rest[0] == "unlock(kitchen_cabinet_1)"
    assert plain[0] != "unlock(kitchen_cabinet_1)" and sorted(plain) == sorted(rest)
