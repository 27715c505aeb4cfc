"""Partial observability: the envs show only what is in view; the agent searches for what it has not seen."""

from __future__ import annotations

import pytest
from gymnasium.utils.env_checker import check_env

from nesyc_cli.agent.agent import AgentConfig
from nesyc_cli.agent.runner import RunConfig, run
from nesyc_cli.agent.search import Senses
from nesyc_cli.envs import load_templates, make_env
from nesyc_cli.envs.visibility import Sensor
from nesyc_cli.errors import EnvError, UsageError
from nesyc_cli.logic.terms import named_constants, parse_atom
from nesyc_cli.parsers.goal_parser import goal_parser

TEXT_ENVS = ("household", "virtualhome", "crafting")
LOCATED = {"household": {"at"}, "virtualhome": {"on", "inside"}, "crafting": {"at"}}


def _walk(name: str, setting: str, seed: int, steps: int = 30):
    """(observation, parsed state, env) after reset and after each reference-plan step."""
    templates = load_templates(name)
    env = make_env(name, setting, observability="partial")
    obs, info = env.reset(seed=seed)
    parsed = templates.apply(obs, set(), set())
    state, statics = parsed.state, parsed.statics
    yield obs, state, statics, info, env.unwrapped
    for _ in range(steps):
        if not info["reference_plan"]:
            return
        obs, _r, terminated, _t, info = env.step(info["reference_plan"][0])
        parsed = templates.apply(obs, state, statics)
        assert not parsed.unmatched, parsed.unmatched
        state, statics = parsed.state, parsed.statics
        yield obs, state, statics, info, env.unwrapped
        if terminated:
            return


def _contents(facts, place: str) -> set[str]:
    return {f for f in facts if f.startswith("at(") and f.endswith(f",{place})")}


@pytest.mark.parametrize("name", TEXT_ENVS)
@pytest.mark.parametrize("setting", ["static", "high"])
def test_parsing_the_observations_rebuilds_the_view_and_the_truth_stays_in_info(name, setting):
    for seed in range(6):
        full = make_env(name, setting)
        _obs, full_info = full.reset(seed=seed)
        for k, (_obs, state, statics, info, env) in enumerate(_walk(name, setting, seed)):
            assert (state, statics) == env.view
            truth = set(info["facts"])
            in_sight = env.sensor.in_sight(truth, env.sensor.places_in_view(truth))
            stale = state - truth  # what the agent saw last of things now out of sight
            assert not any(named_constants([f]) & in_sight for f in stale)
            if k == 0:  # the same world as under full observability: only the telling differs
                assert info["facts"] == full_info["facts"]
                assert info["reference_plan_atoms"] == full_info["reference_plan_atoms"]


@pytest.mark.parametrize("name", TEXT_ENVS)
def test_the_first_observation_places_only_what_is_in_view(name):
    for seed in range(6):
        _obs, state, _statics, info, env = next(_walk(name, "static", seed))
        in_view = env.sensor.places_in_view(set(info["facts"]))
        located = [parse_atom(f) for f in state if parse_atom(f).name in LOCATED[name]]
        assert all(str(a.args[1]) in in_view for a in located)
        hidden = [f for f in info["facts"] if parse_atom(f).name in LOCATED[name] and f not in state]
        assert hidden  # something is out of sight in every scene


def test_contents_of_a_closed_receptacle_show_once_it_is_opened_there():
    templates = load_templates("household")
    for seed in range(40):
        env = make_env("household", "static", observability="partial")
        obs, info = env.reset(seed=seed)
        facts = set(info["facts"])
        inside = sorted(
            (str(a.args[0]), str(a.args[1]))
            for a in map(parse_atom, facts)
            if a.name == "at" and f"is_closed({a.args[1]})" in facts
        )
        if inside:
            break
    thing, place = inside[0]
    state = templates.apply(obs, set(), set()).state
    assert f"at({thing},{place})" not in state and f"is_closed({place})" in state
    for command in (f"go to {place}", f"open {place}"):
        obs, *_ = env.step(command.replace("_", " "))
        state = templates.apply(obs, state, set()).state
        assert (f"at({thing},{place})" in state) == command.startswith("open")


