"""TabletopEnv: the Gymnasium face of the PyBullet tabletop. Text in, text out; physics in between."""

from __future__ import annotations

import functools
import math
import string

import gymnasium as gym
import numpy as np

from nesyc_cli.envs import check_setting, load_templates
from nesyc_cli.envs.tabletop import text
from nesyc_cli.envs.tabletop.catalog import load_catalog
from nesyc_cli.envs.tabletop.sim import Outcome, Placement, Sim
from nesyc_cli.envs.tabletop.tasks import TASKS, free_at, hanoi_goal, make_scenario, reference_plan
from nesyc_cli.errors import EnvError
from nesyc_cli.logic.terms import TermSyntaxError, parse_atom

CHARSET = string.ascii_letters + string.digits + " .,:;!?'()_-"
MAX_TEXT = 8192
WALL = 0.005  # a receptacle's wall thickness (sim._receptacle)
SPOT_MARGIN = 0.012
# the factors each change of dynamics is tried with, mildest first: on every grip's force, on one
# grip's force, on an object's mass, on its friction
SHIFTS = {
    "weaker_gripper": (0.4, 0.2, 0.1),
    "weaker_grip": (0.3, 0.1, 0.04),
    "heavier": (2.0, 5.0, 15.0, 30.0, 60.0),
    "slippery": (0.3, 0.15),
}
SHIFT_PROBES = 8  # changes tried out per attempt, each by running the fixed plan in the simulation
SHIFT_ATTEMPTS, SHIFT_WAIT = 3, 2  # when none bites: steps until the next attempt, attempts at most
SHIFT_WORDS = {
    "weaker_gripper": "the gripper grows weaker",
    "weaker_grip": "one grip grows weaker",
    "heavier": "an object grows heavier",
    "slippery": "an object grows slippery",
}
DIRECTIONS = {"left": 1, "counterclockwise": 1, "anticlockwise": 1, "right": -1, "clockwise": -1}


