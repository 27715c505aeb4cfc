"""Text environments on the PDDL engine: household, virtualhome, crafting, and any user PDDL domain.

Each is a Gymnasium env whose observation and action are strings. The world is data under
`envs/<name>/` (domain.pddl, env.yaml, templates.yaml); the same templates write the observations
and parse them, so the facts a parser rebuilds from the text equal `info["facts"]`.

    >>> from nesyc_cli.envs import make_env
    >>> env = make_env("household", "low", seed=3)
    >>> obs, info = env.reset()
    >>> obs, reward, terminated, truncated, info = env.step(info["reference_plan"][0])
"""

from __future__ import annotations

import string
from collections.abc import Sequence
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path

import gymnasium as gym
import yaml
from gymnasium import spaces

from nesyc_cli.data import data_path
from nesyc_cli.envs import check_setting, reference_planner, templates_path
from nesyc_cli.envs import generators as gen
from nesyc_cli.envs.observations import Renderer
from nesyc_cli.envs.pddl_engine import (
    Domain,
    GroundAction,
    Problem,
    Task,
    load_domain,
    load_problem,
    split_atom,
)
from nesyc_cli.envs.visibility import Sensor
from nesyc_cli.errors import EnvError
from nesyc_cli.paraphrases import load_bank
from nesyc_cli.templates import TemplateSet, fill_slots
from nesyc_cli.vocabulary import Observability, choose

CHARSET = string.ascii_letters + string.digits + " .,;:!?'\"()[]{}<>-_/=+*&%$#@|~^`\\\n\t"
MAX_OBSERVATION = 1 << 16
MAX_COMMAND = 512
PLAN_EXPANSIONS = 3000
RELAXATIONS_KEPT = 8  # planning heuristics kept: the true and the fixed-rule tasks, and shift trials
TASK_DRAWS = 50  # random tasks drawn before a generator is called unable to make a solvable one
GOAL_CHANGE_DRAWS = 8  # new tasks drawn, under shifts in force, for one whose fixed-rule plan they break


@dataclass
class World:
    """Everything fixed about an environment: domain, templates, generator configuration."""

    name: str
    config: dict
    domain: Domain
    templates: TemplateSet
    renderer: Renderer
    render: dict
    agent_actions: list[str]
    problem: Problem | None = None
    commands: dict[str, str] = field(default_factory=dict)

    def command(self, atom: str) -> str:
        text = self.commands.get(atom)
        if text is None:
            text = self.commands[atom] = self.templates.render_action(atom) or atom
        return text

    def types_of(self, constant_type: str) -> set[str]:
        return set(self.domain.ancestors(constant_type))


def _yaml(path: Path) -> dict:
    try:
        return yaml.safe_load(path.read_text(encoding="utf-8")) or {}
    except FileNotFoundError:
        raise EnvError(f"{path}: missing environment file") from None


@lru_cache(maxsize=8)
def load_world(name: str) -> World:
    root = data_path("envs", name)
    config = _yaml(root / "env.yaml")
    domain = load_domain(root / config.get("domain", "domain.pddl"))
    path = templates_path(name)
    raw = _yaml(path)
    templates = TemplateSet(raw, str(path))
    exogenous = set(config.get("exogenous", []))
    agent = sorted(n for n in domain.schemas if n not in exogenous)
    render = raw.get("render") or {}
    return World(name, config, domain, templates, Renderer(templates, render), render, agent)


@dataclass
class Scenario:
    """What one episode is about: the grounded task (under the true rules of the moment), its goal and
    instruction, and the perturbations drawn for it (rule shift steps, a goal change step)."""

    task: Task
    goal: list[str]
    instruction: str
    task_type: str
    scene: gen.Scene | None = None
    shifts: list[str] = field(default_factory=list)  # the rule shifts in force, in order
    shift_steps: list[int] = field(default_factory=list)  # steps at which the next shifts are due
    fixed_task: Task | None = None  # the task under the unshifted rules, which a fixed-rule planner keeps
    bitten: bool = False  # some shift made the fixed-rule plan from its step invalid under the true rules
    goal_change_step: int | None = None
    # fluents the task's slots were drawn by ("the log": islog) that its plan under the unshifted rules
    # leaves true: a shift or a new goal is accepted only if the true rules reach the goal keeping them
    kept: list[str] = field(default_factory=list)