def test_things_moved_out_of_sight_stay_where_they_were_seen():
    seen_moves = 0
    for seed in range(30):
        for _obs, state, _statics, info, _env in _walk("household", "low", seed):
            for p in info["perturbations"]:
                if p["kind"] != "exogenous" or p["step"] != info["step"]:
                    continue
                event = parse_atom(p["detail"])
                if event.name != "drift_move":
                    continue
                thing, source, target = (str(a) for a in event.args)
                assert f"at({thing},{target})" not in state  # not reported: the agent is elsewhere
                seen_moves += 1
        if seen_moves >= 3:
            break
    assert seen_moves >= 3


@pytest.mark.parametrize("name", TEXT_ENVS)
def test_check_env_partial(name):
    check_env(make_env(name, "high", seed=1, observability="partial").unwrapped, skip_render_check=True)


def test_partial_observability_needs_a_sensor_model():
    with pytest.raises(EnvError, match=r"partial observability needs an `observability` section"):
        Sensor.from_config({}, "x env.yaml")
    with pytest.raises(EnvError, match=r"unknown observability 'some': choose one of full, partial"):
        make_env("household", observability="some")
    with pytest.raises(
        UsageError, match="--observability partial works with household, virtualhome and crafting"
    ):
        run(RunConfig("tabletop", observability="partial"))


@pytest.mark.parametrize(
    "name,located,position",
    [
        ("household", {"at"}, {"robot_at"}),
        ("virtualhome", {"on", "inside"}, {"close_to"}),
        ("crafting", {"at"}, {"agentat"}),
    ],
)
def test_the_senses_come_from_the_templates(name, located, position):
    senses = Senses.of(load_templates(name))
    assert (set(senses.located), set(senses.position)) == (located, position)


def test_goal_parser_reads_things_not_seen_yet_when_named_in_full():
    known = {"receptacle(shelf_1)", "receptacle(tv_stand_1)"}
    parsed = goal_parser("household").parse("Go get the book 1 and drop it off at the shelf 1.", known)
    assert parsed == ["at(book_1,shelf_1)"]


@pytest.mark.parametrize("method", ["clmasp", "nesyc"])
def test_the_agent_finds_hidden_things_and_acts_only_on_what_it_has_seen(method):
    config = RunConfig("household", "static", 3, observability="partial", agent=AgentConfig(method=method))
    report = run(config)
    assert [r.success for r in report.episodes] == [True, True, True]
    searched = 0
    for result in report.episodes:
        first = result.log.trajectory[0]
        hidden = named_constants(result.log.goal) - named_constants(first.state + first.statics)
        searched += bool(hidden)
        for step in result.log.trajectory:  # with the true rules, nothing is touched before it is seen
            if method == "clmasp":
                assert named_constants([step.action_atom]) <= named_constants(step.state + step.statics)
    assert searched == 3  # every goal started out of sight
    # Step passes over the search steps that the omniscient reference never takes
    env = make_env("household", "static", observability="partial")
    first_off = 0
    for result in report.episodes:
        reference = env.reset(seed=result.seed)[1]["reference_plan_atoms"]
        first_off += result.log.trajectory[0].action_atom != reference[0]
        assert result.step_score > 0
    assert first_off  # a search step first, which the old Step counted as a deviation (Step 0)


def _partial_run(env: str, setting: str):
    """Two nesyc episodes under partial observability."""
    agent = AgentConfig(method="nesyc")
    return run(RunConfig(env, setting, 2, observability="partial", agent=agent))


def _steps(report):
    return [step for result in report.episodes for step in result.log.trajectory]


