"""The PyBullet tabletop: physics decides grasps, facts match the simulation, text parses back to facts."""

from __future__ import annotations

import functools
import json

import numpy as np
import pytest

pytest.importorskip("pybullet")

from nesyc_cli.asp import PRECONDITION, load_rules, solve_text  # noqa: E402
from nesyc_cli.data import data_path  # noqa: E402
from nesyc_cli.envs.tabletop import (
    TabletopEnv,  # noqa: E402
    text,  # noqa: E402
)
from nesyc_cli.envs.tabletop.catalog import load_catalog  # noqa: E402
from nesyc_cli.envs.tabletop.collect import SEED_EPISODES  # noqa: E402
from nesyc_cli.envs.tabletop.env import SHIFTS  # noqa: E402
from nesyc_cli.envs.tabletop.sim import LIFT, REACH, TABLE_Z, Placement, Sim  # noqa: E402
from nesyc_cli.logic.terms import parse_atom  # noqa: E402
from nesyc_cli.templates import TemplateSet  # noqa: E402

TEMPLATES = TemplateSet.load(data_path("envs", "tabletop", "templates.yaml"))


@pytest.fixture(scope="module")
def sim():
    world = Sim(load_catalog())
    yield world
    world.close()


def grasp_alone(sim: Sim, name: str, grip: str):
    sim.build([Placement(name, 0.5, 0.05)])
    z0 = sim.position(name)[2]
    outcome = sim.grasp(name, sim.catalog.grips[grip])
    return outcome, sim.position(name)[2] - z0


def run_plan(env, commands):
    out = []
    for command in commands:
        out.append(env.step(command))
        if out[-1][2]:
            break
    return out


# ---------------------------------------------------------------- physics


def test_small_cube_is_grasped_and_lifted(sim):
    outcome, rose = grasp_alone(sim, "red_cube_1", "standard")
    assert outcome.ok
    assert rose > 0.8 * LIFT
    assert sim.touches_both(sim.bodies["red_cube_1"])
    assert abs(sim.gap() - 0.04) < 0.006  # the fingers rest on the 4 cm faces
    assert "holding(red_cube_1)" in sim.facts()


def test_oversized_box_is_not_grasped_and_physics_says_why(sim):
    outcome, rose = grasp_alone(sim, "cardboard_box_1", "balance")
    assert not outcome.ok and outcome.reason == "too_wide"
    assert outcome.detail["short_by"] > REACH  # the fingers stopped on the top face, short of the grasp point
    assert rose < 0.3 * LIFT
    assert not sim._side_contact(sim.bodies["cardboard_box_1"])
    assert "holding(cardboard_box_1)" not in sim.facts()


def test_heavy_block_slips_from_a_light_grip_but_not_a_strong_one(sim):
    light, rose_light = grasp_alone(sim, "wood_block_1", "focus")
    assert not light.ok and light.reason == "slips" and rose_light < 0.02
    strong, rose_strong = grasp_alone(sim, "wood_block_1", "balance")
    assert strong.ok and rose_strong > 0.8 * LIFT


def test_fragile_cup_breaks_under_the_balance_grip(sim):
    outcome, _ = grasp_alone(sim, "paper_cup_1", "balance")
    assert not outcome.ok and outcome.reason == "breaks"
    assert outcome.detail["peak_force"] > sim.catalog.spec("paper_cup_1").break_force
    assert "broken(paper_cup_1)" in sim.facts()
    gentle, rose = grasp_alone(sim, "paper_cup_1", "focus")
    assert gentle.ok and rose > 0.8 * LIFT and "broken(paper_cup_1)" not in sim.facts()


def test_a_crushed_cup_gives_way_under_any_grip_and_the_rules_say_so(sim):
    crushed, _ = grasp_alone(sim, "paper_cup_1", "balance")
    assert crushed.reason == "breaks"
    again = sim.grasp("paper_cup_1", sim.catalog.grips["focus"])  # focus lifts a whole cup (above)
    assert not again.ok and again.reason == "breaks" and "holding(paper_cup_1)" not in sim.facts()
    statics = sorted(sim.catalog.statics(["paper_cup_1"]))
    step = {"state": sorted(sim.facts()), "statics": statics, "action_atom": "grasp(paper_cup_1,focus)"}
    assert not admitted(preconditions(), step)
    assert admitted(preconditions(), {**step, "state": [s for s in step["state"] if "broken" not in s]})


def test_the_span_across_the_fingers_comes_from_the_pose(sim):
    import math

    sim.build([Placement("wood_block_1", 0.5, 0.0, yaw=math.radians(45))])
    assert abs(sim._span("wood_block_1", math.radians(45)) - 0.06) < 1e-3  # square to its faces
    assert abs(sim._span("wood_block_1", 0.0) - 0.06 * math.sqrt(2)) < 1e-3  # across its corners
    sim.build([Placement("paper_cup_1", 0.5, 0.0)])
    assert abs(sim._span("paper_cup_1", 0.3) - 0.064) < 1e-3


def test_a_failed_grasp_takes_the_hand_up_clear(sim):
    outcome, _ = grasp_alone(sim, "cardboard_box_1", "balance")
    assert outcome.reason == "too_wide"
    assert sim.ee()[2] > sim.top("cardboard_box_1") + 0.03
    assert not sim.client.getContactPoints(bodyA=sim.robot, bodyB=sim.bodies["cardboard_box_1"])


def test_hanoi_discs_spring_out_of_a_firm_grip_unharmed(sim):
    """A firm grip squeezes a thin disc out of the fingers; it is unharmed, so the next grip can be tried
    (a new kind of object teaches its grip by failing, not by being destroyed)."""
    firm, _ = grasp_alone(sim, "disc_2", "standard")
    assert not firm.ok and firm.reason == "springs_out"
    assert firm.detail["peak_force"] > sim.catalog.spec("disc_2").spring_force
    assert "broken(disc_2)" not in sim.facts()
    assert sim.grasp("disc_2", sim.catalog.grips["focus"]).ok


