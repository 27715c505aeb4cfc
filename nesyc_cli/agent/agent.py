"""Rule application (paper §3.3, Algorithm 2): the continual agent.

Each step: Φ_sem rebuilds the state from the observations and the goal from the instruction, Ψ_plan
plans with the current rules, Φ_exe executes the first action, Φ_err reads the affordance c_t and
stores the transition in working memory M. On c_t = 0 the agent re-enters rule reformulation over
T ∪ M (λ weighting) and replans; on c_t = 1 with a state it did not predict, it replans.

The agent sees observations and success only. `info["facts"]` and the goal in `info` are read after the
episode, to score it.
"""

from __future__ import annotations

import re
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

from nesyc_cli import asp
from nesyc_cli.agent import experiment, vary
from nesyc_cli.agent.metrics import goal_conditions, step_match
from nesyc_cli.agent.search import Priors, Search, Senses, revealed
from nesyc_cli.envs import load_templates
from nesyc_cli.errors import EnvError, UsageError
from nesyc_cli.formats.records import Episode, Example, Step
from nesyc_cli.induction import InductionConfig, induce, render
from nesyc_cli.induction.llm_generator import check_prompt, model_generator
from nesyc_cli.logic.rules import RuleSyntaxError, comment_fields, parse_rule
from nesyc_cli.logic.terms import named_constants, parse_atom
from nesyc_cli.planning import planner
from nesyc_cli.templates import TemplateSet
from nesyc_cli.vocabulary import Generator, HypothesisPrompt, Method, Parser, choose

_NEW_TASK = re.compile(r"\s*Your (?:new )?task is to:?\s*(.+?[.!?])(?=\s|$)", re.I)


ASSUMPTION_ROUNDS = 4  # places given up (the thing not seen there) before planning falls back to search
ENDING_GOALS = 3  # plans tried to end one suspect fluent of an action that keeps failing
STALE_TRIES_PER_TRY = 3  # constraints that explain no failure of this episode tried per weak one

# verbosity levels of what the agent says: a line per episode; every plan, action and refinement
EPISODES, STEPS = 1, 2


@dataclass(frozen=True)
class Reporter:
    """Passes on what the agent says up to a verbosity level."""

    write: Callable[[str], None] | None = None
    verbosity: int = EPISODES

    def __call__(self, level: int, message: str) -> None:
        if self.write is not None and level <= self.verbosity:
            self.write(message)


@dataclass
class AgentConfig:
    method: str = Method.NESYC
    alpha: float = 0.5
    lam: float = 0.3  # below the offline 0.5: while acting, what just happened (M) outweighs the seed set T
    max_steps: int = 40
    max_horizon: int = 25
    plan_timeout: float = 10.0
    plan_mode: str = planner.OPTIMAL  # planner.plan's mode: optimal, anytime or auto
    itermax: int = InductionConfig.itermax
    max_refinements: int = 20
    explore_tries: int = 4
    ask: bool = False  # test a doubtful precondition when the plan without it is shorter (`_ask`)
    experiments: int = 8  # trials of actions whose effects are unknown, per episode (agent/experiment.py)
    partial: bool = False  # observations show only what is in view: plan over assumptions, search
    # when nothing is lost but no plan is found: plans to each unsearched place, and once every place
    # was searched (events may have moved what it needs there since) this many searches more
    search_steps: int = 6
    # who proposes rules when the agent re-learns (all but symbolic need a model)
    generator: str = Generator.SYMBOLIC
    prompt: str = HypothesisPrompt.SUBSUMPTION  # the model generator's prompt (simple: w/o l_sub)
    parser: str = Parser.TEMPLATE  # how the agent reads observations and instructions: template or llm
    clear_memory: bool = False  # Algorithm 2 as written: after a refinement M joins T and is emptied
    parse_batch: int = 1  # --parser llm: observations read per request while the plan runs as predicted

    def validate(self) -> None:
        choose(Method, self.method, "method")
        choose(Generator, self.generator, "generator")
        check_prompt(self.generator, self.prompt)
        if self.parser not in (Parser.TEMPLATE, Parser.LLM):
            raise UsageError("the agent reads text: --parser template or --parser llm")
        if self.parse_batch != 1 and self.parser != Parser.LLM:
            raise UsageError("--parse-batch reads observations with the model: add --parser llm")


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
    log: Episode  # the episode as an experience line
    note: str = ""
    seed_group: int = 0
    bitten: bool = False  # a rule shift broke the plan the fixed rules would follow (the env's info)
    requests: int = 0  # model requests and tokens the episode cost (the runner counts them)
    prompt_tokens: int = 0
    completion_tokens: int = 0

    def metrics(self) -> dict:
        """What a run's summary needs, unrounded (SR, GC and Step in percent), as plain JSON data."""
        return {
            "seed_group": self.seed_group,
            "sr": 100.0 * self.success,
            "gc": 100.0 * self.goal_conditions,
            "step": 100.0 * self.step_score,
            "refinements": self.refinements,
            "failed_actions": self.failed_actions,
            "bitten": self.bitten,
            "rules_before": self.rules_before,
            "rules_after": self.rules_after,
            "requests": self.requests,
            "prompt_tokens": self.prompt_tokens,
            "completion_tokens": self.completion_tokens,
        }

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
            "bitten": self.bitten,
            "requests": self.requests,
            "prompt_tokens": self.prompt_tokens,
            "completion_tokens": self.completion_tokens,
        }