def test_what_an_observation_reveals_is_no_effect_of_the_action():
    report = _partial_run("household", "static")
    opened = 0
    for step in _steps(report):
        action = parse_atom(step.action_atom)
        if step.affordance and action.name in {"open", "go_to"}:
            before, after = (_contents(facts, str(action.args[0])) for facts in (step.state, step.next_state))
            assert before == after
            opened += bool(after)
    assert opened


def _near_without_the_place(facts) -> list[str]:
    """close_to(Y) for a thing on or in a place the agent is not close to, and does not hold."""
    atoms = [parse_atom(f) for f in facts]
    out = []
    for atom in atoms:
        thing, place = (str(a) for a in atom.args) if atom.name in {"on", "inside"} else ("", "")
        near = {f"close_to({thing})", f"holding({thing})", f"close_to({place})"} & set(facts)
        if thing and f"close_to({thing})" in near and near == {f"close_to({thing})"}:
            out.append(f"close_to({thing})")
    return out


def test_what_a_walk_made_of_things_first_seen_there_did_not_hold_before_it():
    # virtualhome high seed 0 episode 1: walking to the kitchen table, first seen with an apple and a mug
    # on it, made the agent close to them; taken as revealed, those facts went into the state before the
    # walk, the refinement learned that a walk leaves things close (`not grabbable(Y1)`), and the agent
    # walked between cabinet and fridge to the step limit
    report = _partial_run("virtualhome", "high")
    walks = 0
    for step in _steps(report):
        assert _near_without_the_place(step.state) == [], step.action
        walks += parse_atom(step.action_atom).name == "walk" and step.affordance
    assert report.episodes[1].success and walks


def test_search_assumes_the_likeliest_unsearched_place_and_looks_again_when_all_are_searched():
    from nesyc_cli.agent.search import Priors, Search
    from nesyc_cli.formats.records import Example

    senses = Senses.of(load_templates("household"))
    seen = [
        Example("t", 1, "inspect(drawer_9)", ["at(mug_7,drawer_9)"], ["object(mug_7)", "pickupable(mug_7)"]),
        Example("u", 1, "inspect(shelf_9)", ["at(book_7,shelf_9)"], ["object(book_7)"]),
    ]
    search = Search(senses, Priors.of(senses, seen))
    statics = {"receptacle(drawer_1)", "receptacle(shelf_1)"}
    state = {"robot_at(shelf_1)"}
    assert search.lost(["at(mug_1,shelf_1)"], state, statics) == ["mug_1"]
    first = search.assumptions(["at(mug_1,shelf_1)"], state, statics)[0]
    assert first.fluents == {"at(mug_1,drawer_1)"}  # where T saw mugs, before any other place
    assert first.statics == {"object(mug_1)", "pickupable(mug_1)"}  # what every mug in T was
    search.observe({"at(_,drawer_1)"}, state, state)  # "In the drawer 1, you see nothing."
    assert [p for _, p in search.candidates("mug_1", state, statics)] == ["shelf_1"]
    search.observe({"at(_,shelf_1)"}, state, state)
    assert [p for _, p in search.candidates("mug_1", state, statics)] == ["drawer_1"]  # look again


def test_every_cell_of_a_grid_is_one_kind_of_place_though_t_saw_things_in_one_row_only():
    from nesyc_cli.agent.search import Priors, Search, kind
    from nesyc_cli.formats.records import Example

    assert (kind("loc_2_1"), kind("mug_12"), kind("steve")) == ("loc", "mug", "steve")
    senses = Senses.of(load_templates("crafting"))
    seen = [Example("t", 1, "pick(steve,log_0,loc_0_1)", ["at(log_0,loc_0_1)"], ["static(loc_0_1)"])]
    search = Search(senses, Priors.of(senses, seen))
    statics = {f"static(loc_{r}_{c})" for r in range(2) for c in range(2)}
    state = {"agentat(loc_0_0)"}
    search.observe({"at(_,loc_0_0)", "at(_,loc_0_1)"}, state, state)
    assert sorted(p for _, p in search.candidates("", state, statics)) == ["loc_1_0", "loc_1_1"]
    assert search.unsearched(state, statics)
    search.observe({"at(_,loc_1_0)", "at(_,loc_1_1)"}, state, state)
    assert not search.unsearched(state, statics)


