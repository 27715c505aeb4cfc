"""Runs of the agent: one method over episodes and seeds, from its starting rules, with the report."""

from __future__ import annotations

import statistics
from collections.abc import Sequence
from dataclasses import dataclass, field

from nesyc_cli import asp
from nesyc_cli.agent.agent import EPISODES, Agent, AgentConfig, EpisodeResult, Reporter, rule_count
from nesyc_cli.envs import load_templates
from nesyc_cli.errors import UsageError
from nesyc_cli.formats.records import Example
from nesyc_cli.induction import InductionConfig, induce, render
from nesyc_cli.induction.llm_generator import model_generator
from nesyc_cli.parsers import parse_episodes
from nesyc_cli.vocabulary import Method, Observability, choose

# episode seeds of consecutive run seeds never overlap while a run has fewer episodes than this
EPISODE_SEEDS_PER_RUN_SEED = 1000
# a pddl:DOMAIN:PROBLEM env ships no seed set; run collects one like the shipped complete sets
PDDL_SEED_EPISODES = 5
PDDL_SEED_FAIL_RATE = 0.6


@dataclass
class RunConfig:
    """What to run: an env and setting, episodes under consecutive seeds, the agent's settings."""

    env: str
    setting: str = "static"
    episodes: int = 5
    seed: int = 0
    seeds: int = 1
    experiences: str | None = None  # the experience set T (default: the env's shipped seed set)
    rules: str | None = None  # a rule file to start from instead of learning one
    agent: AgentConfig = field(default_factory=AgentConfig)
    env_kwargs: dict = field(default_factory=dict)
    observability: str = Observability.FULL  # partial: the env shows what is in view, the agent searches

    @property
    def method(self) -> str:
        return self.agent.method

    @property
    def run_seeds(self) -> list[int]:
        return list(range(self.seed, self.seed + self.seeds))


def episode_seed(run_seed: int, index: int) -> int:
    return run_seed * EPISODE_SEEDS_PER_RUN_SEED + index


def seed_examples(env_name: str, path: str | None = None) -> list[Example]:
    """The experience set T: the env's shipped complete seed set, or a given experience file."""
    from nesyc_cli.data import data_path
    from nesyc_cli.formats.records import read_episodes, source_name

    if path is None and env_name.startswith("pddl:"):
        return collected_seed_examples(env_name)
    if path is None:
        candidate = data_path("experiences", f"{env_name}_complete.jsonl")
        if not candidate.is_file():
            raise UsageError(f"no seed experience set for env {env_name!r}; pass --experiences FILE")
        path = str(candidate)
    return parse_episodes(read_episodes(path), "facts", None, source_name(path))


def collected_seed_examples(env_name: str) -> list[Example]:
    """A small complete seed set collected now, for a PDDL env that ships none."""
    from nesyc_cli.console import info
    from nesyc_cli.envs.collect import collect

    info(
        f"{env_name}: no --experiences given; collecting a seed set of {PDDL_SEED_EPISODES} episodes "
        f"(nesyc collect --env {env_name} -n {PDDL_SEED_EPISODES} --fail-rate {PDDL_SEED_FAIL_RATE})"
    )
    episodes = collect(env_name, "static", PDDL_SEED_EPISODES, 0, fail_rate=PDDL_SEED_FAIL_RATE)
    return parse_episodes(episodes, "facts", None, f"<seed set collected from {env_name}>")


def starting_rules(
    env_name: str,
    method: str,
    examples: Sequence[Example],
    rules_path: str | None,
    seed: int,
    config: AgentConfig,
    llm_client=None,
) -> str:
    """The rule file the agent starts from: the given one, the expert's (CLMASP), or one learned from T."""
    if rules_path:
        from nesyc_cli.formats.records import read_text

        return read_text(rules_path)
    if method == Method.CLMASP:
        from nesyc_cli.envs.ground_truth import expert_rules

        return expert_rules(env_name, "static", seed)
    induction = InductionConfig(config.generator, alpha=config.alpha, lam=config.lam, seed=seed)
    vocabulary = load_templates(env_name).signatures() if config.generator != "symbolic" else None
    proposer = model_generator(config.generator, llm_client, examples, vocabulary)
    return render(induce(examples, induction, proposer=proposer))


@dataclass
class RunReport:
    env: str
    setting: str
    method: str
    seeds: list[int]
    episodes: list[EpisodeResult] = field(default_factory=list)
    final_rules: asp.Program | None = None  # the rules the last seed ended with
    final_rule_file: str = ""  # the same, as a rule file with provenance comments and section headers

    def summary(self) -> dict:
        return summarise(
            self.env, self.setting, self.method, self.seeds, [r.metrics() for r in self.episodes]
        )


USAGE_KEYS = ("requests", "prompt_tokens", "completion_tokens")  # the model's cost, summed over episodes


