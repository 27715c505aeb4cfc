"""Rule application (paper §3.3, Algorithm 2): the continual agent.

Each step: Φ_sem rebuilds the state from the observations and the goal from the instruction, Ψ_plan
plans with the current rules, Φ_exe executes the first action, Φ_err reads the affordance c_t and
stores the transition in working memory M. On c_t = 0 the agent re-enters rule reformulation over
T ∪ M (λ weighting) and replans; on c_t = 1 with a state it did not predict, it replans.

The agent sees observations and success only. `info["facts"]` and the goal in `info` are read after the
episode, to score it.
"""

from __future__ import annotations

import itertools
import re
import statistics
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

from nesyc_cli import asp
from nesyc_cli.agent.metrics import goal_conditions, step_match
from nesyc_cli.errors import EnvError, UsageError
from nesyc_cli.formats.records import Episode, Example, Step
from nesyc_cli.induction import InductionConfig, induce, render
from nesyc_cli.logic.rules import comment_fields
from nesyc_cli.parsers import load_templates, parse_episodes
from nesyc_cli.planning import planner
from nesyc_cli.templates import TemplateSet

METHODS = ("nesyc", "clmasp", "norefine")
_NEW_TASK = re.compile(r"\s*Your (?:new )?task is to:?\s*(.+?[.!?])(?=\s|$)", re.I)


@dataclass
class AgentConfig:
    method: str = "nesyc"
    alpha: float = 0.5
    lam: float = 0.3
    max_steps: int = 40
    max_horizon: int = 25
    plan_timeout: float = 10.0
    itermax: int = 4
    max_refinements: int = 20
    explore_tries: int = 4
    experiments: int = 5

    def validate(self) -> None:
        if self.method not in METHODS:
            raise UsageError(f"unknown method {self.method!r}: choose {', '.join(METHODS)}")


@dataclass
class EpisodeResult:
    episode: str
    seed: int
    success: bool
    goal_conditions: float
    step_score: float
    steps: int
    failed_actions: int
    refinements: int
    replans: int
    rules_before: int
    rules_after: int
    seconds: float
    note: str = ""
    log: Episode | None = None
    seed_group: int = 0

    def to_json(self) -> dict:
        return {
            "episode": self.episode,
            "seed": self.seed,
            "sr": int(self.success),
            "gc": round(self.goal_conditions, 4),
            "step": round(self.step_score, 4),
            "steps": self.steps,
            "failed_actions": self.failed_actions,
            "refinements": self.refinements,
            "replans": self.replans,
            "rules_before": self.rules_before,
            "rules_after": self.rules_after,
            "seconds": round(self.seconds, 3),
            "note": self.note,
        }


Say = Callable[[str], None]


def _split_task(text: str) -> tuple[str, str | None]:
    """Take an announced task ("Your new task is to: ...") out of an observation."""
    match = _NEW_TASK.search(text)
    if not match:
        return text, None
    return (text[: match.start()] + text[match.end() :]).strip(), match.group(1).strip()


def _rule_count(program: asp.Program) -> int:
    return len(program.of_kind(asp.PRECONDITION, asp.ADD, asp.DELETE))


def _predict(program: asp.Program, state: set[str], statics: set[str], action: str) -> tuple[bool, set[str]]:
    """Whether the rules admit the action here, and the state they predict after it."""
    from nesyc_cli.scoring import ExampleSet, evaluate, predicted_next_state

    example = Example("predict", 1, action, sorted(state), sorted(statics))
    result = evaluate(program, ExampleSet([example]))[0]
    return result.admitted, predicted_next_state(example, result)


def _without(program: asp.Program, actions: set[str]) -> asp.Program:
    """The program, with the given ground actions forbidden as the first step."""
    if not actions:
        return program
    extra = asp.load_rules("\n".join(f":- action({a},T), T = 0." for a in sorted(actions)), "<tried>")
    return asp.Program(program.rules + extra.rules)


def _touches(action: str, changed: set[str]) -> bool:
    from nesyc_cli.logic.terms import constant_names

    names = constant_names(action)
    return any(names & constant_names(f) for f in changed)


def _support(rule: asp.Rule) -> int:
    """The failures a learned constraint rejected, from its provenance comment; unknown counts as many."""
    try:
        return int(float(comment_fields(rule.comment)["rejects"]))
    except (KeyError, ValueError, OverflowError):
        return 1_000_000