def test_a_grip_takes_only_what_fits_its_opening(sim):
    """Table 9's grips open the hand as wide as their grab region needs: the precision pinch opens 5 cm,
    so of two tiles alike but for their width it lifts the 4 cm one and lands on the 7 cm one, which the
    wider focus grip (twice the force, still gentle) lifts."""
    precision, focus = sim.catalog.grips["precision"], sim.catalog.grips["focus"]
    assert sim.catalog.spec("tile_1").width < precision.opening < sim.catalog.spec("tile_3").width
    small, rose = grasp_alone(sim, "tile_1", "precision")
    assert small.ok and rose > 0.8 * LIFT
    wide, rose = grasp_alone(sim, "tile_3", "precision")
    assert not wide.ok and wide.reason == "too_wide" and rose < 0.01
    assert grasp_alone(sim, "tile_3", "focus")[0].ok and focus.opening > sim.catalog.spec("tile_3").width


def test_a_round_object_rolls_out_of_a_grip_at_its_rim(sim):
    """Where the hand closes matters, not only how hard: the power grip closes 45 % of the diameter off
    the centre, where a round cup's side slopes away from the pads, so the cup is pushed out of the
    fingers; with the same force and opening at the centre it is lifted, and a square block as wide is
    held at its rim."""
    import dataclasses

    power = sim.catalog.grips["power"]
    assert grasp_alone(sim, "paper_cup_1", "power")[0].reason == "closes_on_nothing"
    soft = dataclasses.replace(power, force=sim.catalog.grips["standard"].force)
    sim.build([Placement("paper_cup_1", 0.5, 0.05)])
    assert sim.grasp("paper_cup_1", soft).reason == "closes_on_nothing"
    sim.build([Placement("paper_cup_1", 0.5, 0.05)])
    assert sim.grasp("paper_cup_1", dataclasses.replace(soft, offset=0.05)).ok
    assert "broken(paper_cup_1)" not in sim.facts()
    block, rose = grasp_alone(sim, "wood_block_1", "power")
    assert block.ok and rose > 0.8 * LIFT


# ---------------------------------------------------------------- the Gymnasium env


def test_check_env():
    from gymnasium.utils.env_checker import check_env

    env = TabletopEnv(task="pick_place")
    check_env(env, skip_render_check=True)
    env.close()


def test_deterministic_under_a_seed():
    def trace(env):
        obs, info = env.reset(seed=7)
        steps = run_plan(env, info["reference_plan"][:2])
        return [obs, info["facts"]] + [(o, i["facts"]) for o, _, _, _, i in steps]

    a, b = TabletopEnv(setting="low", task="stack"), TabletopEnv(setting="low", task="stack")
    first = trace(a)
    assert first == trace(b) == trace(a)
    assert trace(a)[0] != TabletopEnv(setting="low", task="stack").reset(seed=8)[0]


def test_reference_plan_reaches_the_goal_and_facts_match_the_simulation():
    env = TabletopEnv(task="stack")
    _, info = env.reset(seed=1)
    sim = env.sim
    for fact in info["facts"]:
        if fact.startswith("on(") and fact.endswith(",table)"):
            name = fact[3:-7]
            assert abs(sim.client.getAABB(sim.bodies[name])[0][2] - TABLE_Z) < 0.005
    *_, (obs, reward, terminated, truncated, info) = run_plan(env, info["reference_plan"])
    assert reward == 1.0 and terminated and not truncated
    for goal in info["goal"]:  # on(a,b): a rests right on b's top face
        a, b = goal[3:-1].split(",")
        assert abs(sim.client.getAABB(sim.bodies[a])[0][2] - sim.top(b)) < 0.005
        assert np.hypot(*(sim.position(a) - sim.position(b))[:2]) < 0.02


def test_in_and_holding_facts_match_positions():
    env = TabletopEnv(task="pick_place")
    _, info = env.reset(seed=2)
    obj, receptacle = info["goal"][0][3:-1].split(",")
    _, _, _, _, info = env.step(info["reference_plan"][0])
    assert f"holding({obj})" in info["facts"] and "gripper_open" not in info["facts"]
    assert env.sim.client.getAABB(env.sim.bodies[obj])[0][2] > TABLE_Z + 0.05
    _, _, done, _, info = env.step(info["reference_plan"][1])
    low, high = env.sim.client.getAABB(env.sim.bodies[receptacle])
    x, y, _ = env.sim.position(obj)
    assert done and low[0] < x < high[0] and low[1] < y < high[1]


def test_the_gripper_cannot_move_above_what_it_holds_and_the_rules_agree():
    env = TabletopEnv(task="pick_place")
    _, info = env.reset(seed=2)
    obj = info["goal"][0][3:-1].split(",")[0]
    before = env.step(info["reference_plan"][0])[4]
    assert f"holding({obj})" in before["facts"]
    obs, _, _, _, info = env.step(f"move_to({obj})")
    assert not info["success"] and f"The gripper holds the {obj.replace('_', ' ')} itself." in obs
    assert f"holding({obj})" in info["facts"] and info["facts"] == before["facts"]
    step = {"state": before["facts"], "statics": info["statics"], "action_atom": f"move_to({obj})"}
    assert not admitted(preconditions(), step)