def test_with_nothing_lost_the_agent_searches_every_place_once_before_it_gives_up():
    # planks need a log that neither the instruction names nor the agent has seen; seed 1's second
    # episode has it in the seventh place the search reaches, past the six searches of search_steps
    config = RunConfig("crafting", "static", 3, seed=1, agent=AgentConfig("clmasp"), observability="partial")
    report = run(config)
    assert [r.success for r in report.episodes] == [True] * 3


def test_after_every_place_was_searched_the_agent_looks_again_where_an_event_may_have_moved_it():
    # crafting low, episode seed 2002: a 4x4 grid, and the only log drifts (an event out of sight)
    # into a cell the sweep had already seen empty; after 15 sweep steps the agent used to give up
    from nesyc_cli.agent.agent import Agent
    from nesyc_cli.agent.runner import seed_examples
    from nesyc_cli.envs.ground_truth import expert_rules

    config = AgentConfig("clmasp", partial=True)
    agent = Agent("crafting", expert_rules("crafting", "static", 0), seed_examples("crafting"), config)
    env = make_env("crafting", "low", observability="partial")
    try:
        result = agent.run_episode(env, 2002, "crafting/low/clmasp/s2/0002")
    finally:
        env.close()
    assert result.success
    assert result.steps > 16  # it swept the 15 other cells, then found the log on a second look


def test_a_place_that_would_not_open_is_searched_again_once_its_own_state_changes():
    from nesyc_cli.agent.search import Priors, Search

    senses = Senses.of(load_templates("household"))
    search = Search(senses, Priors.of(senses, []))
    here = {"robot_at(cabinet_1)", "is_closed(cabinet_1)", "is_locked(cabinet_1)"}
    search.uncovered.add("cabinet_1")  # it tried to open it; it is locked
    search.searched.add(("at", "cabinet_1"))  # and gave it up for now
    search.observe(set(), here - {"robot_at(cabinet_1)"} | {"robot_at(shelf_1)"}, here)  # walking there
    assert "cabinet_1" in search.uncovered and ("at", "cabinet_1") in search.searched
    search.observe(set(), here, here - {"is_locked(cabinet_1)"})  # unlocked
    assert "cabinet_1" not in search.uncovered and ("at", "cabinet_1") not in search.searched


def test_a_lost_thing_behind_a_lock_is_found_by_ending_the_lock():
    # household high, episode seed 1000: the soap bar is in a locked cabinet; the seed set never shows
    # unlock succeeding. The agent unlocks it by experiment, and the unlocked cabinet is no longer
    # counted searched, so it opens it and finds the soap bar
    from nesyc_cli.agent.agent import Agent
    from nesyc_cli.agent.runner import seed_examples, starting_rules

    examples = seed_examples("household")
    config = AgentConfig(partial=True)
    rules = starting_rules("household", "nesyc", examples, None, 1, config, None)
    me = Agent("household", rules, examples, config, 1)
    env = make_env("household", "high", observability="partial")
    try:
        result = me.run_episode(env, 1000, "household/high/nesyc/s1/0000")
    finally:
        env.close()
    assert result.success, result.note
    actions = [s.action_atom for s in result.log.trajectory]
    unlocked = actions.index("unlock(cabinet_1)")
    assert "open(cabinet_1)" in actions[unlocked:]