class Agent:
    """One NeSyC agent: rules, the experience set T, and working memory M across episodes."""

    def __init__(
        self,
        env_name: str,
        rules: asp.Program,
        experiences: Sequence[Example],
        config: AgentConfig,
        seed: int = 0,
        say: Say | None = None,
        llm_client=None,
    ):
        config.validate()
        self.env_name = env_name
        self.rules = rules
        self.experience = list(experiences)
        self.config = config
        self.seed = seed
        self.say = say or (lambda _m: None)
        self.templates: TemplateSet = load_templates(env_name)
        self.read_state = self._template_state
        if llm_client is not None:
            from nesyc_cli.parsers.llm_parser import LLMParser

            self.read_state = LLMParser(llm_client, self.templates).read_state

    def _template_state(self, text: str, state: set[str], statics: set[str]) -> tuple[set[str], set[str]]:
        parsed = self.templates.apply(text, state, statics)
        return parsed.state, parsed.statics

    def refine(self, memory: list[Example]) -> None:
        examples = [_as_source(e, "T") for e in self.experience] + [_as_source(e, "M") for e in memory]
        induction = InductionConfig(
            alpha=self.config.alpha, lam=self.config.lam, itermax=self.config.itermax, seed=self.seed
        )
        result = induce(examples, induction, old=self.rules)
        self.rules = asp.load_rules(render(result), "<refined>")

    def run_episode(self, env, seed: int, episode_id: str) -> EpisodeResult:
        started = time.perf_counter()
        observation, info = env.reset(seed=seed)
        reference = list(info.get("reference_plan_atoms") or [])
        observation, announced = _split_task(observation)
        instruction = announced or info.get("instruction", "")
        state, statics = self.read_state(observation, set(), set())
        goal = self._goal(instruction, state | statics)
        rules_before = _rule_count(self.rules)
        memory: list[Example] = []
        steps: list[Step] = []
        executed: list[str] = []
        plan: list[str] = []
        failed = refinements = replans = experiments = 0
        tried: set[str] = set()  # failed actions, not retried until a success changes what they touch
        visited: set[frozenset] = {frozenset(state)}
        note = ""
        terminated = truncated = False
        for _ in range(self.config.max_steps):
            if goal and set(goal) <= state:
                break
            if not plan:
                tabu = set(tried)
                result = planner.plan(
                    _without(self.rules, tabu),
                    state,
                    statics,
                    goal,
                    self.config.max_horizon,
                    self.config.plan_timeout,
                )
                replans += 1
                if not result.found and self.config.method == "nesyc":
                    result = self._explore(state, statics, goal, tabu) or result
                if (
                    not result.found
                    and self.config.method == "nesyc"
                    and experiments < self.config.experiments
                ):
                    trial = self._experiment(
                        state,
                        statics,
                        goal,
                        executed,
                        tried | set(executed),
                        [m.action for m in memory if not m.label],
                        memory,
                    )
                    if trial is not None:
                        experiments += 1
                        self.say(f"  no plan; trying an action whose effects are unknown: {trial}")
                        result = planner.PlanResult([trial], 1, 0.0)
                if not result.found:
                    note = result.reason
                    self.say(f"  no plan: {result.reason}")
                    break
                plan = list(result.actions)
                self.say(f"  plan: {' '.join(plan)}")
            action = plan.pop(0)
            command = self.templates.render_action(action) or action
            admitted, expected = _predict(self.rules, state, statics, action)
            next_observation, _reward, terminated, truncated, info = env.step(command)
            success = bool(info.get("success", True))
            text, announced = _split_task(next_observation)
            next_state, statics = self.read_state(text, state, statics)
            memory.append(
                Example(
                    f"{episode_id}#{len(steps)}",
                    int(success),
                    action,
                    sorted(state),
                    sorted(statics),
                    sorted(next_state),
                    source="M",
                )
            )
            steps.append(
                Step(
                    observation,
                    command,
                    success,
                    next_observation,
                    sorted(state),
                    action,
                    sorted(next_state),
                    sorted(statics),
                )
            )
            executed.append(action)
            self.say(f"  {len(steps):>2}. {command} -> {'ok' if success else 'FAILED'}")
            observation = next_observation
            if announced:
                instruction, goal, plan = announced, self._goal(announced, next_state | statics), []
                self.say(f"  new task: {announced}")
            # the world disagreed with the rules: a failure, a success they forbade, or effects they got wrong
            # on the action's own objects (other changes may be exogenous events)
            surprised = not success or not admitted or (success and _touches(action, expected ^ next_state))
            # back in a state already left, by plan: the rules' picture of the world is off somewhere
            revisited = success and frozenset(next_state) in visited and next_state != state
            visited.add(frozenset(next_state))
            surprised = surprised or (revisited and next_state != expected)
            if not success:
                failed += 1
                plan = []
                if self.config.method == "nesyc":  # memory of failures is part of NeSyC, not of the baselines
                    tried.add(action)
            if surprised and self.config.method == "nesyc" and refinements < self.config.max_refinements:
                self.refine(memory)
                refinements += 1
                plan = []
                self.say(f"  refined rules ({_rule_count(self.rules)} rules)")
            elif success and next_state != expected:
                plan = []
            if success:
                tried = {a for a in tried if not _touches(a, state ^ next_state)}
            state = next_state
            if terminated or truncated:
                break
        if self.config.method == "nesyc":
            self.experience += memory  # T <- T ∪ M once the episode is over
        met, total = goal_conditions(info.get("goal", goal), info.get("facts", sorted(state)))
        return EpisodeResult(
            episode=episode_id,
            seed=seed,
            success=total > 0 and met == total,
            goal_conditions=met / total if total else 0.0,
            step_score=step_match(executed, reference),
            steps=len(steps),
            failed_actions=failed,
            refinements=refinements,
            replans=replans,
            rules_before=rules_before,
            rules_after=_rule_count(self.rules),
            seconds=time.perf_counter() - started,
            note=note,
            log=Episode(
                episode=episode_id,
                instruction=instruction,
                initial_observation=steps[0].observation if steps else observation,
                trajectory=steps,
                env=self.env_name,
                goal=sorted(goal),
                extra={"method": self.config.method, "seed": seed},
            ),
        )

    def _explore(self, state: set[str], statics: set[str], goal: list[str], tabu: set[str]):
        """No plan under the rules: try without one weakly supported constraint that stands in the way.

        Constraints learned from one or two failures are the likeliest to be too general. If the
        action they forbid then succeeds, the refinement that follows drops them for good."""
        suspects = sorted(self.rules.of_kind(asp.PRECONDITION), key=lambda r: (_support(r), r.sort_key))
        for rule in suspects[: self.config.explore_tries]:
            relaxed = _without(asp.Program([r for r in self.rules.rules if r is not rule]), tabu)
            result = planner.plan(
                relaxed, state, statics, goal, self.config.max_horizon, self.config.plan_timeout
            )
            if result.found:
                self.say(f"  exploring without: {rule.text}")
                return result
        return None

    def _experiment(
        self,
        state: set[str],
        statics: set[str],
        goal: list[str],
        executed: list[str],
        tried: set[str],
        failures: list[str],
        memory: list[Example],
    ) -> str | None:
        """An admissible action of a kind whose effects the rules do not know, on the objects of the goal or
        of the last action: trying it is how the agent learns what, say, `unlock` does."""
        from nesyc_cli.logic.terms import constants, parse_atom

        known_effects = {r.action for r in self.rules.of_kind(asp.ADD, asp.DELETE)}
        # the objects of the last action, then of the failures so far (latest first), then of the goal
        recent = [*executed[-1:], *reversed(failures), *goal]
        focus = list(dict.fromkeys(str(c) for atom in recent for c in constants(parse_atom(atom))))
        slot_types = self._slot_types()
        succeeded = {e.action.split("(")[0] for e in [*self.experience, *memory] if e.label}
        kinds: dict[str, set[str]] = {}
        for fact in statics:
            name, _, rest = fact.partition("(")
            if rest and "," not in rest:
                kinds.setdefault(rest.rstrip(")"), set()).add(name)
        candidates = []
        for order, ((name, arity), slots) in enumerate(self.templates.action_slots().items()):
            if name in known_effects or name in succeeded:
                continue  # effects already learned, or seen to succeed and change nothing
            # what filled a slot elsewhere (the {r} of "take {o} from {r}") says what may fill it here
            choices = [
                [c for c in focus if slot_types.get(slot, set()) <= kinds.get(c, set())] for slot in slots
            ]
            for args in itertools.product(*choices):
                closest = min((focus.index(a) for a in args), default=-1)  # simplest, then nearest first
                candidates.append(
                    (arity, closest, order, f"{name}({','.join(args)})" if args else name, name)
                )
        for *_, atom, _name in sorted(candidates):
            # rules for an action never seen to succeed are guesses; the experiment is what tests them
            if atom not in tried:
                return atom
        return None

    def _slot_types(self) -> dict[str, set[str]]:
        """Per template slot, the unary statics that every constant seen in it (in admissible actions) has."""
        from nesyc_cli.logic.terms import parse_atom

        slots = self.templates.action_slots()
        out: dict[str, set[str]] = {}
        for example in self.experience:
            if not example.label:
                continue
            atom = parse_atom(example.action)
            for slot, arg in zip(slots.get(atom.signature, ()), atom.args, strict=False):
                kinds = {
                    f.partition("(")[0] for f in example.statics if f.endswith(f"({arg})") and "," not in f
                }
                out[slot] = out[slot] & kinds if slot in out else kinds
        return out

    def _goal(self, instruction: str, known: set[str]) -> list[str]:
        goal = self.templates.parse_instruction(instruction, known)
        if goal is None:
            raise EnvError(f"no instruction template of env {self.env_name} matches {instruction!r}")
        return goal