def test_unknown_or_malformed_commands_do_nothing():
    env = TabletopEnv(task="pick_place")
    _, before = env.reset(seed=0)
    for command in [
        "fly(away)",
        "grasp(red_cube_1",
        "grasp(goal_tray,power)",
        "grasp(red_cube_1,iron)",
        "rotate(up,90)",
        "",
        "place(red_cube_1,red_cube_1)",
    ]:
        obs, reward, terminated, _, info = env.step(command)
        assert obs == "Nothing happens." and not info["success"] and info["action_atom"] is None
        assert reward == 0.0 and not terminated and info["facts"] == before["facts"]


def test_commands_are_atoms_and_render_action_gives_a_working_command():
    env = TabletopEnv(task="pick_place")
    _, info = env.reset(seed=3)
    atom = info["reference_plan"][0]
    command = TEMPLATES.render_action(atom)
    assert TEMPLATES.parse_action(command) == atom
    _, _, _, _, info = env.step(command)
    assert info["success"] and info["action_atom"] == atom


# ---------------------------------------------------------------- text


def replay_parse(env, seed, extra=()):
    obs, info = env.reset(seed=seed)
    parsed = TEMPLATES.apply(obs, set(), set())
    assert parsed.unmatched == []
    assert parsed.state == set(info["facts"]) and parsed.statics == set(info["statics"])
    assert TEMPLATES.parse_instruction(info["instruction"], info["facts"] + info["statics"]) == sorted(
        info["goal"]
    )
    state, texts = parsed.state, [obs]
    for command in [*extra, *info["reference_plan"]]:
        obs, _, terminated, truncated, info = env.step(command)
        parsed = TEMPLATES.apply(obs, state, set())
        assert parsed.unmatched == [], obs
        assert parsed.state == set(info["facts"]), obs
        assert parsed.failed == (not info["success"]), obs
        state = parsed.state
        texts.append(obs)
        if terminated or truncated:
            break
    return texts, info


@pytest.mark.parametrize(
    "setting,task,seed",
    [
        ("static", "pick_place", 0),
        ("static", "hanoi", 1),
        ("low", "clean_up", 2),
        ("high", "pick_place", 3),
        ("high", "hanoi", 4),
    ],
)
def test_text_parses_back_to_the_facts(setting, task, seed):
    wrong = {
        "pick_place": ["grasp(cardboard_box_1,power)", "grasp(paper_cup_1,power)"],
        "clean_up": ["grasp(paper_cup_1,power)", "place(paper_cup_1,trash_bin)"],
        "hanoi": [
            "grasp(tile_1,power)" if setting != "high" else "grasp(disc_1,standard)",
            "open_gripper",
            "rotate(left,90)",
            "move_to(peg_2)",
            "back_to_default_pose",
        ],
    }[task]
    texts, info = replay_parse(TabletopEnv(setting=setting, task=task), seed, wrong)
    if setting == "high":
        assert any(t.startswith("Your new task is to:") or " Your new task is to: " in t for t in texts)
        assert any(p["kind"] == "goal_change" for p in info["perturbations"])
    if setting != "static":
        assert any("Someone " in t for t in texts) == bool(
            [p for p in info["perturbations"] if p["kind"] in ("moved", "nudged")]
        )


def test_low_setting_moves_objects_and_says_so():
    env = TabletopEnv(setting="low", task="pick_place")
    _, info = env.reset(seed=5)
    seen = []
    for _ in range(8):
        obs, *_, info = env.step("open_gripper")
        seen.append(obs)
    events = [p for p in info["perturbations"] if p["kind"] in ("moved", "nudged")]
    assert len(events) == 2
    for event in events:
        name = event["detail"]["object"].replace("_", " ")
        verb = "moves" if event["kind"] == "moved" else "nudges"
        assert f"Someone {verb} the {name}." in seen[event["step"] - 1]
        assert (
            np.allclose(env.sim.position(event["detail"]["object"])[:2], event["detail"]["to"], atol=0.03)
            or event is not events[-1]
        )


def test_high_setting_brings_new_kinds_and_heavier_objects():
    env = TabletopEnv(setting="high", task="hanoi")
    _, info = env.reset(seed=0)
    assert {"disc(disc_1)", "thin(disc_1)", "round(disc_1)"} <= set(info["statics"])
    env = TabletopEnv(setting="high", task="pick_place")
    _, info = env.reset(seed=0)
    assert "very_heavy(iron_block_1)" in info["statics"]


@functools.lru_cache(maxsize=1)
def bitten_at_reset() -> int:
    """The first seed from 1000 whose high pick-and-place is bitten at reset. Which one it is follows from
    the planner's tie-break among CLMASP's shortest plans (a change of the planner moved it), so the tests
    below find it rather than name it."""
    env = TabletopEnv(setting="high")
    try:
        for seed in range(1000, 1040):
            _, info = env.reset(seed=seed)
            shifts = [p["step"] for p in info["perturbations"] if p["kind"] == "precondition_shift"]
            if info["task"] == "pick_place" and info["bitten"] and shifts == [0]:
                return seed
    finally:
        env.close()
    raise AssertionError("no high pick-and-place from seed 1000 to 1039 is bitten at reset")


def clmasp_episode(seed: int, setting: str = "high", steps: int = 6):
    """CLMASP's episode from `seed` (the agent itself, as the runner builds it, cut at `steps`), with
    each plan it made beside the one the env reads off its expert rules from the same state."""
    from nesyc_cli.agent.agent import Agent, AgentConfig
    from nesyc_cli.envs import make_env
    from nesyc_cli.envs.ground_truth import expert_rules

    env = make_env("tabletop", setting)
    agent = Agent("tabletop", expert_rules("tabletop"), [], AgentConfig(method="clmasp", max_steps=steps))
    plans = []
    made = agent._plan

    def plan(program, state, statics, goal):
        result = made(program, state, statics, goal)
        inner = env.unwrapped
        assert (set(state), set(statics), list(goal)) == (inner.facts, inner.statics, inner.goal)
        plans.append((list(result.actions), inner._fixed_plan()))
        return result

    agent._plan = plan
    try:
        return agent.run_episode(env, seed, f"tabletop/{setting}/clmasp/{seed}"), plans
    finally:
        env.close()