def split_task(text: str) -> tuple[str, str | None]:
    """Take an announced task ("Your new task is to: ...") out of an observation."""
    match = _NEW_TASK.search(text)
    if not match:
        return text, None
    return (text[: match.start()] + text[match.end() :]).strip(), match.group(1).strip()


def rule_count(program: asp.Program) -> int:
    return len(program.of_kind(asp.PRECONDITION, asp.ADD, asp.DELETE))


def _predict(program: asp.Program, state: set[str], statics: set[str], action: str) -> tuple[bool, set[str]]:
    """Whether the rules admit the action here, and the state they predict after it."""
    from nesyc_cli.scoring import ExampleSet, evaluate, predicted_next_state

    example = Example("predict", 1, action, sorted(state), sorted(statics))
    result = evaluate(program, ExampleSet([example]))[0]
    return result.admitted, predicted_next_state(example, result)


def _first_forbidden(
    program: asp.Program, doubtful: list[asp.Rule], actions: list[str], state: set[str], statics: set[str]
) -> list[asp.Rule]:
    """The constraints of `doubtful` that forbid the first step of the plan that any of them forbids,
    the states followed as `program` predicts them."""
    from nesyc_cli.scoring import ExampleSet, evaluate

    for action in actions:
        example = Example("ask", 1, action, sorted(state), sorted(statics))
        blocked = evaluate(asp.Program(doubtful), ExampleSet([example]))[0].blocked_by
        if blocked:
            return [doubtful[i] for i in blocked]
        state = _predict(program, state, statics, action)[1]
    return []


def _failed(episode: EpisodeState) -> list[str]:
    """The episode's failed actions, in order."""
    return [m.action for m in episode.memory if not m.label]


def _held_before(state: set[str], revealed: set[str], after: set[str]) -> set[str]:
    """The state before an action, with what its observation revealed taken to have held already."""
    return (state | (revealed & after)) - (revealed - after)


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


_TESTED = re.compile(r"holds\((\w+)")


def _explains(rule: asp.Rule, failures: list[Example]) -> bool:
    """Whether the constraint rejects one of these failed actions."""
    from nesyc_cli.scoring import ExampleSet, evaluate

    if not failures:
        return False
    return not all(r.admitted for r in evaluate(asp.Program([rule]), ExampleSet(failures)))


def _about_fluents(rule: asp.Rule) -> bool:
    try:
        return any(c.fluent is not None for c in parse_rule(rule.text).body)
    except RuleSyntaxError:
        return True


def _failed_since(episode: EpisodeState, since: int) -> list[Example]:
    return [m for m in episode.memory[since:] if not m.label]


def _support(rule: asp.Rule) -> int:
    """The failures a learned constraint rejected, from its provenance comment; unknown counts as many."""
    try:
        return int(float(comment_fields(rule.comment)["rejects"]))
    except (KeyError, ValueError, OverflowError):
        return 1_000_000


def _successes(rule: asp.Rule) -> int:
    """The successes a learned constraint admitted, from its provenance comment (`pos`)."""
    try:
        return int(float(comment_fields(rule.comment)["pos"]))
    except (KeyError, ValueError, OverflowError):
        return 1_000_000


def _hasty(rules: Sequence[asp.Rule], episode: EpisodeState) -> list[asp.Rule]:
    """The constraints learned in this episode that reject just one of its failures: one failure is the
    least evidence a rule can have, and the likeliest to be generalised too far (what else it rejects,
    in T, may be the old world's failures), so they are tried without first."""
    failures = [m for m in episode.memory if not m.label]
    return [
        r
        for r in rules
        if r.text not in episode.rules_at_start
        and not _about_arguments(r)
        and sum(_explains(r, [f]) for f in failures) == 1
    ]


def _about_arguments(rule: asp.Rule) -> bool:
    """Whether a constraint tests a fluent of the action's own objects (`holds(islog(M),T)`)."""
    try:
        parsed = parse_rule(rule.text)
    except RuleSyntaxError:
        return True
    action = parsed.action
    names = {str(a) for a in action.args} if action is not None else set()
    return any(c.fluent is not None and c.variables & names for c in parsed.conditions)


def _uncontrasted(rule: asp.Rule) -> bool:
    """A constraint the learner kept on its literal's Bayes factor, though no failure contrasted it."""
    return "evidence" in comment_fields(rule.comment or "")


@dataclass
class Transition:
    """One executed action: what the rules expected of it and what the world answered."""

    action: str
    command: str
    admitted: bool
    expected: set[str]
    success: bool
    observation: str
    next_state: set[str]
    announced: str | None
    ended: bool
    revealed: set[str] = field(default_factory=set)  # changes the observation showed, not the action made
    closures: set[str] = field(default_factory=set)  # wildcard facts the observation stated in full
    statics: set[str] | None = None  # read ahead (lookahead.py): the statics after this step