class TextEnv(gym.Env):
    """A text world on the PDDL engine; subclasses name the world (`envs/<env_name>/`).

    ## Description
    Each reset draws a scene and a task from the world's generator (env.yaml) for the seed and
    plans a reference solution; the episode runs until the goal holds or `max_steps` pass.
    Settings: `static`; `low` adds exogenous events on what the plan needs (env.yaml `exogenous`
    actions) and, in some episodes, one rule shift; `high` adds goal changes announced as "Your new
    task is to: ..." and 1-3 hidden rule shifts per episode (env.yaml `shifts`), at reset or
    mid-episode, each accepted only where it breaks the plan the unshifted rules would follow.

    ## Action Space
    `Text(512)`: a command in the world's words, e.g. "take mug 1 from countertop 1"; the action
    templates turn it into an atom. A command that matches no template, or whose action is not
    admissible now, changes nothing and is answered "Nothing happens.".

    ## Observation Space
    `Text(65536)`: sentences written by the observation templates. The first observation
    describes the scene and ends "Your task is to: <instruction>"; later ones say the action's
    outcome, any event and what changed. The same templates parse every sentence back into
    exactly the facts in `info["facts"]`. Under partial observability they say only what is in view
    (the rooms and receptacles; the things at the receptacle the agent is at, if it is open, and those
    it holds) and parse back into `view`; events out of sight go unreported.

    ## Rewards
    1.0 on the step the goal holds, else 0.0.

    ## Episode End
    Terminated when every goal atom holds; truncated after `max_steps` steps.

    ## Information
    `info` holds, for scoring and tools only (an agent must not read it): `facts` and `statics`
    (true atoms), `goal`, `instruction`, `success` (whether the action was admissible),
    `action_atom`, `reference_plan` (commands) and `reference_plan_atoms` from the current state,
    `perturbations` (each {"kind": exogenous | goal_change | precondition_shift, "step", "detail"}),
    `goal_conditions_met`, `goal_conditions_total`, `seed`, `setting`, `task_type` and `step`.

    ## Arguments
    `setting` (static, low, high), `seed` (used by the first reset that gives none), `max_steps`
    (default from env.yaml), `render_mode` ("ansi": the last observation), `replan` (keep the
    reference plan current after failures and events), `shifts` (the env.yaml rule shifts to draw
    from; default all), `observability` ("full", or "partial": observations state only what is in
    view, see `envs/visibility.py`; instructions then name things in full, "the mug 1").
    """

    metadata = {"render_modes": ["ansi"], "render_fps": 4}
    env_name = ""

    def __init__(
        self,
        setting: str = "static",
        seed: int | None = None,
        max_steps: int | None = None,
        render_mode: str | None = None,
        replan: bool = True,
        shifts: Sequence[str] | None = None,
        observability: str = Observability.FULL,
    ):
        check_setting(setting)
        self.world = self._load_world()
        self.observability = choose(Observability, observability, "observability", EnvError)
        self.sensor = None
        if self.observability == Observability.PARTIAL:
            self.sensor = Sensor.from_config(
                self.world.config.get("observability"), f"{self.env_name} env.yaml"
            )
        self.setting = setting
        self.settings = (self.world.config.get("settings") or {}).get(setting) or {}
        self.max_steps = max_steps or int(self.world.config.get("max_steps", 50))
        self.render_mode = render_mode
        self.replan = replan
        self.shift_names = self._shift_names(shifts)
        self._init_seed, self._seed_used = seed, False
        self.observation_space = spaces.Text(MAX_OBSERVATION, min_length=0, charset=CHARSET)
        self.action_space = spaces.Text(MAX_COMMAND, min_length=0, charset=CHARSET)
        self._scenario: Scenario | None = None
        self._observation = ""

    def _load_world(self) -> World:
        return load_world(self.env_name)

    def _shift_names(self, chosen: Sequence[str] | None) -> list[str]:
        known = sorted(self.world.config.get("shifts") or {})
        unknown = sorted(set(chosen or ()) - set(known))
        if unknown:
            raise EnvError(
                f"{self.env_name} has no rule shift {', '.join(unknown)}: choose from {', '.join(known) or 'none'}"
            )
        return sorted(chosen) if chosen is not None else known

    # ---------------------------------------------------------------- episodes

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        if seed is None and not self._seed_used:
            seed = self._init_seed
        self._seed_used = True
        super().reset(seed=seed)
        self._seed = seed
        self._scenario = self._new_scenario()
        self.initial_goal = list(self.scenario.goal)
        task = self.scenario.task
        self._state = task.init
        self._statics = sorted(task.statics)
        self._static_set = set(task.statics)
        self._facts = set(task.facts(self._state))
        self._steps = 0
        self._shift_due()
        self._plan = self._make_plan()
        render = self.world.render
        if self.sensor is None:
            body = self.world.renderer.describe_changes(set(), set(), self._facts, self._static_set)
        else:
            self._view: set[str] = set()
            self._view_statics: set[str] = set()
            self._places: set[str] = set()
            self._handled = ()
            self._hideable = self.sensor.things(self._facts)
            body = self._in_sight([], set(), set())
        sentences = ([render["intro"]] if render.get("intro") else []) + body
        sentences.append(
            render.get("task", "Your task is to: {instruction}").format(instruction=self.scenario.instruction)
        )
        self._observation = " ".join(sentences)
        return self._observation, self._info(True, None)

    def _new_scenario(self) -> Scenario:
        for _ in range(TASK_DRAWS):
            scenario = self._try_scenario()
            if scenario is not None:
                return scenario
        raise EnvError(f"{self.env_name}: could not generate a solvable task")

    def _try_scenario(self) -> Scenario | None:
        world, rng = self.world, self.np_random
        config = world.config
        scene = gen.GENERATORS[config["generator"]](config, rng)
        task = self._ground(world.domain, gen.problem_of(scene, [], f"{self.env_name}_{self._seed}"))
        known = set(task.facts(task.init)) | task.statics
        spec = gen.sample_task(config, scene, lambda c: world.types_of(scene.objects[c]), rng, known)
        if spec is None:
            return None
        goal = sorted(spec.goal)
        steps = self._search(task, task.init, goal)
        if steps is None:
            return None
        scenario = Scenario(task, goal, self._instruction(spec, scene), spec.task_type, scene)
        scenario.kept = self._kept(task, task.init, spec, steps)
        self._perturbations: list[dict] = []
        scenario.shift_steps = self._shift_schedule(len(steps))
        if scenario.shift_steps:
            scenario.fixed_task = task
        if self.setting == "high" and rng.random() < self.settings.get("goal_change_probability", 0.0):
            scenario.goal_change_step = int(rng.integers(2, max(3, len(steps))))
        return scenario

    def _shift_schedule(self, plan_length: int) -> list[int]:
        """The steps at which rule shifts are due: env.yaml settings `shifts` ([min, max] per episode)
        with `shift_probability`, at steps before the last action of the reference plan."""
        specs = self.shift_names
        rng = self.np_random
        if not specs or "shifts" not in self.settings:
            return []
        if rng.random() >= self.settings.get("shift_probability", 1.0):
            return []
        wanted = min(gen.count(rng, self.settings["shifts"]), len(specs))
        return sorted(int(k) for k in rng.integers(0, max(1, plan_length - 1), wanted))

    def _ground(self, domain: Domain, problem: Problem) -> Task:
        return Task(domain, problem, self.world.agent_actions, self.world.config.get("type_statics"))

    def _instruction(self, spec: gen.TaskSpec, scene: gen.Scene) -> str:
        """static says the instruction templates; low and high the held-out paraphrases, unseen by parsers."""
        bank = load_bank(self.env_name) if self.setting != "static" else None
        held_out = bank.part(spec.task_type, "held_out") if bank else []
        # out of sight, "the mug" could be any mug: partial observability names each thing in full
        objects = sorted(scene.objects) if self.sensor is None else []
        if held_out:
            return gen.phrasing_text(gen.choice(self.np_random, held_out), spec, objects)
        patterns = self.world.config["tasks"][spec.task_type]["goal"]
        return gen.instruction_text(self.world.templates, spec, patterns, objects, self.np_random)

    # ---------------------------------------------------------------- rule shifts

    def _shift_due(self) -> None:
        """Apply the next rule shift if it is due; one that finds nothing to bite waits for the next step."""
        scenario = self.scenario
        if not scenario.shift_steps or scenario.shift_steps[0] > self._steps:
            return
        task = scenario.task
        if task.goal_met(self._state, task.state_of(scenario.goal), frozenset()):
            scenario.shift_steps = []
            return
        if self._try_shift():
            scenario.shift_steps.pop(0)
        else:
            scenario.shift_steps[0] = self._steps + 1
        later = [max(k, self._steps + 1) for k in scenario.shift_steps[1:]]
        scenario.shift_steps[1:] = later

    def _try_shift(self) -> bool:
        """The first shift (in a seeded order) whose setup and rules break the plan the fixed rules would
        follow from here, and under which the goal stays reachable; it becomes the true rules now."""
        scenario, rng = self.scenario, self.np_random
        specs = self.world.config["shifts"]
        names = [n for n in self.shift_names if n not in scenario.shifts]
        task, fixed = scenario.task, scenario.fixed_task
        assert fixed is not None and scenario.scene is not None  # set with the schedule
        facts = set(task.facts(self._state))
        prefer = sorted({a for ga in self._make_plan() for a in ga.args})
        for name in [names[i] for i in rng.permutation(len(names))]:
            spec = specs[name]
            add, remove, chosen = gen.shift_setup(
                spec, scenario.scene, facts, task.statics, prefer, scenario.goal, rng
            )
            if not chosen and "setup" in spec and not spec["setup"].get("optional"):
                continue
            shifted = (facts - remove) | add
            true_task = self._ground(gen.shifted_domain(task.domain, spec), task.problem)
            state = true_task.state_of(shifted)
            if not self._bites(true_task, state, fixed.state_of(shifted)):
                continue
            if self._search(true_task, state, scenario.goal + scenario.kept) is None:
                continue
            scenario.task, self._state, self._facts = true_task, state, set(true_task.facts(state))
            self._plan = self._make_plan()
            scenario.shifts.append(name)
            scenario.bitten = True
            self._perturbations.append(self._shift_record(name, spec, chosen, add, remove))
            return True
        return False

    def _bites(
        self,
        true_task: Task,
        state: frozenset[int],
        fixed_state: frozenset[int],
        goal: list[str] | None = None,
    ) -> bool:
        """Whether the plan of the fixed rules from here to the goal (the scenario's, unless given) fails
        under the true rules (or they find none)."""
        fixed, goal = self.scenario.fixed_task, goal or self.scenario.goal
        assert fixed is not None
        steps = self._search(fixed, fixed_state, goal)
        if steps is None:
            return True
        mapped = [true_task.actions.get(ga.atom) for ga in steps]
        if any(ga is None for ga in mapped):
            return True
        return not reference_planner.valid(
            true_task, state, [ga for ga in mapped if ga is not None], true_task.state_of(goal), frozenset()
        )

    def _shift_record(
        self, name: str, spec: dict, chosen: list[str], add: set[str], remove: set[str]
    ) -> dict:
        detail = {
            "shift": name,
            "description": spec.get("description", ""),
            "preconditions": spec.get("preconditions") or {},
            "constants": chosen,
        }
        for key in ("remove_preconditions", "effects"):
            if spec.get(key):
                detail[key] = spec[key]
        detail["changed"] = {"add": sorted(add), "remove": sorted(remove)}
        return {"kind": "precondition_shift", "step": self._steps, "detail": detail}

    # ---------------------------------------------------------------- stepping

    def step(self, action):
        task, renderer = self.scenario.task, self.world.renderer
        self._steps += 1
        self._handled: tuple[str, ...] = ()
        atom = self.world.templates.parse_action(action if isinstance(action, str) else str(action))
        ga = task.actions.get(atom) if atom else None
        success = ga is not None and task.applicable(ga, self._state)
        before = self._facts
        partial = self.sensor is not None
        base, base_statics = (self._view, self._view_statics) if partial else (before, self._static_set)
        if success:
            self._state = task.apply(ga, self._state)
            self._facts = set(task.facts(self._state))
            self._handled = ga.args
            after, after_statics = self._sight() if partial else (self._facts, self._static_set)
            sentences, parsed = renderer.outcome(ga.name, self._params(ga), base, after_statics, after)
        else:
            sentences, parsed = [self.world.templates.failure[0]], set(base)
        events = self._exogenous(parsed)
        sentences += [] if partial else events  # partial: the agent sees only what the view shows
        announced = self._goal_change()
        self._shift_due()  # after a goal change, so that a shift bites the plan for the goal now
        if partial:
            sentences = self._in_sight(sentences, base, base_statics)
        else:
            parsed = self._parsed_after(sentences, before)
            sentences += renderer.describe_changes(parsed, self._static_set, self._facts, self._static_set)
        sentences += announced
        self._advance_plan(ga if success else None)
        self._observation = " ".join(sentences)
        task = self.scenario.task  # a rule shift during the step grounds the task anew
        met = task.goal_met(self._state, task.state_of(self.scenario.goal), frozenset())
        truncated = self._steps >= self.max_steps and not met
        return self._observation, 1.0 if met else 0.0, met, truncated, self._info(success, atom)

    # ---------------------------------------------------------------- partial observability

    def _sight(self) -> tuple[set[str], set[str]]:
        """What the agent would know now (fluents, statics), under partial observability."""
        assert self.sensor is not None
        self._hideable |= self.sensor.things(self._facts)
        return self.sensor.view(
            self._facts, self._static_set, self._view, self._view_statics, self._hideable, self._handled
        )

    def _in_sight(self, sentences: list[str], base: set[str], base_statics: set[str]) -> list[str]:
        """`sentences` without contents of places out of view, then the contents of the places that
        came into view and whatever else changed in sight; the agent's view becomes the new one."""
        sensor = self.sensor
        assert sensor is not None
        templates, renderer = self.world.templates, self.world.renderer
        target, target_statics = self._sight()
        places = sensor.places_in_view(self._facts)

        def out_of_view(closure: str) -> bool:
            pred, args = split_atom(closure)
            return pred in sensor.located and args[0] == "_" and args[1] not in places

        kept = [s for s in sentences if not any(map(out_of_view, templates.closures(s)))]
        stated = {split_atom(c)[1][-1] for c in templates.closures(" ".join(kept))}
        for place in sorted(places - self._places - stated):
            kept += renderer.contents(place, target, target_statics)
        parsed = templates.apply(" ".join(kept), base, base_statics)
        kept += renderer.describe_changes(parsed.state, parsed.statics, target, target_statics)
        self._view, self._view_statics, self._places = target, target_statics, places
        return kept

    def _params(self, ga: GroundAction) -> dict[str, str]:
        schema = self.scenario.task.domain.schemas[ga.name]
        return {v.lstrip("?"): a for (v, _), a in zip(schema.params, ga.args, strict=True)}

    def _parsed_after(self, sentences: list[str], before: set[str]) -> set[str]:
        return self.world.templates.apply(" ".join(sentences), before, self._static_set).state

    def _exogenous(self, parsed: set[str]) -> list[str]:
        chance = self.settings.get("event_probability", 0.0)
        if not chance or self.np_random.random() >= chance:
            return []
        task = self.scenario.task
        events = self._plan_events(task.applicable_events(self._state))
        if not events:
            return []
        kinds = sorted({ev.name for ev in events})
        chosen_kind = gen.choice(self.np_random, kinds)
        event = gen.choice(self.np_random, [ev for ev in events if ev.name == chosen_kind])
        self._state = task.apply(event, self._state)
        self._facts = set(task.facts(self._state))
        self._perturbations.append({"kind": "exogenous", "step": self._steps, "detail": event.atom})
        sentences, _ = self.world.renderer.outcome(
            event.name, self._params(event), parsed, self._static_set, self._facts
        )
        return sentences

    def _plan_events(self, events: list[GroundAction]) -> list[GroundAction]:
        """With settings `events_touch_plan`, the events on the things the plan needs (the goal's objects,
        the receptacles and devices it uses) when there are any; else all."""
        if not self.settings.get("events_touch_plan"):
            return events
        needed = {a for ga in self._plan for a in ga.args}
        needed |= {a for g in self.scenario.goal for a in split_atom(g)[1]}
        touching = [ev for ev in events if needed & set(ev.args)]
        return touching or events

    def _goal_change(self) -> list[str]:
        """A new task at the scheduled step. Under rule shifts already in force, only a task whose
        fixed-rule plan they break: a new goal they leave alone would undo the shift's bite."""
        scenario = self.scenario
        scene = scenario.scene
        if scenario.goal_change_step != self._steps or scene is None:
            return []
        task = scenario.task
        known = self._facts | self._static_set
        fixed = scenario.fixed_task or task
        fixed_state = fixed.state_of(self._facts)
        for _ in range(GOAL_CHANGE_DRAWS if scenario.shifts else 1):
            spec = gen.sample_task(
                self.world.config,
                scene,
                lambda c: self.world.types_of(scene.objects[c]),
                self.np_random,
                known,
                avoid=scenario.goal,
            )
            if spec is None:
                return []
            kept = self._kept(fixed, fixed_state, spec, self._search(fixed, fixed_state, spec.goal) or [])
            if self._search(task, self._state, spec.goal + kept) is None:
                return []
            if not scenario.shifts or self._bites(task, self._state, fixed_state, spec.goal + kept):
                break
        else:
            return []
        scenario.goal, scenario.task_type, scenario.kept = sorted(spec.goal), spec.task_type, kept
        scenario.instruction = self._instruction(spec, scene)
        self._plan = []
        self._perturbations.append(
            {
                "kind": "goal_change",
                "step": self._steps,
                "detail": {
                    "instruction": scenario.instruction,
                    "goal": scenario.goal,
                    "task_type": spec.task_type,
                },
            }
        )
        text = self.world.render.get("new_task", "Your new task is to: {instruction}")
        return [text.format(instruction=scenario.instruction)]

    def _kept(
        self, task: Task, state: frozenset[int], spec: gen.TaskSpec, steps: list[GroundAction]
    ) -> list[str]:
        """The fluents the task's slots were drawn by that these steps leave true. Under a shift that
        lets planks be crafted from a log on the ground but no log be picked up, "take the log" could
        otherwise be met by crafting the log into planks first, then taking what is no longer a log."""
        slots = self.world.config["tasks"][spec.task_type]["slots"]
        named = {fill_slots(w, spec.binding) for slot in slots.values() for w in slot.get("where", [])}
        for ga in steps:
            state = task.apply(ga, state)
        left = set(task.facts(state))
        return sorted(f for f in named if f in left and f not in task.statics)

    # ---------------------------------------------------------------- reference plans

    def _make_plan(self) -> list[GroundAction]:
        return self._search(self.scenario.task, self._state, self.scenario.goal) or []

    def _search(self, task: Task, state: frozenset[int], goal: list[str]) -> list[GroundAction] | None:
        relaxed = getattr(self, "_relaxations", {})
        if relaxed.get(id(task), (None,))[0] is not task:
            if len(relaxed) > RELAXATIONS_KEPT:
                relaxed.clear()
            relaxed[id(task)] = (task, reference_planner.Relaxation(task.action_list))
            self._relaxations = relaxed
        return reference_planner.plan(
            task, state, task.state_of(goal), relaxation=relaxed[id(task)][1], max_expansions=PLAN_EXPANSIONS
        )

    def _advance_plan(self, done: GroundAction | None) -> None:
        task = self.scenario.task
        if self._plan and done is self._plan[0]:
            self._plan = self._plan[1:]
        goal = task.state_of(self.scenario.goal)
        if task.goal_met(self._state, goal, frozenset()):
            self._plan = []
        elif not reference_planner.valid(task, self._state, self._plan, goal, frozenset()):
            self._plan = self._make_plan() if self.replan else []

    def reference_plan(self) -> list[str]:
        """The current reference plan as commands (replanned now if it no longer reaches the goal)."""
        task = self.scenario.task
        goal = task.state_of(self.scenario.goal)
        if not reference_planner.valid(task, self._state, self._plan, goal, frozenset()):
            self._plan = self._make_plan()
        return [self.world.command(ga.atom) for ga in self._plan]

    # ---------------------------------------------------------------- info

    def _info(self, success: bool, atom: str | None) -> dict:
        scenario = self.scenario
        goal = scenario.goal
        met = sum(g in self._facts for g in goal)
        return {
            "facts": sorted(self._facts),
            "statics": list(self._statics),
            "goal": list(goal),
            "instruction": scenario.instruction,
            "success": bool(success),
            "action_atom": atom,
            "reference_plan": [self.world.command(ga.atom) for ga in self._plan],
            "reference_plan_atoms": [ga.atom for ga in self._plan],
            "perturbations": [dict(p) for p in self._perturbations],
            "bitten": scenario.bitten,
            "goal_conditions_met": met,
            "goal_conditions_total": len(goal),
            "seed": self._seed,
            "setting": self.setting,
            "task_type": scenario.task_type,
            "step": self._steps,
        }

    def render(self):
        return self._observation

    # ---------------------------------------------------------------- for tools

    @property
    def scenario(self) -> Scenario:
        """What the current episode is about; there is none before the first reset."""
        if self._scenario is None:
            raise EnvError("no episode yet: call reset() first")
        return self._scenario

    @property
    def task(self) -> Task:
        return self.scenario.task

    @property
    def scene(self) -> gen.Scene | None:
        """The generated scene of this episode (None for a user PDDL problem)."""
        return self.scenario.scene

    @property
    def state(self) -> frozenset[int]:
        return self._state

    @property
    def view(self) -> tuple[set[str], set[str]]:
        """Partial observability: the fluents and statics the observations so far state (what parsing
        them rebuilds); full: the true facts."""
        if self.sensor is None:
            return set(self._facts), set(self._static_set)
        return set(self._view), set(self._view_statics)