def test_the_plan_a_change_is_tried_on_is_the_one_clmasp_makes():
    """The env asks whether a change bites CLMASP: it must try it on CLMASP's own plans, from the state
    it plans in (the planner's tie-break among shortest plans decides the grip, and a change of the
    planner changed it: balance before the state reduction of symmetry, power since)."""
    result, plans = clmasp_episode(bitten_at_reset())
    assert result.bitten and result.failed_actions >= 2 and len(plans) >= 3
    assert all(mine == env_plan for mine, env_plan in plans), plans


def run_until_failure(env, plan: list[str]) -> list[str]:
    """Step `plan` until a command fails: the commands run, the failed one last (asserted)."""
    done = []
    for command in plan:
        done.append(command)
        if not env.step(command)[4]["success"]:
            return done
    raise AssertionError(f"{plan} did not fail")


def grips_that_do_it(env, name: str, rest: list[str]) -> list[str]:
    """The grips with which grasping `name` and then `rest` meet the goal from here (each tried from
    here, the simulation left as it was)."""
    sim, found = env.live_sim, []
    saved = sim.save()
    for grip in env.catalog.grips:
        sim.restore(saved)
        saved = sim.save()
        ok = all(env._act(c)[2] for c in [f"grasp({name},{grip})", *rest])
        found += [grip] * (ok and all(g in sim.facts() for g in env.goal))
    sim.restore(saved)
    return found


def test_a_high_shift_breaks_the_expert_rules_plan_and_another_grip_still_does_it():
    env = TabletopEnv(setting="high")
    _, info = env.reset(seed=bitten_at_reset())  # a pick-and-place with a shift at the start
    assert info["task"] == "pick_place"
    shift = next(p["detail"] for p in info["perturbations"] if p["kind"] == "precondition_shift")
    assert info["bitten"] and shift["shift"] in SHIFTS and shift["factor"] in SHIFTS[shift["shift"]]
    plan = env._fixed_plan()  # CLMASP's (test_the_plan_a_change_is_tried_on_is_the_one_clmasp_makes)
    assert plan[0].startswith("grasp(") and len(plan) == 2, plan
    run_until_failure(env, plan)  # its grasp, or the place that follows it, fails under the change
    assert grips_that_do_it(env, str(parse_atom(plan[0]).args[0]), plan[1:])
    env.close()


def test_a_high_shift_also_breaks_the_plan_the_expert_rules_give_after_its_failure():
    """CLMASP replans after a failure with the same rules: a change that bites keeps its plans failing."""
    env = TabletopEnv(setting="high")
    _, info = env.reset(seed=bitten_at_reset())  # a pick-and-place with a shift at the start
    assert info["bitten"]
    first = run_until_failure(env, env._fixed_plan())
    again = run_until_failure(env, env._fixed_plan())
    grasped = {str(parse_atom(c).args[0]) for c in first + again if c.startswith("grasp(")}
    assert len(grasped) == 1 and not all(g in env.facts for g in env.goal), (first, again)
    env.close()


def test_a_change_the_expert_rules_replan_gets_past_does_not_bite(monkeypatch):
    """If the plan the expert rules give after the failure grasps with a grip that works from there, a
    fixed-rule agent gets past the change by the planner's choice: that is no bite (it counted as one
    when the env only asked whether some other grip worked). Each grip is put in the replan in turn."""
    env = TabletopEnv(setting="high")
    _, info = env.reset(seed=bitten_at_reset())
    shift = next(p["detail"] for p in info["perturbations"] if p["kind"] == "precondition_shift")
    kind, target = shift["shift"], shift.get("grip", shift.get("object", ""))
    plan = env._fixed_plan()
    assert env._try_out(plan, kind, target) == "bites"
    name = str(parse_atom(plan[0]).args[0])
    verdicts = {}
    for grip in env.catalog.grips:
        replan = [f"grasp({name},{grip})", *plan[1:]]
        monkeypatch.setattr(env, "_fixed_plan", lambda facts=None, replan=replan: replan)
        verdicts[grip] = env._try_out(plan, kind, target)
    assert set(verdicts.values()) == {"bites", "harmless"}, verdicts
    monkeypatch.undo()
    # the grips whose replan does not bite are those that do the task from where the failure left it
    for command in plan:
        if not env._act(command)[2]:
            break
    works = set(grips_that_do_it(env, name, plan[1:]))
    assert {g for g, verdict in verdicts.items() if verdict == "harmless"} == works, verdicts
    env.close()


def test_a_two_step_task_gets_its_change_of_dynamics_before_its_only_grasp(monkeypatch):
    """A pick-and-place grasps at its first step and is done at its second: a change drawn for a later
    step could break nothing, so it is tried at reset (both seeds drew step 1 or 2), and kept there
    when it bites."""
    from nesyc_cli.envs.tabletop import env as env_module

    drawn = []
    monkeypatch.setattr(env_module, "reference_plan", lambda *a, **k: drawn.append(1) or ["x", "y", "z"])
    env = TabletopEnv(setting="high")
    unclamped = []
    for seed in (2000, 2001):  # with a three-step plan whose last step is no grasp: no clamp
        env.reset(seed=seed)
        unclamped.append(env.shift_step)
    monkeypatch.undo()
    assert drawn and all(step in (1, 2) for step in unclamped), unclamped
    tried = []
    try_out = env._try_out
    monkeypatch.setattr(env, "_try_out", lambda *a: tried.append(env.steps) or try_out(*a))
    for seed in (2000, 2001):
        tried.clear()
        _, info = env.reset(seed=seed)
        assert info["task"] == "pick_place"
        shifts = [p["step"] for p in info["perturbations"] if p["kind"] == "precondition_shift"]
        assert tried and set(tried) == {0} and shifts == [0] * info["bitten"], (seed, tried, shifts)
    env.close()