@dataclass
class EpisodeState:
    """What the agent knows and has done within one episode."""

    id: str
    seed: int
    observation: str
    instruction: str
    state: set[str]
    statics: set[str]
    goal: list[str]
    reference: list[str]
    info: dict
    started: float
    rules_before: int
    rules_at_start: frozenset[str] = frozenset()  # the rules' texts when the episode began
    memory: list[Example] = field(default_factory=list)  # working memory M
    settled: int = 0  # with clear_memory: memory[:settled] has joined T at a refinement
    steps: list[Step] = field(default_factory=list)
    executed: list[str] = field(default_factory=list)
    plan: list[str] = field(default_factory=list)
    tried: set[str] = field(default_factory=set)  # failed actions, not retried until a success changes them
    visited: set[frozenset] = field(default_factory=set)
    failed: int = 0
    refinements: int = 0
    replans: int = 0
    experiments: int = 0
    searches: int = 0  # made after every place was searched (bounded by search_steps)
    search: Search | None = None  # partial observability: the places searched, the things lost
    varied: set[tuple[str, str]] = field(default_factory=set)  # (failing action, fluent ended for it)
    asked: set[str] = field(default_factory=set)  # doubtful constraints tested (`Agent._ask`)
    searching: set[int] = field(default_factory=set)  # indices of `executed` planned to search (Step)
    search_plan: bool = False  # the current plan searches: it goes to find a lost or unseen thing
    explored: dict[str, int] = field(default_factory=dict)  # constraint planned without -> len(memory) then
    revisited: set[str] = field(default_factory=set)  # constraints given their second chance (`_explore`)
    staged: set[tuple[str, tuple[str, ...]]] = field(default_factory=set)  # (trial, staging goal) tried
    staging: tuple[str, tuple[str, ...]] | None = None  # the staged trial planned, until it is tried
    ending: tuple[str, str, list[str]] | None = None  # (failing action, suspect, goal) being ended now
    note: str = ""

    @property
    def goal_reached(self) -> bool:
        return bool(self.goal) and set(self.goal) <= self.state