class HouseholdEnv(TextEnv):
    env_name = "household"


class VirtualHomeEnv(TextEnv):
    env_name = "virtualhome"


class CraftingEnv(TextEnv):
    env_name = "crafting"


# ---------------------------------------------------------------- user PDDL


def generic_templates(domain: Domain, problem: Problem, agent_actions: list[str]) -> dict:
    """A templates.yaml-style dict for any domain: one sentence per atom, commands are action atoms."""
    fluents = domain.fluent_predicates()
    observations, describe, outcomes = [], [], {}

    def add(template: dict) -> None:
        observations.append(template)
        describe.append(template["pattern"])

    for type_name in sorted({t for t in domain.types if t != "object"}):
        add(
            {
                "pattern": f"Objects of type {type_name}: {{xs}}.",
                "lists": ["xs"],
                "static": [f"{type_name}({{xs}})"],
            }
        )
    for pred in sorted(domain.predicates):
        slots = [f"{{x{i + 1}}}" for i in range(len(domain.predicates[pred]))]
        atom = f"{pred}({','.join(slots)})" if slots else pred
        shown = f"{pred}({', '.join(slots)})" if slots else pred
        if pred in fluents:
            add({"pattern": f"{shown} is true.", "add": [atom]})
            add({"pattern": f"{shown} is false.", "remove": [atom]})
        else:
            add({"pattern": f"{shown} holds.", "static": [atom]})
    actions = []
    for name in agent_actions:
        params = [v.lstrip("?") for v, _ in domain.schemas[name].params]
        slots = [f"{{{p}}}" for p in params]
        atom = f"{name}({','.join(slots)})" if slots else name
        actions.append({"pattern": atom, "atom": atom})
        say = f"You do {name}({', '.join(slots)})." if slots else f"You do {name}."
        observations.insert(0, {"pattern": say})
        outcomes[name] = say
    goal = ", ".join(g.replace(",", ", ") for g in problem.goal)
    instructions = [{"pattern": f"Make these true: {goal}.", "goal": list(problem.goal)}]
    return {
        "observations": observations,
        "actions": actions,
        "instructions": instructions,
        "ignore": ["Your task is to: .*"],
        "render": {"articles": False, "describe": describe, "outcomes": outcomes},
    }