def test_rgb_array_pictures(tmp_path):
    from nesyc_cli.envs.tabletop.render import render_episode

    env = TabletopEnv(task="pick_place", render_mode="rgb_array", width=160, height=120)
    _, info = env.reset(seed=0)
    image = env.render()
    assert image.shape == (120, 160, 3) and image.dtype == np.uint8 and image.std() > 5
    paths = render_episode(env, info["reference_plan"][:1], tmp_path)
    names = ["step_000.png", "step_001.png", "contact_sheet.png", "episode.gif"]
    assert [p.name for p in paths] == names
    assert all(p.stat().st_size > 1000 for p in paths)


def test_every_frame_has_a_caption_and_the_gif_shows_the_skill(tmp_path):
    import imageio.v3 as iio
    import matplotlib.image as mpimg

    from nesyc_cli.envs.tabletop.render import caption, render_episode

    env = TabletopEnv(task="pick_place", render_mode="rgb_array")
    _, info = env.reset(seed=0)
    commands = ["grasp(cardboard_box_1,power)", info["reference_plan"][0]]
    paths = render_episode(env, commands, tmp_path)
    for path in paths[:3]:
        frame = mpimg.imread(path)[:, :, :3]
        assert frame.shape == (480, 640, 3)
        band, above = frame[-12:].mean(), frame[-60:-40].mean()
        assert band < 0.5 * above  # the dark caption band along the bottom, with text in it
        assert frame[-12:].max() > 0.9
    movie = iio.imread(paths[-1])
    assert len(movie) > 2 * len(commands) + 1  # frames during the skills, not one per step
    failed = {"success": False, "caption": {"reason": "The grasp fails.", "events": [], "new_task": None}}
    assert caption(1, commands[0], failed) == "1. grasp(cardboard_box_1,power): FAILED - The grasp fails."
    ok = {
        "success": True,
        "caption": {"reason": "", "events": ["Someone moves the red cube 1."], "new_task": "Put X."},
    }
    assert caption(2, "open_gripper", ok).split("\n") == [
        "2. open_gripper: ok",
        "event: Someone moves the red cube 1.",
        "new task: Put X.",
    ]


def test_the_labels_of_a_stacked_tower_do_not_overlap_and_stay_over_their_pieces():
    from PIL import Image, ImageDraw, ImageFont

    from nesyc_cli.envs.tabletop.render import _overlap, label_layout
    from nesyc_cli.templates import to_display

    env = TabletopEnv(task="hanoi", render_mode="rgb_array")
    env.reset(seed=1)
    labels = env.unwrapped.live_sim.labels(640, 480)
    draw, font = ImageDraw.Draw(Image.new("RGB", (640, 480))), ImageFont.load_default(size=11)
    tower = [(n, u, v) for n, u, v in labels if n.startswith(("tile_", "peg_1"))]
    # unmoved, the tower's labels (each 14 px over its piece's top) would cover one another
    unmoved = [draw.textbbox((u, v - 14), to_display(n), font=font, anchor="md") for n, u, v in tower]
    assert any(_overlap(a, b) for i, a in enumerate(unmoved) for b in unmoved[i + 1 :])
    placed = label_layout(draw, labels, font)
    assert sorted(text for text, _, _ in placed) == sorted(to_display(n) for n, _, _ in labels)
    boxes = [box for _, _, box in placed]
    assert not any(_overlap(a, b) for i, a in enumerate(boxes) for b in boxes[i + 1 :])
    for _text, (u, v), box in placed:  # above its object, in its column
        assert abs((box[0] + box[2]) / 2 - u) < 1 and box[3] <= v


def test_contact_sheet_titles_are_whole_and_inside_the_page():
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    from nesyc_cli.envs.tabletop.render import sheet

    long = (
        "1. grasp(disc_1,standard): FAILED - The disc 1 springs out of the fingers and lands beside the peg."
    )
    captions = ["0. start", long, "2. grasp(disc_1,focus): ok", long, long]
    figure = sheet([np.zeros((480, 640, 3), dtype=np.uint8)] * 5, captions)
    renderer = FigureCanvasAgg(figure).get_renderer()
    titles = [axes._left_title for axes in figure.axes]  # set_title(loc="left")
    assert ["".join(t.get_text().split()) for t in titles] == ["".join(c.split()) for c in captions]
    page = figure.bbox
    extents = [t.get_window_extent(renderer) for t in titles]
    for extent in extents:
        assert page.x0 <= extent.x0 and extent.x1 <= page.x1 and page.y0 <= extent.y0 and extent.y1 <= page.y1
    for axes, extent in zip(figure.axes, extents, strict=True):  # over its own frame, as wide at most
        frame = axes.get_window_extent(renderer)
        assert extent.y0 >= frame.y1 - 1 and extent.x1 <= frame.x1 + 1


# ---------------------------------------------------------------- stacking and the Tower of Hanoi


def hanoi(seed=1, setting="static"):
    env = TabletopEnv(setting=setting, task="hanoi")
    _, info = env.reset(seed=seed)
    return env, info


def test_a_covered_object_cannot_be_lifted_alone():
    env, info = hanoi()
    assert {"on(tile_1,tile_2)", "on(tile_2,tile_3)", "on(tile_3,peg_1)"} <= set(info["facts"])
    before = {n: env.sim.position(n) for n in ("tile_1", "tile_2", "tile_3")}
    obs, _, _, _, info = env.step("grasp(tile_3,standard)")
    assert not info["success"] and "Something lies on the tile 3." in obs
    assert "holding(tile_3)" not in info["facts"] and "on(tile_3,peg_1)" in info["facts"]
    for name, where in before.items():
        assert np.allclose(env.sim.position(name), where, atol=0.002)