class Agent:
    """One NeSyC agent: rules, the experience set T, and working memory M across episodes.

    An episode is a loop of named steps: perceive (once), then plan, act, observe and refine."""

    def __init__(
        self,
        env_name: str,
        rules_text: str,
        experiences: Sequence[Example],
        config: AgentConfig,
        seed: int = 0,
        say: Reporter | None = None,
        llm_client=None,
        rules_origin: str = "<rules>",
    ):
        config.validate()
        self.env_name = env_name
        self.rules_text = rules_text  # the current rules as a rule file, provenance comments included
        self.rules = asp.load_rules(rules_text, rules_origin)
        self.experience = list(experiences)
        self.config = config
        self.seed = seed
        self.say = say or Reporter()
        self.templates: TemplateSet = load_templates(env_name)
        self.senses = Senses.of(self.templates)
        self._priors: tuple[int, Priors] | None = None
        self.read_state = self._template_state
        self.llm_client = llm_client
        self.read_steps = None  # with --parse-batch: the parser that reads several steps per request
        if config.parser == Parser.LLM:
            from nesyc_cli.parsers.llm_parser import LLMParser

            parser = LLMParser(llm_client, self.templates)
            self.read_state = parser.read_state
            if config.parse_batch > 1 and not config.partial:  # partial: each view is searched at once
                self.read_steps = parser.read_steps

    @property
    def learns(self) -> bool:
        """Refinement, exploration and memory of failures are NeSyC's, not the baselines'."""
        return self.config.method == Method.NESYC

    def _template_state(self, text: str, state: set[str], statics: set[str]) -> tuple[set[str], set[str]]:
        parsed = self.templates.apply(text, state, statics)
        return parsed.state, parsed.statics

    def relearn(self, memory: list[Example], settled: Sequence[Example] = ()) -> None:
        """Rule reformulation over T ∪ M, starting from the current rules; `settled` joins T."""
        experience = [*self.experience, *settled]
        examples = [_as_source(e, "T") for e in experience] + [_as_source(e, "M") for e in memory]
        induction = InductionConfig(
            self.config.generator,
            alpha=self.config.alpha,
            lam=self.config.lam,
            itermax=self.config.itermax,
            seed=self.seed,
        )
        proposer = None
        if self.config.generator != Generator.SYMBOLIC:
            vocabulary = self.templates.signatures()
            proposer = model_generator(
                self.config.generator, self.llm_client, examples, vocabulary, prompt=self.config.prompt
            )
        result = induce(examples, induction, old=self.rules, proposer=proposer)
        self.rules_text = render(result)
        self.rules = asp.load_rules(self.rules_text, "<refined>")

    def run_episode(self, env, seed: int, episode_id: str) -> EpisodeResult:
        episode = self.perceive(env, seed, episode_id)
        while len(episode.steps) < self.config.max_steps:
            if episode.goal_reached or not (episode.plan or self.plan(episode)):
                break
            for transition in self._act(env, episode):
                episode.statics = episode.statics if transition.statics is None else transition.statics
                surprised = self.observe(episode, transition)
                self.refine(episode, transition, surprised)
            if transition.ended:
                break
        if self.learns:
            self.experience += episode.memory  # T <- T ∪ M once the episode is over
        return self._result(episode)

    def _act(self, env, episode: EpisodeState) -> list[Transition]:
        if self.read_steps is None:
            return [self.act(env, episode)]
        from nesyc_cli.agent.lookahead import act_ahead

        return act_ahead(self, env, episode, self.config.parse_batch, self.read_steps)

    def perceive(self, env, seed: int, episode_id: str) -> EpisodeState:
        """Φ_sem on the first observation: the state, and the goal of the instruction."""
        started = time.perf_counter()
        observation, info = env.reset(seed=seed)
        observation, announced = split_task(observation)
        instruction = announced or info.get("instruction", "")
        state, statics = self.read_state(observation, set(), set())
        search = None
        if self.config.partial:
            search = Search(self.senses, self._kind_priors())
            search.observe(self.templates.closures(observation), set(), state)
        return EpisodeState(
            id=episode_id,
            seed=seed,
            observation=observation,
            instruction=instruction,
            state=state,
            statics=statics,
            goal=self._goal(instruction, state | statics),
            reference=list(info.get("reference_plan_atoms") or []),
            info=info,
            started=started,
            rules_before=rule_count(self.rules),
            rules_at_start=frozenset(r.text for r in self.rules.rules),
            visited={frozenset(state)},
            search=search,
        )

    def _kind_priors(self) -> Priors:
        if self._priors is None or self._priors[0] != len(self.experience):
            self._priors = (len(self.experience), Priors.of(self.senses, self.experience))
        return self._priors[1]

    def plan(self, episode: EpisodeState) -> bool:
        """Ψ_plan with the current rules; failing that, explore or experiment. False when nothing is left."""
        tabu = set(episode.tried)
        search = episode.search
        lost = search.lost(episode.goal, episode.state, episode.statics) if search else []
        sweeping = bool(search and search.unsearched(episode.state, episode.statics))
        # every place searched and a fluent still blocks a failed action: ending it (an experiment)
        # comes before searching the same places again
        blocked = bool(lost) and self.learns and not sweeping and bool(self._blockers(episode))
        if blocked:
            result = planner.PlanResult([], 0, 0.0, planner.UNREACHABLE, "every place was searched")
        elif lost:
            result = self._plan_assuming(episode, tabu) or self._plan_search(episode, tabu)
        else:
            result = self._plan(_without(self.rules, tabu), episode.state, episode.statics, episode.goal)
        episode.search_plan = bool(lost) and result.found
        episode.replans += 1
        if result.found and self.learns:
            result = self._vary(episode, result.actions, tabu) or result
        if result.found and self.learns and self.config.ask and not lost:
            result = self._ask(episode, result, tabu) or result
        if not result.found and self.learns:
            result = self._explore(episode, tabu) or result
        if not result.found and self.learns:
            # the rules now forbid an action that kept failing and none of them ends what forbids it:
            # ending a suspect of its failures shows what does, as when a plan still held it
            result = self._vary(episode, _failed(episode), tabu) or result
        if not result.found and self.learns and episode.experiments < self.config.experiments:
            pending = episode.staging
            trial = self._experiment(episode, tabu)
            if trial is not None:
                # a staging cut short by a replan and planned again is the same experiment
                episode.experiments += pending is None or pending != episode.staging
                self.say(STEPS, f"  no plan; experimenting with {trial.actions[-1]}")
                result = trial
        if not result.found and blocked:
            result = self._plan_assuming(episode, tabu) or self._plan_search(episode, tabu)
            episode.search_plan = result.found
        if (
            not result.found
            and search
            and not lost
            and (sweeping or episode.searches < self.config.search_steps)
        ):
            searched = self._plan_search(episode, tabu)
            episode.searches += searched.found and not sweeping
            episode.search_plan = searched.found
            result = searched if searched.found else result
        if not result.found:
            episode.note = result.reason
            self.say(STEPS, f"  no plan: {result.reason}")
            return False
        episode.plan = list(result.actions)
        self.say(STEPS, f"  plan: {' '.join(episode.plan)}")
        return True

    def _blockers(self, episode: EpisodeState) -> list[str]:
        """Fluents that hold and stood in the way of the episode's failed actions, latest first."""
        return experiment.blockers(reversed(_failed(episode)), episode.state, self.rules)

    def _plan_assuming(self, episode: EpisodeState, tabu: set[str]) -> planner.PlanResult | None:
        """A plan under the first assumption about where the lost goal things are that admits one, cut
        before its first action on a lost thing: only what is seen may be acted on. Standing at a place
        where a thing is assumed, the agent cannot see it there: it tries to uncover the place first
        (whatever the plan would do next), else gives it up for now and tries the next assumption. A
        plan that starts with an action on the thing from afar (the rules allow it) is replaced by a
        plan to go where it is assumed."""
        search = episode.search
        assert search is not None
        program = _without(self.rules, tabu)
        for _ in range(ASSUMPTION_ROUNDS):
            lost = set(search.lost(episode.goal, episode.state, episode.statics))
            for assumption in search.assumptions(episode.goal, episode.state, episode.statics):
                here = search.places_here(assumption.places, episode.state)
                if here:
                    # standing where it assumes a lost thing and not seeing it: look inside, or give up
                    uncover = self._uncover(episode, here, tabu)
                    if uncover is not None:
                        self.say(STEPS, f"  cannot see in here; uncovering it: {uncover}")
                        return planner.PlanResult([uncover], 1, 0.0)
                    search.give_up(assumption.at(here))
                    break
                result = self._plan(
                    program,
                    episode.state | assumption.fluents,
                    episode.statics | assumption.statics,
                    episode.goal,
                )
                if not result.found or not result.actions:
                    continue  # no plan, or the assumption alone meets the goal: nothing to go and see
                blind = next((i for i, a in enumerate(result.actions) if named_constants([a]) & lost), None)
                if blind == 0:
                    # the rules let it act on the thing from afar: go where it is assumed, and look
                    there = self._plan_to(episode, tabu, search.goals_at(assumption.places, episode.state))
                    if there is not None:
                        self.say(STEPS, f"  searching, assuming {assumption.text}")
                        return there
                    blind = 1  # nowhere to go: test the rules that allow it
                self.say(STEPS, f"  searching, assuming {assumption.text}")
                result.actions = result.actions[:blind]
                return result
            else:
                return None
        return None

    def _uncover(self, episode: EpisodeState, places: set[str], tabu: set[str]) -> str | None:
        """At a place whose inside it cannot see: an action on the place alone that the rules admit and
        that they say ends one of its states (opens it), tried once per place."""
        assert episode.search is not None
        for place in sorted(places - episode.search.uncovered):
            episode.search.uncovered.add(place)
            for (name, arity), _slots in self.templates.action_slots().items():
                atom = f"{name}({place})"
                if arity != 1 or atom in tabu:
                    continue
                admitted, after = _predict(self.rules, episode.state, episode.statics, atom)
                if admitted and any(place in named_constants([f]) for f in episode.state - after):
                    return atom
        return None

    def _plan_search(self, episode: EpisodeState, tabu: set[str]) -> planner.PlanResult:
        """A plan to the best unsearched place: what the agent needs may be there."""
        search = episode.search
        assert search is not None
        uncover = self._uncover(episode, search.unseen_here(episode.state), tabu)
        if uncover is not None:
            self.say(STEPS, f"  searching: cannot see in here; uncovering it: {uncover}")
            return planner.PlanResult([uncover], 1, 0.0)
        goals = search.search_goals(episode.goal, episode.state, episode.statics)
        found = self._plan_to(episode, tabu, goals)
        if found is not None:
            return found
        return planner.PlanResult([], 0, 0.0, planner.UNREACHABLE, "no unsearched place is reachable")

    def _plan(self, program: asp.Program, state, statics, goal) -> planner.PlanResult:
        """The planner under the run's horizon and time limit, in a child process: a grounding that
        outputs nothing is then a timeout of this plan, not the end of the run."""
        return planner.plan(
            program,
            state,
            statics,
            goal,
            self.config.max_horizon,
            self.config.plan_timeout,
            mode=self.config.plan_mode,
            timeout_option="--plan-timeout",
            isolate=True,
            cpu_clock=True,  # CPU seconds: a loaded machine must not turn a plan into a timeout
        )

    def _plan_to(
        self, episode: EpisodeState, tabu: set[str], goals: list[list[str]]
    ) -> planner.PlanResult | None:
        """A plan to the first of these goals (places to look at) that the rules reach."""
        program = _without(self.rules, tabu)
        for goal in goals:
            result = self._plan(program, episode.state, episode.statics, goal)
            if result.found and result.actions:
                self.say(STEPS, f"  searching: {' '.join(goal)}")
                return result
        return None

    def _vary(self, episode: EpisodeState, actions: list[str], tabu: set[str]) -> planner.PlanResult | None:
        """A plan that ends a suspect fluent of an action of `actions` that keeps failing (see
        `agent/vary.py`), each suspect once an episode; None when there is none left to try."""
        resumed = self._resume_ending(episode, tabu)
        if resumed is not None:
            return resumed
        for action, shared in vary.stubborn(actions, episode.memory):
            program = self._waiting(action, tabu)
            for fluent in vary.suspects(action, shared, self.rules, episode.goal):
                if (action, fluent) in episode.varied or fluent not in episode.state:
                    continue
                episode.varied.add((action, fluent))
                for goal in self._ending_goals(episode, fluent, parse_atom(action).name):
                    result = self._plan(program, episode.state, episode.statics, goal)
                    if result.found and result.actions:
                        self.say(STEPS, f"  {action} keeps failing; ending {fluent} before trying it again")
                        episode.ending = (action, fluent, goal)
                        return result
        return None

    def _resume_ending(self, episode: EpisodeState, tabu: set[str]) -> planner.PlanResult | None:
        """A new plan to the goal that ends a suspect, when a replan cut the old one short: until the
        suspect is ended or its goal met, the failing action waits. None when nothing is pending."""
        if episode.ending is None:
            return None
        action, fluent, goal = episode.ending
        if fluent not in episode.state or set(goal) <= episode.state:
            episode.ending = None
            return None
        result = self._plan(self._waiting(action, tabu), episode.state, episode.statics, goal)
        if not (result.found and result.actions):
            episode.ending = None
            return None
        self.say(STEPS, f"  {action} keeps failing; still ending {fluent} before trying it again")
        return result

    def _waiting(self, action: str, tabu: set[str]) -> asp.Program:
        """The rules, with the failing action no step of the plan that ends its suspect."""
        never = asp.load_rules(f":- action({action},T).", "<varying>")
        return asp.Program(_without(self.rules, tabu).rules + never.rules)

    def _filler(self, episode: EpisodeState) -> Callable[[str, int, int], list[str]]:
        """fill(action name, arity, position): the known constants of the kinds that slot takes."""
        slots, types = self.templates.action_slots(), self._slot_types()
        kinds: dict[str, set[str]] = {}
        for fact in episode.statics:
            name, _, rest = fact.partition("(")
            if rest and "," not in rest:
                kinds.setdefault(rest.rstrip(")"), set()).add(name)
        known = sorted(named_constants(episode.state | episode.statics))

        def fill(name: str, arity: int, position: int) -> list[str]:
            names = slots.get((name, arity), ())
            need = types.get(names[position], set()) if position < len(names) else set()
            return [c for c in known if need <= kinds.get(c, set())]

        return fill

    def _ending_goals(self, episode: EpisodeState, fluent: str, skip: str) -> list[list[str]]:
        """The effects of actions that, the rules say, end `fluent` here: goals that get it ended. When
        no rule ends it, the effects of actions (of other kinds than `skip`) on its objects."""
        slots, fill = self.templates.action_slots(), self._filler(episode)
        goals: list[list[str]] = []
        enders = vary.enders(fluent, self.rules, fill)
        tries = enders or self._typed(episode, vary.touching(fluent, slots, fill, skip))
        for ender in tries:
            _admitted, after = _predict(self.rules, episode.state, episode.statics, ender)
            adds = sorted(after - episode.state)
            if (fluent not in after or not enders) and adds and adds not in goals:
                goals.append(adds)
        return goals[:ENDING_GOALS]

    def _typed(self, episode: EpisodeState, actions: list[str]) -> list[str]:
        """The actions that the rules' preconditions on statics alone (the types) admit here."""
        from nesyc_cli.scoring import ExampleSet, evaluate

        static = asp.Program([r for r in self.rules.of_kind(asp.PRECONDITION) if "holds(" not in r.text])
        state, statics = sorted(episode.state), sorted(episode.statics)
        examples = [Example(f"typed#{i}", 1, a, state, statics) for i, a in enumerate(actions)]
        results = evaluate(static, ExampleSet(examples)) if examples else []
        return [a for a, result in zip(actions, results, strict=True) if result.admitted]

    def act(self, env, episode: EpisodeState) -> Transition:
        """Φ_exe: execute the plan's next action; Φ_err: read its affordance and the next state."""
        action = episode.plan.pop(0)
        command = self.templates.render_action(action) or action
        admitted, expected = _predict(self.rules, episode.state, episode.statics, action)
        observation, _reward, terminated, truncated, episode.info = env.step(command)
        text, announced = split_task(observation)
        known = named_constants(episode.state | episode.statics)
        next_state, episode.statics = self.read_state(text, episode.state, episode.statics)
        closures, shown = set(), set()
        if episode.search is not None:
            closures = self.templates.closures(text)
            shown = revealed(closures, self.senses, episode.state, next_state, expected, known)
            shown -= self._caused(episode, action, shown, next_state)
        return Transition(
            action,
            command,
            admitted,
            expected,
            bool(episode.info.get("success", True)),
            observation,
            next_state,
            announced,
            terminated or truncated,
            shown,
            closures,
        )

    def _caused(self, episode: EpisodeState, action: str, shown: set[str], next_state: set[str]) -> set[str]:
        """Of the revealed facts, those the rules say the action made, given where the revealed things
        were: walking to a table first seen with an apple on it made the agent close to the apple, which
        it was not before (revealed facts are taken to have held before the action, in `observe`)."""
        located = {f for f in shown if parse_atom(f).name in self.senses.located}
        if not shown - located:
            return set()
        before = _held_before(episode.state, located, next_state)
        _admitted, after = _predict(self.rules, before, episode.statics, action)
        return (after ^ before) & (shown - located)

    def observe(self, episode: EpisodeState, t: Transition) -> bool:
        """Store the transition in M and the log; whether the world disagreed with the rules."""
        state, next_state = episode.state, t.next_state
        if episode.search is not None:
            episode.search.observe(t.closures, state, next_state)
            # what the observation revealed held before the action too: the example says so
            state = _held_before(state, t.revealed, next_state)
        episode.memory.append(
            Example(
                f"{episode.id}#{len(episode.steps)}",
                int(t.success),
                t.action,
                sorted(state),
                sorted(episode.statics),
                sorted(next_state),
                source="M",
            )
        )
        episode.steps.append(
            Step(
                episode.observation,
                t.command,
                t.success,
                t.observation,
                sorted(state),
                t.action,
                sorted(next_state),
                sorted(episode.statics),
            )
        )
        if episode.search_plan:
            episode.searching.add(len(episode.executed))
        episode.executed.append(t.action)
        if episode.staging is not None and (episode.staging[0] == t.action or not t.success):
            episode.staged.add(episode.staging)  # tried there, or the way there failed: not again
            episode.staging = None
        self.say(STEPS, f"  {len(episode.steps):>2}. {t.command} -> {'ok' if t.success else 'FAILED'}")
        episode.observation = t.observation
        if t.announced:
            episode.instruction, episode.plan = t.announced, []
            episode.goal = self._goal(t.announced, next_state | episode.statics)
            self.say(STEPS, f"  new task: {t.announced}")
        # a failure, a success the rules forbade, or effects they got wrong on the action's own objects
        # (other changes may be exogenous events)
        surprised = (
            not t.success or not t.admitted or _touches(t.action, (t.expected ^ next_state) - t.revealed)
        )
        # back in a state already left, by plan: the rules' picture of the world is off somewhere
        revisited = t.success and frozenset(next_state) in episode.visited and next_state != state
        episode.visited.add(frozenset(next_state))
        if not t.success:
            episode.failed += 1
            episode.plan = []
            if self.learns:
                episode.tried.add(t.action)
        return surprised or (revisited and next_state != t.expected)

    def refine(self, episode: EpisodeState, t: Transition, surprised: bool) -> None:
        """On surprise, rule reformulation over T ∪ M and a new plan; then move on to the next state."""
        if surprised and self.learns and episode.refinements < self.config.max_refinements:
            self.relearn(episode.memory[episode.settled :], episode.memory[: episode.settled])
            if self.config.clear_memory:
                episode.settled = len(episode.memory)
            episode.refinements += 1
            episode.plan = []
            self.say(STEPS, f"  refined rules ({rule_count(self.rules)} rules)")
        elif t.success and t.next_state != t.expected:
            episode.plan = []
        if t.success:
            changed = episode.state ^ t.next_state
            episode.tried = {a for a in episode.tried if not _touches(a, changed)}
            episode.staged = {s for s in episode.staged if not _touches(s[0], changed)}
        episode.state = t.next_state

    def _result(self, episode: EpisodeState) -> EpisodeResult:
        info = episode.info
        goal, facts = info.get("goal", episode.goal), info.get("facts", sorted(episode.state))
        met, total = goal_conditions(info.get("goal_changes") or goal, facts)  # GC: what the task changes
        reached = goal_conditions(goal, facts)
        steps = episode.steps
        return EpisodeResult(
            episode=episode.id,
            seed=episode.seed,
            success=reached[1] > 0 and reached[0] == reached[1],
            goal_conditions=met / total if total else 0.0,
            step_score=step_match(episode.executed, episode.reference, episode.searching),
            steps=len(steps),
            failed_actions=episode.failed,
            refinements=episode.refinements,
            replans=episode.replans,
            rules_before=episode.rules_before,
            rules_after=rule_count(self.rules),
            seconds=time.perf_counter() - episode.started,
            note=episode.note,
            bitten=bool(info.get("bitten", False)),
            log=Episode(
                episode=episode.id,
                instruction=episode.instruction,
                initial_observation=steps[0].observation if steps else episode.observation,
                trajectory=steps,
                env=self.env_name,
                goal=sorted(episode.goal),
                extra={"method": self.config.method, "seed": episode.seed},
            ),
        )

    def _explore(self, episode: EpisodeState, tabu: set[str]):
        """No plan under the rules: try without one weakly supported constraint that stands in the way.

        Constraints learned from one or two failures are the likeliest to be too general, and so are
        those that explain none of this episode's failures: the world may have changed since they were
        learned. If the action they forbid then succeeds, the refinement that follows drops them; if a
        failure since it was last tried without shows it right, it is not tried without again, unless
        something else may have caused that failure and would not hold at the new try (`_doubts`,
        `_retry_differs`); that second chance comes once an episode."""
        failures = [m for m in episode.memory if not m.label]
        # a constraint that rejected nothing (a type, say) is no obstacle worth a try, unless the learner
        # added it for want of a contrast (`evidence`): then trying the action is the experiment it lacks
        ranked = sorted(
            (r for r in self.rules.of_kind(asp.PRECONDITION) if _support(r) > 0 or _uncontrasted(r)),
            key=lambda r: (_support(r), r.sort_key),
        )
        doubts = {
            r.text: d for r in ranked if r.text not in episode.revisited and (d := self._doubts(r, episode))
        }
        revisit = [r for r in ranked if r.text in doubts]
        hasty = _hasty(ranked, episode)
        weak = ranked[: self.config.explore_tries]
        stale = [r for r in ranked if r not in weak and not _explains(r, failures)]
        tries = revisit + hasty + weak + stale[: STALE_TRIES_PER_TRY * self.config.explore_tries]
        for rule in dict.fromkeys(tries):
            since = episode.explored.get(rule.text)
            if since is not None and rule not in revisit and _explains(rule, _failed_since(episode, since)):
                continue
            relaxed = _without(asp.Program([r for r in self.rules.rules if r is not rule]), tabu)
            result = self._plan(relaxed, episode.state, episode.statics, episode.goal)
            if result.found and rule in revisit:
                if not self._retry_differs(rule, relaxed, result.actions, doubts[rule.text], episode):
                    continue
                episode.revisited.add(rule.text)
            if result.found:
                episode.explored[rule.text] = len(episode.memory)
                self.say(STEPS, f"  exploring without: {rule.text}")
                return result
        return None

    def _doubts(self, rule: asp.Rule, episode: EpisodeState) -> list[set[str]]:
        """For a constraint tried without whose failures since showed it right: the other possible
        causes of each of them (a put into a closed cabinet fails whatever the constraint says); empty
        when it was never tried without, or a failure had no other cause."""
        since = episode.explored.get(rule.text)
        failures = [] if since is None else [m for m in _failed_since(episode, since) if _explains(rule, [m])]
        tested = set(_TESTED.findall(rule.text))
        successes = [e for e in [*self.experience, *episode.memory] if e.label] if failures else []
        causes = [vary.other_causes(f, successes, tested) for f in failures]
        return causes if causes and all(causes) else []

    def _retry_differs(
        self, rule: asp.Rule, relaxed: asp.Program, actions: list[str], doubts: list[set[str]], episode
    ) -> bool:
        """Whether, in the state the rules predict before the plan's first action that the constraint
        forbids, no earlier failure has all its other causes holding: else the try would fail as it did
        (a plan that re-equips the log the craft failed with) and tell nothing."""
        state, alone = set(episode.state), asp.Program([rule])
        for action in actions:
            if not _predict(alone, state, episode.statics, action)[0]:
                return all(not causes <= state for causes in doubts)
            state = _predict(relaxed, state, episode.statics, action)[1]
        return False

    def _ask(
        self, episode: EpisodeState, result: planner.PlanResult, tabu: set[str]
    ) -> planner.PlanResult | None:
        """The agent that asks: a precondition the learner kept on its Bayes factor alone, no failure
        having contrasted it (`induction/evidence.py`), is a guess. Where the plan without the guesses
        not yet asked is shorter, that plan is the experiment that answers the ones its first forbidden
        step breaks: the step succeeds (the refinement drops them) or fails (the failure contrasts
        them, and they are no longer guesses). Each constraint is asked once an episode. The guesses
        are left out together, so that one plan says which of them stand in the way: tried one at a
        time in an order that knows nothing of the plan, the tries went to guesses no step needed."""
        doubtful = [
            r
            for r in self.rules.of_kind(asp.PRECONDITION)
            if _uncontrasted(r) and _support(r) == 0 and r.text not in episode.asked
        ]
        if not doubtful:
            return None
        relaxed = asp.Program([r for r in self.rules.rules if r not in doubtful])
        shorter = self._plan(_without(relaxed, tabu), episode.state, episode.statics, episode.goal)
        if not shorter.found or len(shorter.actions) >= len(result.actions):
            return None
        asked = _first_forbidden(relaxed, doubtful, shorter.actions, episode.state, episode.statics)
        episode.asked |= {r.text for r in asked}
        for rule in asked:
            self.say(STEPS, f"  asking: is {rule.text} needed? the plan without it is shorter")
        return shorter if asked else None

    def _experiment(self, episode: EpisodeState, tabu: set[str]) -> planner.PlanResult | None:
        """A plan that ends in an action of a kind whose effects the rules do not know, tried where a
        known action of similar arguments could act (`agent/experiment.py`): trying it is how the agent
        learns what, say, `unlock` does. None when no trial is left."""
        from nesyc_cli.logic.terms import constants

        known_effects = {r.action for r in self.rules.of_kind(asp.ADD, asp.DELETE)}
        missing = experiment.unexplained(episode.goal, episode.state, self.rules)
        successes = [e for e in [*self.experience, *episode.memory] if e.label]
        succeeded = {parse_atom(e.action).name for e in successes}
        signatures = experiment.Signature.all_of(self.templates)
        # effects already learned, or seen to succeed and change nothing: unless a missing goal atom's
        # kind held on its objects each time, so what it makes may have held already (a clean sponge)
        unknown = (
            {s.name for s in signatures} - known_effects - (succeeded - experiment.masked(successes, missing))
        )
        failures = _failed(episode)
        # the objects of the last action, then of the failures so far (latest first), then of the goal
        recent = [*episode.executed[-1:], *reversed(failures), *episode.goal]
        focus = list(dict.fromkeys(str(c) for atom in recent for c in constants(parse_atom(atom))))
        focus = experiment.related(focus, episode.state)
        described = experiment.descriptors(episode.state, episode.statics)
        slot_types = self._slot_types()
        tried = episode.tried
        episode.staging = None
        program, plans, here = _without(self.rules, tabu), experiment.STAGING_PLANS, None
        blocking = self._blockers(episode)
        makes, rest = experiment.trials(signatures, unknown, slot_types, described, focus, missing, blocking)
        changers = self._changers(episode, signatures, unknown)
        for trial in [*makes, *self._enders(episode, blocking), *changers, *rest]:
            goals = experiment.stagings(trial, signatures, unknown, self.rules, slot_types, described)
            if trial not in tried and (not goals or any(set(g) <= episode.state for g in goals)):
                return planner.PlanResult([trial], 1, 0.0)
            fresh = [
                g for g in goals if not set(g) <= episode.state and (trial, tuple(g)) not in episode.staged
            ]
            for goal in fresh[: max(plans, 0)]:
                plans -= 1
                staged = self._plan(program, episode.state, episode.statics, goal)
                if staged.found and staged.actions:
                    episode.staging = (trial, tuple(goal))
                    self.say(STEPS, f"  staging {trial}: {' '.join(goal)}")
                    return planner.PlanResult([*staged.actions, trial], len(staged.actions) + 1, 0.0)
            here = here or (trial if trial not in tried else None)
        return None if here is None else planner.PlanResult([here], 1, 0.0)

    def _enders(self, episode: EpisodeState, blocking: list[str]) -> list[str]:
        """Known actions that the rules say end a fluent that blocked a failed action (`unlock` for a
        locked table), where the rules forbid them here: their own preconditions may be too narrow
        (learned on the lockable things of the seed set), and trying one is the experiment."""
        out: list[str] = []
        fill = self._filler(episode)
        for fluent in blocking:
            for ender in vary.enders(fluent, self.rules, fill)[: experiment.PER_SLOT]:
                admitted, after = _predict(self.rules, episode.state, episode.statics, ender)
                if not admitted and fluent not in after and ender not in out:
                    out.append(ender)
        return out[: experiment.TRIALS]

    def _changers(
        self, episode: EpisodeState, signatures: list[experiment.Signature], unknown: set[str]
    ) -> list[str]:
        """Known one-argument actions on a thing bound to an unmet goal atom's objects that the rules
        say end one of its states (open it) and that have not succeeded on it this episode (see
        `agent/experiment.py`)."""
        from nesyc_cli.scoring import ExampleSet, evaluate

        done = {m.action for m in episode.memory if m.label} | episode.tried
        candidates = [
            (thing, f"{sig.name}({thing})")
            for thing in experiment.bound(episode.goal, episode.state)
            for sig in signatures
            if sig.name not in unknown and sig.fixed == (None,) and f"{sig.name}({thing})" not in done
        ]
        if not candidates:
            return []
        # no staging makes a static hold: an action its types forbid stays forbidden
        typed = {
            i for i, r in enumerate(self.rules.rules) if r.kind == asp.PRECONDITION and not _about_fluents(r)
        }
        state, statics = sorted(episode.state), sorted(episode.statics)
        examples = ExampleSet([Example("changer", 1, atom, state, statics) for _, atom in candidates])
        out = [
            atom
            for (thing, atom), result in zip(candidates, evaluate(self.rules, examples), strict=True)
            if not typed & set(result.blocked_by)
            and any(thing in named_constants([f]) for f in episode.state & result.deletes)
        ]
        return out[: experiment.TRIALS]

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
        from nesyc_cli.parsers.goal_parser import goal_parser

        client = self.llm_client if self.config.parser == Parser.LLM else None
        goal = goal_parser(self.env_name).parse(instruction, known, client)
        if goal is None:
            raise EnvError(f"no task of env {self.env_name} fits the instruction {instruction!r}")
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