def summarise(env: str, setting: str, method: str, seeds: list[int], episodes: Sequence[dict]) -> dict:
    """The run's summary from its episodes' `EpisodeResult.metrics()`: SR, GC and Step as mean ± std over
    seeds (over episodes for one seed), and the counts; a sweep merges per-seed cells with it."""
    groups: dict[int, list[dict]] = {}
    for r in episodes:
        groups.setdefault(r["seed_group"], []).append(r)
    metrics = {}
    for key in ("sr", "gc", "step"):
        if len(groups) > 1:
            values = [statistics.mean(r[key] for r in g) for g in groups.values()]
            over = "seeds"
        else:
            values = [r[key] for r in episodes]
            over = "episodes"
        metrics[key] = {
            "mean": round(statistics.mean(values), 2) if values else 0.0,
            "std": round(statistics.pstdev(values), 2) if len(values) > 1 else 0.0,
        }
    return {
        "env": env,
        "setting": setting,
        "method": method,
        "seeds": seeds,
        "episodes": len(episodes),
        "std_over": over if episodes else "episodes",
        **metrics,
        "refinements": sum(r["refinements"] for r in episodes),
        "failed_actions": sum(r["failed_actions"] for r in episodes),
        "bite_rate": round(statistics.mean(r["bitten"] for r in episodes), 2) if episodes else 0.0,
        **{k: sum(r.get(k, 0) for r in episodes) for k in USAGE_KEYS},
        "rules_before": episodes[0]["rules_before"] if episodes else 0,
        "rules_after": episodes[-1]["rules_after"] if episodes else 0,
    }


def run(config: RunConfig, say: Reporter | None = None, llm_client=None) -> RunReport:
    """Run one method for `episodes` episodes under each of `seeds` consecutive seeds."""
    from nesyc_cli import baselines
    from nesyc_cli.envs import make_env

    config.agent.validate()
    say = say or Reporter()
    method, env_name, setting = config.method, config.env, config.setting
    baselines.check_model(method, llm_client)
    report = RunReport(env_name, setting, method, config.run_seeds)
    # CLMASP learns nothing from T; under partial observability its search reads T for where things lie
    wants_t = method not in baselines.TEXT_METHODS and (
        method != Method.CLMASP or config.observability == Observability.PARTIAL
    )
    examples = seed_examples(env_name, config.experiences) if wants_t else []
    for group, run_seed in enumerate(report.seeds):
        env_kwargs = {**config.env_kwargs, **_observability(config)}
        agent = _agent(config, examples, run_seed, say, llm_client)
        env = make_env(env_name, setting, **env_kwargs)
        try:
            for index in range(config.episodes):
                episode_id = f"{env_name}/{setting}/{method}/s{run_seed}/{index:04d}"
                say(EPISODES, f"{episode_id}: {method} with {rule_count(agent.rules)} rules")
                before = _usage(llm_client)
                result = agent.run_episode(env, episode_seed(run_seed, index), episode_id)
                result.requests, result.prompt_tokens, result.completion_tokens = (
                    now - then for now, then in zip(_usage(llm_client), before, strict=True)
                )
                result.seed_group = group
                report.episodes.append(result)
                say(EPISODES, _outcome(result))
        finally:
            env.close()
        report.final_rules, report.final_rule_file = agent.rules, agent.rules_text
    return report


def _agent(config: RunConfig, examples: list[Example], run_seed: int, say: Reporter, llm_client):
    """NeSyC's agent, a text baseline, or NeSyC with a model planner (paper Table 5)."""
    from nesyc_cli import baselines

    env_name, method = config.env, config.method
    if method in baselines.TEXT_METHODS:
        return baselines.make_text_agent(
            env_name, method, config.agent, llm_client, say, run_seed, config.experiences, config.rules
        )
    text = starting_rules(env_name, method, examples, config.rules, run_seed, config.agent, llm_client)
    origin = config.rules or f"<starting rules of {env_name}>"
    if method in baselines.PLANNER_METHODS:
        return baselines.make_planner_agent(
            env_name, text, examples, config.agent, run_seed, say, llm_client, origin
        )
    return Agent(env_name, text, examples, config.agent, run_seed, say, llm_client, origin)


def _usage(client) -> tuple[int, int, int]:
    """Model requests and tokens spent so far (zeros without a model)."""
    if client is None:
        return 0, 0, 0
    return client.requests, client.tokens_in, client.tokens_out


def check_observability(env_name: str, observability: str) -> None:
    choose(Observability, observability, "observability")
    if observability == Observability.PARTIAL and (env_name == "tabletop" or env_name.startswith("pddl:")):
        raise UsageError(
            f"--observability partial works with household, virtualhome and crafting, not {env_name}"
        )


def _observability(config: RunConfig) -> dict:
    """The env's kwarg; partial observability is the agent's to know too (it then plans its search)."""
    check_observability(config.env, config.observability)
    config.agent.partial = config.observability == Observability.PARTIAL
    return {"observability": config.observability} if config.agent.partial else {}


def _outcome(result: EpisodeResult) -> str:
    return (
        f"  {'SUCCESS' if result.success else 'fail'}: GC {result.goal_conditions:.2f}, "
        f"{result.steps} steps, {result.failed_actions} failed, {result.refinements} refinements"
        + (f", {result.requests} model requests" if result.requests else "")
        + (f" ({result.note})" if result.note else "")
    )