def test_a_placement_onto_something_covered_fails_before_the_arm_moves():
    """A legal Hanoi move in all but one thing: the larger piece (or the peg) has a piece on it already.
    The hand keeps the piece and nothing moves; the expert rules and the sensed facts agree."""
    env, _ = hanoi()
    info = env.step("grasp(tile_1,standard)")[4]
    before = {n: env.sim.position(n) for n in ("tile_2", "tile_3")}
    for target, under in (("tile_3", "tile_2"), ("peg_1", "tile_3")):
        state = info["facts"]
        obs, _, _, _, info = env.step(f"place(tile_1,{target})")
        assert not info["success"] and f"Something lies on the {target.replace('_', ' ')} already." in obs
        assert "holding(tile_1)" in info["facts"] and f"on({under},{target})" in info["facts"]
        step = {"state": state, "statics": info["statics"], "action_atom": f"place(tile_1,{target})"}
        assert f"clear({target})" not in state and not admitted(preconditions(), step)
    for name, where in before.items():
        assert np.allclose(env.sim.position(name), where, atol=0.002)


def test_a_piece_slides_down_the_peg_rod_and_the_rod_collides():
    env, info = hanoi()
    env.step("grasp(tile_1,standard)")
    _, _, _, _, info = env.step("place(tile_1,peg_2)")
    assert info["success"] and "on(tile_1,peg_2)" in info["facts"]
    sim, peg = env.sim, env.catalog.spec("peg_2")
    assert np.hypot(*(sim.position("tile_1") - sim.position("peg_2"))[:2]) < peg.rod + 0.006  # around it
    assert abs(sim.client.getAABB(sim.bodies["tile_1"])[0][2] - (TABLE_Z + peg.height)) < 0.004
    assert sim.client.getAABB(sim.bodies["peg_2"])[1][2] > TABLE_Z + peg.height + peg.rod_height - 0.001
    sim.build([Placement("peg_2", 0.6, 0.0), Placement("red_cube_1", 0.6, 0.0, TABLE_Z + 0.07)])
    assert sim.position("red_cube_1")[2] > TABLE_Z + peg.height + 0.02  # a cube rests on the rod's top


def test_illegal_hanoi_moves_fail_by_the_rules_of_the_game():
    env, info = hanoi()
    assert "one piece at a time and only onto a peg or a larger piece" in info["instruction"] or (
        "a piece may only go onto a peg or a larger piece" in info["instruction"]
    )
    assert {"smaller(tile_1,tile_2)", "smaller(tile_2,tile_3)", "piece(tile_1)"} <= set(info["statics"])
    for command in ("grasp(tile_1,standard)", "place(tile_1,peg_2)", "grasp(tile_2,standard)"):
        assert env.step(command)[4]["success"], command
    obs, _, _, _, info = env.step("place(tile_2,tile_1)")
    assert not info["success"] and "holding(tile_2)" in info["facts"]
    assert "The rules of the game forbid putting the tile 2 on the smaller tile 1." in obs
    obs, _, _, _, info = env.step("place(tile_2,table)")
    assert not info["success"] and "holding(tile_2)" in info["facts"]
    assert "The rules of the game let the tile 2 go only onto a peg or a larger piece." in obs
    assert env.step("place(tile_2,peg_3)")[4]["success"]


def test_hanoi_goal_conditions_count_only_what_the_task_changes():
    _, info = hanoi()
    assert len(info["goal"]) == 3 and info["goal_changes"] == [info["goal"][0]]


def test_expert_rules_need_clear_objects_and_keep_the_game_rule():
    env, info = hanoi()
    rules = preconditions()
    step = {"state": info["facts"], "statics": info["statics"]}
    assert not admitted(rules, {**step, "action_atom": "grasp(tile_3,standard)"})
    assert admitted(rules, {**step, "action_atom": "grasp(tile_1,standard)"})
    state = ["holding(tile_2)", "on(tile_1,peg_2)", "on(tile_3,peg_1)", "clear(tile_1)", "clear(tile_3)"]
    for target, ok in (
        ("tile_1", False),
        ("table", False),
        ("goal_tray", False),
        ("peg_3", True),
        ("tile_3", True),
    ):
        place = {
            "state": state + ["clear(peg_3)"],
            "statics": info["statics"],
            "action_atom": f"place(tile_2,{target})",
        }
        assert admitted(rules, place) == ok, target
    # a held piece may be seen clear, and yet nothing goes onto itself
    onto_itself = {"state": [*state, "clear(tile_2)"], "statics": info["statics"]}
    assert not admitted(rules, {**onto_itself, "action_atom": "place(tile_2,tile_2)"})


# ---------------------------------------------------------------- events


def test_events_are_their_own_changes_and_never_touch_what_the_action_named():
    env = TabletopEnv(setting="low", task="pick_place")
    seen = 0
    for seed in range(4):
        _, info = env.reset(seed=seed)
        for command in info["reference_plan"] + ["open_gripper"] * 6:
            before = set(info["facts"])
            obs, _, done, _, info = env.step(command)
            events = [
                p for p in info["perturbations"] if p["step"] == env.steps and p["kind"] != "goal_change"
            ]
            assert obs == " ".join(info["observations"])
            if not events:
                assert info["action_facts"] == info["facts"] and len(info["observations"]) == 1
                continue
            seen += 1
            own, event = info["observations"]  # the event is an observation of its own, after the action's
            assert "Someone" not in own and event.startswith("Someone")
            assert all(c in event for c in text.changes(set(info["action_facts"]), set(info["facts"])))
            moved = events[0]["detail"]["object"]
            named = {str(a) for a in parse_atom(info["action_atom"]).args} if info["action_atom"] else set()
            assert moved not in named and f"holding({moved})" not in info["facts"]
            changed = set(info["facts"]) ^ set(info["action_facts"])
            assert all(moved in f or f.startswith("clear(") for f in changed), changed
            assert not any(moved in f for f in set(info["action_facts"]) ^ before)
            said = obs.index(f"Someone {'moves' if events[0]['kind'] == 'moved' else 'nudges'} the ")
            assert all(obs.index(s) < said for s in text.changes(before, set(info["action_facts"])))
            if done:
                break
    assert seen >= 3