def _as_source(example: Example, source: str) -> Example:
    return Example(
        example.id,
        example.label,
        example.action,
        example.state,
        example.statics,
        example.next_state,
        source,
        example.weight,
    )


# ---------------------------------------------------------------- starting rules


def seed_examples(env_name: str, path: str | None = None) -> list[Example]:
    """The experience set T: the env's shipped complete seed set, or a given experience file."""
    from nesyc_cli.data import data_path
    from nesyc_cli.formats.records import read_episodes, source_name

    if path is None:
        candidate = data_path("experiences", f"{env_name}_complete.jsonl")
        if not candidate.is_file():
            raise UsageError(f"no seed experience set for env {env_name!r}; pass --experiences FILE")
        path = str(candidate)
    return parse_episodes(read_episodes(path), "facts", None, source_name(path))


def starting_rules(
    env_name: str,
    method: str,
    examples: Sequence[Example],
    rules_path: str | None,
    seed: int,
    config: AgentConfig,
) -> asp.Program:
    if rules_path:
        return asp.load_rule_file(rules_path)
    if method == "clmasp":
        from nesyc_cli.envs.ground_truth import expert_rules

        return asp.load_rules(expert_rules(env_name, "static", seed), f"<expert rules of {env_name}>")
    result = induce(examples, InductionConfig(alpha=config.alpha, lam=config.lam, seed=seed))
    return asp.load_rules(render(result), "<induced>")