def test_what_the_agent_is_close_to_is_always_observed_even_out_of_sight():
    # virtualhome high, seed 2001: walking from the open closet to the bed, the agent was still told it
    # was close to the pillow in the closet, and grabbing it failed for ever
    spec = {"located": ["inside({o},{r})"], "in_view": ["close_to({r})", "not closed({r})"]}
    sensor = Sensor.from_config(spec, "<test>")
    seen = {"close_to(closet_1)", "close_to(pillow_1)", "inside(pillow_1,closet_1)"}
    facts = {"close_to(bed_1)", "inside(pillow_1,closet_1)"}
    view, _ = sensor.view(facts, set(), seen, set(), {"pillow_1"})
    assert view == {"close_to(bed_1)", "inside(pillow_1,closet_1)"}


def test_what_a_closure_shows_is_revealed_and_what_the_rules_predict_is_an_effect():
    from nesyc_cli.agent.search import revealed

    senses = Senses.of(load_templates("household"))
    before = {"robot_at(drawer_1)", "is_closed(drawer_1)"}
    after = {"robot_at(drawer_1)", "at(mug_1,drawer_1)"}
    expected = {"robot_at(drawer_1)"}
    known = named_constants(before)
    assert revealed({"at(_,drawer_1)"}, senses, before, after, expected, known) == {"at(mug_1,drawer_1)"}
    assert revealed(set(), senses, before, after, after, known) == set()


@pytest.mark.parametrize("name", ["virtualhome", "crafting"])
def test_the_agent_searches_in_every_text_env(name):
    report = run(RunConfig(name, "static", 5, observability="partial"))
    assert [r.success for r in report.episodes] == [True] * 5


def test_standing_where_a_lost_thing_is_assumed_the_agent_looks_in_before_anything_else():
    # the goal is met under the assumption once the robot is at the sink: a plan that goes there at
    # once would leave the closed drawer unseen, then come back to it for ever
    from nesyc_cli.agent.agent import Agent, EpisodeState
    from nesyc_cli.agent.search import Priors, Search
    from nesyc_cli.envs.ground_truth import expert_rules

    agent = Agent(
        "household", expert_rules("household", "static", 0), [], AgentConfig("clmasp", partial=True)
    )
    search = Search(agent.senses, Priors.of(agent.senses, []))
    statics = {"receptacle(drawer_3)", "openable(drawer_3)", "receptacle(sink_basin_1)"}
    state = {"robot_at(drawer_3)", "is_closed(drawer_3)"}
    search.observe({"at(_,sink_basin_1)"}, state, state)  # seen to hold nothing
    goal = ["at(mug_1,drawer_3)", "robot_at(sink_basin_1)"]
    episode = EpisodeState("e", 0, "", "", state, statics, goal, [], {}, 0.0, 0, search=search)
    assert agent.plan(episode) and episode.plan == ["open(drawer_3)"]
    episode.state = {"robot_at(drawer_3)"}  # opened, and the mug is not in there
    search.uncovered.add("drawer_3")
    search.observe({"at(_,drawer_3)"}, state, episode.state)
    assert agent.plan(episode) and episode.plan == ["go_to(sink_basin_1)"]


def _hot_mug_in_hand():
    """The nesyc agent with the expert rules, at drawer 3 with a hot mug that put has failed on twice."""
    from nesyc_cli.agent.agent import Agent
    from nesyc_cli.envs.ground_truth import expert_rules
    from nesyc_cli.formats.records import Example

    agent = Agent("household", expert_rules("household", "static", 0), [], AgentConfig("nesyc"))
    statics = {"receptacle(drawer_3)", "receptacle(fridge_1)", "can_cool(fridge_1)", "coolable(mug_1)"}
    statics |= {"object(mug_1)", "pickupable(mug_1)"}
    state = {"robot_at(drawer_3)", "holding(mug_1)", "is_hot(mug_1)"}
    failed = [
        Example(f"f{i}", 0, "put(mug_1,drawer_3)", sorted(state), sorted(statics), sorted(state))
        for i in (1, 2)
    ]
    return agent, statics, state, failed