# ---------------------------------------------------------------- rules and the seed set


def preconditions():
    program = load_rules(data_path("rules", "tabletop.lp").read_text(), "rules/tabletop.lp")
    return "\n".join(r.text for r in program.of_kind(PRECONDITION))


def admitted(rules: str, step: dict) -> bool:
    facts = [f"holds({f},0)." for f in step["state"]] + [f"{s}." for s in step["statics"]]
    return bool(
        solve_text(rules + "\n" + "\n".join(facts) + f"\naction({step['action_atom']},0).").satisfiable
    )


def test_seed_set_and_expert_rules_agree_with_the_physics():
    lines = data_path("experiences", "tabletop_complete.jsonl").read_text().splitlines()
    episodes = [json.loads(line) for line in lines]
    assert len(episodes) == SEED_EPISODES
    steps = [s for e in episodes for s in e["trajectory"]]
    failed = {s["action_atom"] for s in steps if not s["affordance"]}
    assert {"grasp(cardboard_box_1,power)", "grasp(paper_cup_1,power)"} <= failed
    assert any(a.startswith("grasp(wood_block_1,") for a in failed)
    rules = preconditions()
    for step in steps:  # a hand stopped by a neighbour is the layout's doing, which no rule states
        if (
            step["action_atom"].startswith("grasp(")
            and "The hand stops short" not in step["next_observation"]
        ):
            assert admitted(rules, step) == step["affordance"], step["action_atom"]


def test_seed_set_has_near_misses_onto_covered_things_and_unstacking_moves():
    """Placements that the game allows but for something lying on the target already (a Hanoi peg or
    piece, a cube), and lifts of an object off the one it was just
    stacked on, so that what was below is seen clear again."""
    episodes = _seed_set("complete")
    covered = [
        s
        for e in episodes
        for s in e["trajectory"]
        if s["action_atom"].startswith("place(") and "already." in s["next_observation"]
    ]
    targets = {s["action_atom"][:-1].split(",")[1] for s in covered}
    assert any(t.startswith(("peg_", "tile_")) for t in targets) and any("cube" in t for t in targets)
    for step in covered:
        target = step["action_atom"][:-1].split(",")[1]
        assert not step["affordance"] and f"clear({target})" not in step["state"]
        assert step["state"] == step["next_state"]
    lifts = 0
    for e in episodes:
        for put, lift in zip(e["trajectory"], e["trajectory"][1:], strict=False):
            obj, _, onto = put["action_atom"][len("place(") : -1].partition(",")
            stacked = put["affordance"] and put["action_atom"].startswith("place(")
            if stacked and f"object({onto})" in put["statics"] and f"piece({onto})" not in put["statics"]:
                off = lift["affordance"] and lift["action_atom"].startswith(f"grasp({obj},")
                lifts += off and f"clear({onto})" in lift["next_state"]
    assert lifts >= 2


def _seed_set(variant):
    lines = data_path("experiences", f"tabletop_{variant}.jsonl").read_text().splitlines()
    return [json.loads(line) for line in lines]


def test_noisy_seed_set_is_the_complete_one_with_a_tenth_of_the_labels_flipped():
    complete, noisy = _seed_set("complete"), _seed_set("noisy")
    assert len(noisy) == len(complete) == SEED_EPISODES
    flipped = 0
    for clean, dirty in zip(complete, noisy, strict=True):
        assert dirty["label_noise"] == 0.1
        for i, (a, b) in enumerate(zip(clean["trajectory"], dirty["trajectory"], strict=True)):
            assert {**a, "affordance": None} == {**b, "affordance": None}
            assert (a["affordance"] != b["affordance"]) == (i in dirty["flipped_steps"])
        flipped += len(dirty["flipped_steps"])
    assert flipped == round(0.1 * sum(len(e["trajectory"]) for e in complete))


def test_imperfect_seed_set_never_shows_the_auxiliary_skills_but_keeps_the_grip_failures():
    from nesyc_cli.envs.tabletop.collect import IMPERFECT

    steps = [s for e in _seed_set("imperfect") for s in e["trajectory"]]
    assert not {s["action_atom"].split("(")[0] for s in steps} & set(IMPERFECT)
    failed = {s["action_atom"] for s in steps if not s["affordance"]}
    assert {"grasp(cardboard_box_1,power)", "grasp(paper_cup_1,power)"} <= failed


@pytest.fixture(scope="module")
def induced():
    """The rules the learner induces from the complete seed set."""
    from nesyc_cli.agent.runner import seed_examples
    from nesyc_cli.induction import InductionConfig, induce

    return induce(seed_examples("tabletop"), InductionConfig())