@dataclass
class RunReport:
    env: str
    setting: str
    method: str
    seeds: list[int]
    episodes: list[EpisodeResult] = field(default_factory=list)
    final_rules: asp.Program | None = None

    def summary(self) -> dict:
        groups: dict[int, list[EpisodeResult]] = {}
        for r in self.episodes:
            groups.setdefault(r.seed_group, []).append(r)
        metrics = {}
        for key, get in (
            ("sr", lambda r: 100.0 * r.success),
            ("gc", lambda r: 100.0 * r.goal_conditions),
            ("step", lambda r: 100.0 * r.step_score),
        ):
            if len(groups) > 1:
                values = [statistics.mean(get(r) for r in g) for g in groups.values()]
                over = "seeds"
            else:
                values = [get(r) for r in self.episodes]
                over = "episodes"
            metrics[key] = {
                "mean": round(statistics.mean(values), 2) if values else 0.0,
                "std": round(statistics.pstdev(values), 2) if len(values) > 1 else 0.0,
            }
        first = self.episodes[0] if self.episodes else None
        return {
            "env": self.env,
            "setting": self.setting,
            "method": self.method,
            "seeds": self.seeds,
            "episodes": len(self.episodes),
            "std_over": over if self.episodes else "episodes",
            **metrics,
            "refinements": sum(r.refinements for r in self.episodes),
            "failed_actions": sum(r.failed_actions for r in self.episodes),
            "rules_before": first.rules_before if first else 0,
            "rules_after": self.episodes[-1].rules_after if first else 0,
        }


def run(
    env_name: str,
    setting: str,
    episodes: int,
    seed: int,
    method: str = "nesyc",
    seeds: int = 1,
    experiences: str | None = None,
    rules: str | None = None,
    config: AgentConfig | None = None,
    say: Say | None = None,
    env_kwargs: dict | None = None,
    llm_client=None,
) -> RunReport:
    """Run one method for `episodes` episodes under each of `seeds` consecutive seeds."""
    from nesyc_cli.envs import make_env

    config = config or AgentConfig(method=method)
    config.method = method
    config.validate()
    say = say or (lambda _m: None)
    report = RunReport(env_name, setting, method, list(range(seed, seed + seeds)))
    examples = [] if method == "clmasp" else seed_examples(env_name, experiences)
    for group, run_seed in enumerate(report.seeds):
        program = starting_rules(env_name, method, examples, rules, run_seed, config)
        agent = Agent(env_name, program, examples, config, seed=run_seed, say=say, llm_client=llm_client)
        env = make_env(env_name, setting, **(env_kwargs or {}))
        try:
            for index in range(episodes):
                episode_seed = run_seed * 1000 + index
                episode_id = f"{env_name}/{setting}/{method}/s{run_seed}/{index:04d}"
                say(f"{episode_id}: {method} with {_rule_count(agent.rules)} rules")
                result = agent.run_episode(env, episode_seed, episode_id)
                result.seed_group = group
                report.episodes.append(result)
                say(
                    f"  {'SUCCESS' if result.success else 'fail'}: GC {result.goal_conditions:.2f}, "
                    f"{result.steps} steps, {result.failed_actions} failed, {result.refinements} refinements"
                    + (f" ({result.note})" if result.note else "")
                )
        finally:
            env.close()
        report.final_rules = agent.rules
    return report