class TabletopEnv(gym.Env):
    """A Franka Panda at a table (`nesyc/Tabletop-v0`); PyBullet decides whether a grasp holds.

    ## Description
    Options for reset: {"task": one of pick_place, clean_up, stack, hanoi}. Without it the task is drawn
    from the seed. Settings: static; low (objects are nudged or moved by someone during the episode);
    high (new kinds of object, a very heavy block, perturbations, a goal change mid-episode, and one
    unannounced change of dynamics that breaks CLMASP's plan, and its plan again after that failure:
    a weaker gripper, a heavier or a slippery object; `info["bitten"]` says whether one was applied).
    The plans a change is tried on are CLMASP's own (`_fixed_plan`: its rules and its planner call),
    so the verdict is about the shortest plan CLMASP follows, whichever the planner's tie-break picks.

    ## Action Space
    `Text(200)`: a command equal to its atom, e.g. "grasp(red_cube_1,focus)" (the grip is one of
    precision, focus, standard, balance, power), or its display form read by envs/tabletop/templates.yaml.
    Anything else changes nothing and is answered "Nothing happens.".

    ## Observation Space
    `Text(8192)`: sentences that envs/tabletop/templates.yaml parses back into `info["facts"]`; the
    first ends "Your task is to: <instruction>".

    ## Rewards
    1.0 on the step every goal atom holds, else 0.0.

    ## Episode End
    Terminated when the goal holds; truncated after `max_steps` steps.

    ## Information
    `facts`, `statics`, `goal`, `instruction`, `success`, `action_atom`, `reference_plan` and
    `reference_plan_atoms` (the same commands), `perturbations`, `seed`, and `task` (the task kind);
    `goal_changes` (the goal atoms that did not hold when the task was set: GC is scored on them),
    `action_facts` (the facts right after the action, before any event of the step), `observations`
    (the step's observation texts in order: the action's own, then an event's own, which the returned
    observation joins; a new task ends the last), `caption`
    (the step's failure reason, event sentences and new task, for pictures).
    For scoring and tools only.

    ## Arguments
    `setting`, `task`, `max_steps` (40), `render_mode` ("rgb_array"), `width` and `height` of a frame.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 2}

    def __init__(
        self,
        setting: str = "static",
        task: str | None = None,
        max_steps: int = 40,
        render_mode: str | None = None,
        width: int = 640,
        height: int = 480,
    ):
        check_setting(setting)
        if task is not None and task not in TASKS:
            raise EnvError(f"tabletop: unknown task {task!r}: choose one of {', '.join(TASKS)}")
        if render_mode not in (None, "rgb_array"):
            raise EnvError(f"tabletop: unknown render mode {render_mode!r}: use rgb_array")
        self.setting, self.task, self.max_steps = setting, task, max_steps
        self.render_mode, self.width, self.height = render_mode, width, height
        self.observation_space = gym.spaces.Text(max_length=MAX_TEXT, min_length=0, charset=CHARSET)
        self.action_space = gym.spaces.Text(max_length=200, min_length=1, charset=CHARSET)
        self.catalog = load_catalog()
        self.templates = load_templates("tabletop")
        self.sim: Sim | None = None
        self._seed: int | None = None

    @property
    def live_sim(self) -> Sim:
        if self.sim is None:
            raise EnvError("the tabletop is not running: call reset() before step()")
        return self.sim

    # ------------------------------------------------------------ gymnasium API

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        if seed is not None:
            self._seed = seed
        if self.sim is None:
            self.sim = Sim(self.catalog)
        task = (options or {}).get("task") or self.task or str(self.np_random.choice(TASKS))
        self.scenario = make_scenario(self.catalog, task, self.setting, self.np_random)
        self.sim.build(self.scenario.placements)
        self.names = self.scenario.names
        self.statics = self.catalog.statics(self.names)
        self.goal = list(self.scenario.goal)
        self.instruction = self._instruction(task, self.scenario.slots)
        self.steps = 0
        self.perturbations: list[dict] = []
        self.facts = self.sim.facts()
        self.pegs = self._pegs()
        self._schedule()
        self._maybe_shift()
        self.action_facts = set(self.facts)
        self.goal_changes = [g for g in self.goal if g not in self.facts] or list(self.goal)
        self.caption: dict = {"reason": "", "events": [], "new_task": None}
        self.plan = reference_plan(self.catalog, self.facts, self.goal, self.pegs)
        obs = text.first_observation(self.catalog, self.names, self.facts, self.statics)
        self.observations = [f"{obs} Your task is to: {self.instruction}"]
        return self.observations[0], self._info(True, None)

    def step(self, action):
        self.steps += 1
        atom, sentences, ok = self._act(str(action))
        self.caption = {"reason": " ".join(sentences[1:]), "events": [], "new_task": None}
        before, self.facts = self.facts, self.live_sim.facts()
        sentences += text.changes(before, self.facts)
        self.action_facts = set(self.facts)
        self.observations = [" ".join(sentences)]
        events = self._perturb(atom)
        if events:  # after the action, on what it did not touch: an observation of its own
            before, self.facts = self.facts, self.live_sim.facts()
            self.observations.append(" ".join(events + text.changes(before, self.facts)))
            self.caption["events"] = events
        announced = self._maybe_change_goal()
        self.caption["new_task"] = self.instruction if announced else None
        if announced:
            self.observations[-1] = " ".join([self.observations[-1], *announced])
        shift = self._maybe_shift()  # after a goal change, so that it bites the plan for the goal now
        if shift:
            self.caption["events"].append(f"(unannounced) {SHIFT_WORDS[shift['shift']]}")
        reached = all(g in self.facts for g in self.goal)
        truncated = not reached and self.steps >= self.max_steps
        return " ".join(self.observations), float(reached), reached, truncated, self._info(ok, atom)

    def render(self):
        if self.render_mode != "rgb_array" or self.sim is None:
            return None
        return self.sim.render(self.width, self.height)

    def close(self):
        if self.sim is not None:
            self.sim.close()
            self.sim = None

    # ------------------------------------------------------------ actions

    def _act(self, command: str) -> tuple[str | None, list[str], bool]:
        term = _command_atom(command.strip()) or _command_atom(self.templates.parse_action(command.strip()))
        run = self._skill(term) if term is not None else None
        if run is None:
            return None, [text.NOTHING], False
        result: Outcome = run()
        args = [str(a) for a in term.args]
        if term.name == "place" and result.ok:
            result = self._check_place(*args)
        return str(term), text.outcome(term.name, args, result.ok, result.reason), result.ok

    def _skill(self, term):
        """A callable that runs the skill, or None when the command names nothing that exists."""
        args = [str(a) for a in term.args]
        movable = [n for n in self.names if self.catalog.spec(n).movable]
        places = ["table", *self.names]
        if term.name == "grasp" and len(args) == 2 and args[0] in movable and args[1] in self.catalog.grips:
            return lambda: self.live_sim.grasp(args[0], self.catalog.grips[args[1]])
        if term.name == "move_to" and len(args) == 1 and args[0] in self.names:
            return lambda: self.live_sim.move_to(args[0])
        if (
            term.name == "place"
            and len(args) == 2
            and args[0] in movable
            and args[1] in places
            and args[0] != args[1]
        ):
            return lambda: self._place(*args)
        if (
            term.name == "rotate"
            and len(args) == 2
            and args[0] in DIRECTIONS
            and isinstance(term.args[1], int)
            and 0 < term.args[1] <= 360
        ):
            return lambda: self.live_sim.rotate(DIRECTIONS[args[0]] * term.args[1])
        if term.name == "open_gripper" and not args:
            return self._open_gripper
        if term.name == "back_to_default_pose" and not args:
            return self.live_sim.back_to_default_pose
        return None

    def _place(self, obj: str, target: str) -> Outcome:
        if self.live_sim.holding() != obj:
            return Outcome(False, "not_held")
        refused = self._game_rule(obj, target)
        if refused:
            return Outcome(False, refused)
        return self.live_sim.place(obj, target, self._spot(obj, target))

    def _open_gripper(self) -> Outcome:
        held = self.live_sim.holding()
        if held and self.catalog.spec(held).piece:  # a dropped piece lands off the pegs
            return Outcome(False, "drops_piece")
        return self.live_sim.open_gripper()

    def _game_rule(self, obj: str, target: str) -> str:
        """The rules of the Tower of Hanoi, which the instruction states: a piece goes only onto a peg
        or a larger piece. The referee refuses other moves before the arm moves."""
        piece = self.catalog.spec(obj)
        if not piece.piece:
            return ""
        onto = self.catalog.spec(target) if target != "table" else None
        if onto is None or not (onto.kind == "peg" or onto.piece):
            return "off_peg"
        if onto.piece and onto.width < piece.width:
            return "larger_on_smaller"
        return ""

    def _check_place(self, obj: str, target: str) -> Outcome:
        facts = self.live_sim.facts()
        if f"on({obj},{target})" in facts or f"in({obj},{target})" in facts:
            return Outcome(True)
        return Outcome(False, "misplaced")

    def _spot(self, obj: str, target: str) -> tuple[float, float]:
        spec = self.catalog.spec(target) if target != "table" else None
        if spec is None:
            here = self.live_sim.ee()
            return self._free_spot(obj, (here[0], here[1]))
        centre = self.live_sim.position(target)
        if not spec.receptacle:
            return float(centre[0]), float(centre[1])
        # a spot in each corner that keeps the whole object clear of the walls
        inside = min(spec.size[:2]) / 2 - WALL - SPOT_MARGIN
        reach = min(min(spec.size[:2]) / 4, inside - self.catalog.spec(obj).footprint)
        slots = [(centre[0] + dx * reach, centre[1] + dy * reach) for dx in (-1, 1) for dy in (-1, 1)]
        slots = slots if reach > 0 else [(float(centre[0]), float(centre[1]))]
        others = [self.live_sim.position(n) for n in self.names if n != obj and self.catalog.spec(n).movable]
        return max(
            slots, key=lambda s: min((math.hypot(s[0] - o[0], s[1] - o[1]) for o in others), default=1.0)
        )

    def _free_spot(self, obj: str, near: tuple[float, float], rng=None) -> tuple[float, float]:
        area = self.catalog.layout["area"]
        (x0, x1), (y0, y1) = area["x"], area["y"]
        xs, ys = np.linspace(x0, x1, 9), np.linspace(y0, y1, 13)
        spots = [(float(x), float(y)) for x in xs for y in ys if self._free(obj, x, y)]
        if not spots:
            return near
        if rng is not None:
            return spots[int(rng.integers(len(spots)))]
        return min(spots, key=lambda s: (math.hypot(s[0] - near[0], s[1] - near[1]), s))

    def _free(self, obj: str, x: float, y: float) -> bool:
        others = [Placement(n, *self.live_sim.position(n)[:2]) for n in self.names]
        return free_at(self.catalog, obj, x, y, others)

    # ------------------------------------------------------------ dynamics of the settings

    def _schedule(self) -> None:
        self.events: dict[int, str] = {}
        self.goal_change_step = None
        self.shift_step: int | None = None
        self.shift_attempts = 0
        self.bitten = False
        if self.setting == "static":
            return
        for step in sorted(self.np_random.choice(np.arange(1, 9), size=2, replace=False)):
            self.events[int(step)] = "moved" if self.np_random.random() < 0.5 else "nudged"
        if self.setting == "high":
            self.goal_change_step = int(self.np_random.integers(2, 5))
            # no later than the expert's last grasp, which a change of dynamics can still break: a
            # pick-and-place's only grasp is its first step
            plan = reference_plan(self.catalog, self.facts, self.goal, self.pegs)
            grasps = [i for i, command in enumerate(plan) if command.startswith("grasp(")]
            self.shift_step = min([int(self.np_random.integers(0, 3)), *grasps[-1:]])

    def _perturb(self, atom: str | None) -> list[str]:
        """Someone moves or nudges an object that stands alone on the table, never one the action
        named or the one in the hand."""
        kind = self.events.get(self.steps)
        if kind is None:
            return []
        named = {str(a) for a in parse_atom(atom).args} if atom else set()
        held = self.live_sim.holding()
        candidates = [
            n
            for n in self.names
            if self.catalog.spec(n).movable
            and n != held
            and n not in named
            and f"clear({n})" in self.facts
            and f"on({n},table)" in self.facts
            and self.catalog.spec(n).kind not in ("box",)
        ]
        if not candidates:
            return []
        name = candidates[int(self.np_random.integers(len(candidates)))]
        pos = self.live_sim.position(name)
        yaw = float(self.np_random.uniform(-0.3, 0.3))
        if kind == "moved":
            x, y = self._free_spot(name, (pos[0], pos[1]), rng=self.np_random)
        else:
            angle = float(self.np_random.uniform(0, 2 * math.pi))
            x, y = pos[0] + 0.03 * math.cos(angle), pos[1] + 0.03 * math.sin(angle)
            if not self._free(name, x, y):
                x, y = pos[0], pos[1]
        self.live_sim.displace(name, float(x), float(y), yaw)
        self.perturbations.append(
            {
                "kind": kind,
                "step": self.steps,
                "detail": {"object": name, "to": [round(float(x), 3), round(float(y), 3)]},
            }
        )
        return [text.EVENTS[kind].format(text.say(name))]

    def _maybe_shift(self) -> dict | None:
        """From `shift_step` on, the high setting changes the world's dynamics once, as the paper's
        RLBench variant does: a weaker gripper or grip, a heavier or a slippery object. A change is kept
        only if it breaks the plan the static expert rules give from here and the plan they give after
        that failure too (it bites: a fixed-rule agent that replans keeps failing), while some grip still
        does the task; each kind grows in steps, mildest first. One that bites nothing waits."""
        if self.shift_step is None or self.steps < self.shift_step or self.live_sim.holding():
            return None
        plan = self._fixed_plan()
        grasped = [parse_atom(c) for c in plan if c.startswith("grasp(")]
        objects = sorted({str(g.args[0]) for g in grasped})
        grips = sorted({str(g.args[1]) for g in grasped})
        options = [(k, o) for o in objects for k in ("heavier", "slippery")]
        options += [("weaker_grip", g) for g in grips] + [("weaker_gripper", "")] * bool(grasped)
        probes = SHIFT_PROBES
        for index in self.np_random.permutation(len(options)):
            kind, target = options[int(index)]
            ladder = SHIFTS[kind]
            for rung, factor in enumerate(ladder):
                if probes == 0:
                    break
                probes -= 1
                undo = self._shift(kind, target, factor)
                verdict = self._try_out(plan, kind, target)
                undo()
                if verdict == "bites":
                    return self._shifted(kind, target, self._firm(plan, kind, target, ladder[rung:]))
                if verdict == "unreachable":  # a stronger change would not leave a way either
                    break
        self.shift_attempts += 1
        self.shift_step = self.steps + SHIFT_WAIT if self.shift_attempts < SHIFT_ATTEMPTS else None
        return None

    def _firm(self, plan: list[str], kind: str, target: str, ladder) -> float:
        """The first factor that bites, or the next one when that bites too: an outcome at the edge of
        a grip's strength may go either way on the next try."""
        if len(ladder) > 1:
            undo = self._shift(kind, target, ladder[1])
            verdict = self._try_out(plan, kind, target)
            undo()
            if verdict == "bites":
                ladder = ladder[1:]
        self._shift(kind, target, ladder[0])
        return ladder[0]

    def _shifted(self, kind: str, target: str, factor: float) -> dict:
        detail = {"shift": kind, "factor": factor}
        detail |= {"grip": target} if kind == "weaker_grip" else {"object": target} if target else {}
        self.perturbations.append({"kind": "precondition_shift", "step": self.steps, "detail": detail})
        self.shift_step, self.bitten = None, True
        return detail

    def _shift(self, kind: str, target: str, factor: float):
        """Apply a change of dynamics; returns what undoes it."""
        sim = self.live_sim
        if kind == "weaker_gripper":
            sim.grip_scale = factor
            return lambda: setattr(sim, "grip_scale", 1.0)
        if kind == "weaker_grip":
            sim.grip_scales[target] = factor
            return lambda: sim.grip_scales.pop(target, None)
        mass, friction = sim.dynamics(target)
        if kind == "heavier":
            sim.set_dynamics(target, mass=mass * factor)
        else:
            sim.set_dynamics(target, friction=friction * factor)
        return lambda: sim.set_dynamics(target, mass=mass, friction=friction)

    def _fixed_plan(self, facts: set[str] | None = None) -> list[str]:
        """The plan CLMASP gets from here (or from `facts`): its rules (the static expert rules,
        rules/tabletop.lp) and its planner call (agent.Agent._plan under AgentConfig's defaults), so
        that a change the env keeps breaks the plan CLMASP follows, whichever shortest plan that is;
        the reference plan when they find none."""
        from nesyc_cli.agent.agent import AgentConfig
        from nesyc_cli.planning import planner

        config, facts = AgentConfig(), self.facts if facts is None else facts
        found = planner.plan(
            _expert_program(),
            sorted(facts),
            sorted(self.statics),
            self.goal,
            config.max_horizon,
            config.plan_timeout,
            mode=config.plan_mode,
            isolate=True,
            cpu_clock=True,
        )
        if found.found and found.actions:
            return list(found.actions)
        return reference_plan(self.catalog, facts, self.goal, self.pegs)

    def _try_out(self, plan: list[str], kind: str, target: str) -> str:
        """Run `plan` in the simulation under a change, then put everything back. "bites" when a grasp
        the change touches is locked: it fails, and the plan the expert rules give from the state its
        failure leaves fails there again (its grasp of that object, with whatever grip they now choose:
        the same one, retried, or another), so a fixed-rule agent keeps failing there; and the task is
        still done with some grip. "unreachable" when no grip gets past a failing grasp; "harmless" when
        none is locked or the first grasp the change touches works (the rest is not tried). A failing
        grasp goes on with the first grip that works, weakest first."""
        sim, watcher = self.live_sim, self.live_sim.watcher
        saved, sim.watcher = sim.save(), None
        try:
            bitten, passed, i = False, False, 0  # passed: a grasp the change touches failed, not locked
            while i < len(plan):
                unit = plan[i : i + 2] if plan[i].startswith("grasp(") else plan[i : i + 1]
                touched = _touches(unit[0], kind, target)
                works = all(self._act(command)[2] for command in unit)
                if not works and unit[0].startswith("grasp("):
                    after = sim.save()
                    locked, after = self._fails_again(unit, after) if touched else (False, after)
                    bitten, passed = bitten or locked, passed or (touched and not locked)
                    grip, after = self._first_grip(unit, after, set(self.catalog.grips))
                    sim.client.removeState(after[0])
                    works = grip is not None
                elif touched and works and not (bitten or passed):
                    return "harmless"
                if not works:
                    return "unreachable" if bitten else "harmless"
                i += len(unit)
            facts = sim.facts()
            return "bites" if bitten and all(g in facts for g in self.goal) else "harmless"
        finally:
            sim.restore(saved)
            sim.watcher = watcher

    def _fails_again(self, unit: list[str], state: tuple) -> tuple[bool, tuple]:
        """Whether the expert rules' plan from the saved `state` (a grasp of `unit`'s object just
        failed) grasps that object again, first, and fails; and `state` saved again."""
        obj = str(parse_atom(unit[0]).args[0])
        replan = self._fixed_plan(self.live_sim.facts())
        again = next((parse_atom(c) for c in replan if c.startswith("grasp(")), None)
        if again is None or str(again.args[0]) != obj:
            return False, state
        grip, state = self._first_grip(unit, state, {str(again.args[1])})
        return grip is None, state

    def _first_grip(self, unit: list[str], state: tuple, grips: set[str]) -> tuple[str | None, tuple]:
        """The first of `grips` (weakest first) with which the grasp and what follows it work from the
        saved `state`, the simulation left where it left it; and `state` saved again (a restore spends it)."""
        obj = str(parse_atom(unit[0]).args[0])
        sim = self.live_sim
        for grip in sorted(grips, key=lambda g: self.catalog.grips[g].force):
            sim.restore(state)
            state = sim.save()
            if all(self._act(command)[2] for command in [f"grasp({obj},{grip})", *unit[1:]]):
                return grip, state
        return None, state

    def _maybe_change_goal(self) -> list[str]:
        if self.goal_change_step != self.steps:
            return []
        in_goal = {str(parse_atom(g).args[0]) for g in self.goal}
        options = [
            n
            for n in self.names
            if self.catalog.spec(n).movable
            and self.catalog.spec(n).grip
            and n not in in_goal
            and not self.catalog.spec(n).kind == "disc"
        ]
        receptacles = [n for n in self.names if self.catalog.spec(n).receptacle]
        if not options or not receptacles:
            return []
        obj = options[int(self.np_random.integers(len(options)))]
        receptacle = receptacles[int(self.np_random.integers(len(receptacles)))]
        self.goal = [f"in({obj},{receptacle})"]
        self.goal_changes = [g for g in self.goal if g not in self.facts] or list(self.goal)
        self.instruction = self._instruction("pick_place", {"o": obj, "r": receptacle})
        self.pegs = None
        self.plan = reference_plan(self.catalog, self.facts, self.goal)
        self.perturbations.append({"kind": "goal_change", "step": self.steps, "detail": {"goal": self.goal}})
        return [f"Your new task is to: {self.instruction}"]

    # ------------------------------------------------------------ text and info

    def _instruction(self, task: str, slots: dict) -> str:
        shapes = {
            "pick_place": ["in({o},{r})"],
            "clean_up": ["in({cups},{r})"],
            "stack": ["on({a},{b})", "on({b},{c})"],
            "hanoi": hanoi_goal(["{a}", "{b}", "{c}"], "{p}"),
        }
        fitting = [t for t in self.templates.instructions if sorted(t.goal) == sorted(shapes[task])]
        template = fitting[int(self.np_random.integers(len(fitting)))]
        values = {k: (text.listing(v) if isinstance(v, list) else text.say(v)) for k, v in slots.items()}
        sentence = template.pattern.format(**{k: values.get(k, "") for k in template.slots})
        return sentence[0].upper() + sentence[1:]

    def _pegs(self) -> tuple | None:
        if self.scenario.task != "hanoi":
            return None
        return "peg_1", self.scenario.slots["p"], self.scenario.slots["aux"]

    def _info(self, ok: bool, atom: str | None) -> dict:
        return {
            "facts": sorted(self.facts),
            "statics": sorted(self.statics),
            "goal": list(self.goal),
            "goal_changes": list(self.goal_changes),
            "action_facts": sorted(self.action_facts),
            "caption": dict(self.caption),
            "observations": list(self.observations),
            "instruction": self.instruction,
            "success": ok,
            "action_atom": atom,
            "reference_plan": list(self.plan),
            "reference_plan_atoms": list(self.plan),
            "perturbations": [dict(p) for p in self.perturbations],
            "seed": self._seed,
            "bitten": self.bitten,
            "task": self.scenario.task,
        }


@functools.cache
def _expert_program():
    from nesyc_cli import asp
    from nesyc_cli.envs.ground_truth import expert_rules

    return asp.load_rules(expert_rules("tabletop"), "rules/tabletop.lp")


def _touches(command: str, kind: str, target: str) -> bool:
    """Whether a change of dynamics acts on this command: a grasp, by its grip or its object."""
    if not command.startswith("grasp("):
        return False
    obj, grip = (str(a) for a in parse_atom(command).args)
    return kind == "weaker_gripper" or target == (grip if kind == "weaker_grip" else obj)


def _command_atom(command: str | None):
    """The atom a command names: the command itself, or its display form read back by the templates."""
    if not command:
        return None
    try:
        return parse_atom(command)
    except TermSyntaxError:
        return None