def test_the_seed_set_teaches_the_game_rule_and_letting_go(induced):
    """The learner, on the complete seed set, forbids every move off the pegs that the referee refused
    and every drop of a piece; and it learns that letting go releases the object."""
    result = induced
    learned = "\n".join(r.text for r in result.rules if r.kind == PRECONDITION)
    assert "-holds(holding(Y1),T+1) :- action(open_gripper,T), holds(holding(Y1),T)." in {
        r.text for r in result.rules
    }
    moves = [
        s
        for e in _seed_set("complete")
        for s in e["trajectory"]
        if s["action_atom"].startswith("place(tile_") and "holding(" in " ".join(s["state"])
    ]
    assert sum(not s["affordance"] for s in moves) >= 10
    for step in moves:
        if not _onto_fallen(step):
            assert admitted(learned, step) == step["affordance"], step["action_atom"]
    drops = [s for e in _seed_set("complete") for s in e["trajectory"] if s["action_atom"] == "open_gripper"]
    assert sum(not s["affordance"] for s in drops) >= 3 and sum(s["affordance"] for s in drops) >= 10
    assert all(admitted(learned, s) == s["affordance"] for s in drops)


def test_the_learned_rules_agree_with_the_simulator_on_every_placement(induced):
    """Onto the table and into the bins, where nothing is ever clear, placements succeed: the learned
    rules admit every placement the simulator allowed and refuse every one it refused, and a placement
    onto a covered peg, which the seed set never tried, is refused too (clear(B) guarded by peg(B))."""
    learned = "\n".join(r.text for r in induced.rules if r.kind == PRECONDITION)
    steps = [
        s for e in _seed_set("complete") for s in e["trajectory"] if s["action_atom"].startswith("place(")
    ]
    assert sum(s["affordance"] for s in steps) >= 60 and sum(not s["affordance"] for s in steps) >= 10
    assert {s["action_atom"].split(",")[1] for s in steps if s["affordance"]} >= {"table)", "goal_tray)"}
    for step in steps:
        if not _onto_fallen(step) and not _onto_covered_object(step):
            assert admitted(learned, step) == step["affordance"], step["action_atom"]
    onto = next(s for s in steps if s["affordance"] and s["action_atom"].endswith(",peg_3)"))
    covered = {**onto, "state": [f for f in onto["state"] if f != "clear(peg_3)"]}
    assert not admitted(learned, covered)


def _onto_fallen(step) -> bool:
    """The scene holds a mishap the facts only half show: a Hanoi piece fell over, or the target is lifted
    along by nothing the sensors name (once in the seed set, a balance grasp of tile 1 dragged tile 2
    off the tower). What a placement does then is no rule to learn from one case."""
    target = step["action_atom"][:-1].split(",")[1]
    loose = f"object({target})" in step["statics"]
    lying = any(f.startswith((f"on({target},", f"in({target},", f"holding({target})")) for f in step["state"])
    fallen = [f[len("tilted(") : -1] for f in step["state"] if f.startswith("tilted(")]
    return any(f"piece({n})" in step["statics"] for n in fallen) or (loose and not lying)


def _onto_covered_object(step) -> bool:
    """The held object is set onto another loose object (no Hanoi piece) that something covers."""
    obj, _, target = step["action_atom"][len("place(") : -1].partition(",")
    held = step["action_atom"].startswith("place(") and f"holding({obj})" in step["state"]
    loose = f"object({target})" in step["statics"] and f"piece({target})" not in step["statics"]
    return held and loose and f"clear({target})" not in step["state"]


@pytest.mark.xfail(strict=True, reason="the learner guards clear(B) by piece(O) (learner8's part)")
def test_the_learned_rules_refuse_a_cube_onto_a_covered_cube(induced):
    """The seed set's near misses of a cube onto a covered cube fail in the simulator; the learned
    rules still admit them, as they learn the clear target only for pieces and pegs."""
    learned = "\n".join(r.text for r in induced.rules if r.kind == PRECONDITION)
    steps = [s for e in _seed_set("complete") for s in e["trajectory"] if _onto_covered_object(s)]
    assert steps and not any(s["affordance"] for s in steps)
    assert not any(admitted(learned, s) for s in steps)


def test_the_learned_rules_refuse_a_piece_onto_an_object_kind_never_seen_under_one(induced):
    """The game lets a piece go only onto a peg or a larger piece; a cup never stood under one in the
    seed set. The explorer tries a piece onto a loose object as a kind of forbidden move of its own, so
    the rules learned from this set state the game's rule, not the kinds of object it saw (block(B))."""
    learned = "\n".join(r.text for r in induced.rules if r.kind == PRECONDITION)
    held = next(
        s
        for e in _seed_set("complete")
        for s in e["trajectory"]
        if s["affordance"]
        and s["action_atom"].startswith("place(tile_2,")
        and "holding(tile_2)" in s["state"]
    )
    cup = {"cup(paper_cup_1)", "object(paper_cup_1)", "medium(paper_cup_1)", "light(paper_cup_1)"}
    unseen = {
        **held,
        "action_atom": "place(tile_2,paper_cup_1)",
        "state": [*held["state"], "clear(paper_cup_1)"],
        "statics": sorted(set(held["statics"]) | cup),
    }
    assert not admitted(learned, unseen)


def test_the_learned_rules_keep_the_size_order_for_pieces_never_seen(induced):
    """The seed set has tiles only; the high setting's discs obey the same game: the learned rules
    refuse a larger disc onto a smaller one and admit the smaller onto the larger."""
    learned = "\n".join(r.text for r in induced.rules if r.kind == PRECONDITION)
    discs = ["disc(disc_1)", "disc(disc_3)", "piece(disc_1)", "piece(disc_3)", "smaller(disc_1,disc_3)"]
    statics = [*discs, "object(disc_1)", "object(disc_3)", "thin(disc_1)", "thin(disc_3)"]
    for held, onto, ok in (("disc_3", "disc_1", False), ("disc_1", "disc_3", True)):
        state = [f"holding({held})", f"clear({onto})", f"on({onto},peg_2)", "at_home"]
        step = {"state": state, "statics": statics, "action_atom": f"place({held},{onto})"}
        assert admitted(learned, step) == ok, step["action_atom"]