@lru_cache(maxsize=8)
def _pddl_world(domain_file: str, problem_file: str, modified: tuple) -> World:
    """`modified` (the files' mtimes) is only part of the cache key: an edited file loads anew."""
    del modified
    domain = load_domain(domain_file)
    problem = load_problem(problem_file, domain)
    agent = sorted(domain.schemas)
    raw = generic_templates(domain, problem, agent)
    templates = TemplateSet(raw, f"<templates of {domain_file}>")
    config = {"max_steps": 100, "settings": {}}
    return World(
        f"pddl:{domain_file}:{problem_file}",
        config,
        domain,
        templates,
        Renderer(templates, raw["render"]),
        raw["render"],
        agent,
        problem,
    )


def load_pddl_world(domain_file: str, problem_file: str) -> World:
    stamps = []
    for path in (domain_file, problem_file):
        p = Path(path)
        if not p.is_file():
            raise EnvError(f"{path}: no such PDDL file")
        stamps.append(p.stat().st_mtime_ns)
    return _pddl_world(str(Path(domain_file)), str(Path(problem_file)), tuple(stamps))


class PddlEnv(TextEnv):
    """Any PDDL domain and problem (`nesyc/Pddl-v0`, name pddl:DOMAIN.pddl:PROBLEM.pddl).

    ## Description
    The problem is fixed, so the seed changes nothing but is recorded; low and high settings have no
    exogenous events or shifts to draw from and behave like static.

    ## Action Space
    `Text(512)`: an action atom such as "stack(a,b)"; anything else changes nothing.

    ## Observation Space
    `Text(65536)`: one generic sentence per fact ("on(a, b) is true.", "Objects of type block: a
    and b."), per change ("on(a, b) is false.") and per action ("You do stack(a, b).").

    ## Information
    As for every text env (see `TextEnv`); `task_type` is always "goal" and `perturbations` empty.

    ## Arguments
    `domain_file`, `problem_file` (required), and those of `TextEnv`.
    """

    env_name = "pddl"

    def __init__(
        self,
        setting: str = "static",
        domain_file: str | None = None,
        problem_file: str | None = None,
        seed: int | None = None,
        max_steps: int | None = None,
        render_mode: str | None = None,
        replan: bool = True,
    ):
        if not domain_file or not problem_file:
            raise EnvError("the pddl env needs domain_file and problem_file")
        self._files = (domain_file, problem_file)
        super().__init__(setting, seed=seed, max_steps=max_steps, render_mode=render_mode, replan=replan)

    def _load_world(self) -> World:
        return load_pddl_world(*self._files)

    def _try_scenario(self) -> Scenario | None:
        world, problem = self.world, self.world.problem
        assert problem is not None  # load_pddl_world always sets it
        task = Task(world.domain, problem, world.agent_actions)
        self._perturbations: list[dict] = []
        instruction = world.templates.instructions[0].pattern
        return Scenario(task, sorted(problem.goal), instruction, "goal")