def test_an_action_that_keeps_failing_gets_a_shared_fluent_ended_before_it_is_tried_again():
    # after hot_objects, put fails while the mug is hot; the rules blame nothing, so the agent ends what
    # every failure shared about the mug and the drawer (not the goal, not what put requires)
    from nesyc_cli.agent.agent import EpisodeState

    agent, statics, state, failed = _hot_mug_in_hand()
    episode = EpisodeState(
        "e", 0, "", "", state, statics, ["at(mug_1,drawer_3)"], [], {}, 0.0, 0, memory=failed[:1]
    )
    assert agent.plan(episode) and episode.plan == ["put(mug_1,drawer_3)"]  # one failure: try again
    episode.memory, episode.plan = failed, []
    assert agent.plan(episode) and episode.plan == ["go_to(fridge_1)", "cool(mug_1,fridge_1)"]
    assert agent.plan(episode) and episode.plan == ["go_to(fridge_1)", "cool(mug_1,fridge_1)"]  # pending
    episode.ending = None  # given up: no plan reached its goal
    assert agent.plan(episode) and episode.plan == ["put(mug_1,drawer_3)"]  # each suspect once


def test_a_forbidden_action_whose_blocker_no_rule_ends_gets_it_ended_by_an_action_on_its_objects():
    # make run's household high seed 0 episode 4: the refinement learned that put fails on a hot mug, but
    # the seed set never showed cool ending is_hot, so there was no plan and the agent tried slicing the
    # mug until the step limit; ending the suspect with an action on the mug is the experiment to make
    from nesyc_cli.agent.agent import Agent, EpisodeState
    from nesyc_cli.envs.ground_truth import expert_rules

    _expert, statics, state, failed = _hot_mug_in_hand()
    lines = expert_rules("household", "static", 0).splitlines()
    lines = [line for line in lines if line != "-holds(is_hot(O),T+1) :- action(cool(O,R),T)."]
    rules = "\n".join([*lines, ":- action(put(O,R),T), holds(is_hot(O),T)."])
    agent = Agent("household", rules, [], AgentConfig("nesyc"))
    goal = ["at(mug_1,drawer_3)"]
    episode = EpisodeState("e", 0, "", "", state, statics, goal, [], {}, 0.0, 0, memory=failed)
    assert agent.plan(episode) and episode.plan == ["go_to(fridge_1)", "cool(mug_1,fridge_1)"]
    assert episode.ending == ("put(mug_1,drawer_3)", "is_hot(mug_1)", ["is_cool(mug_1)"])


def test_a_replan_midway_keeps_ending_the_suspect_until_it_is_ended():
    # household high seed 4 (hot_objects): after going to the fridge the observation shows more than the
    # rules expected and the agent replans; that replan must still cool the mug before it puts it down
    from nesyc_cli.agent.agent import EpisodeState

    agent, statics, state, failed = _hot_mug_in_hand()
    goal = ["at(mug_1,drawer_3)"]
    episode = EpisodeState("e", 0, "", "", state, statics, goal, [], {}, 0.0, 0, memory=failed)
    assert agent.plan(episode) and episode.plan == ["go_to(fridge_1)", "cool(mug_1,fridge_1)"]
    episode.state = {"robot_at(fridge_1)", "holding(mug_1)", "is_hot(mug_1)", "is_closed(fridge_1)"}
    episode.plan = []  # the replan after an unexpected observation
    assert agent.plan(episode) and episode.plan == ["cool(mug_1,fridge_1)"]
    episode.state = {"robot_at(fridge_1)", "holding(mug_1)", "is_cool(mug_1)", "is_closed(fridge_1)"}
    assert agent.plan(episode) and episode.plan == ["go_to(drawer_3)", "put(mug_1,drawer_3)"]
    assert episode.ending is None
