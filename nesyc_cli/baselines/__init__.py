"""The paper's LLM baselines (appendix "Baselines") and the Table 5 planners, as `--method`s of `nesyc run`
and `nesyc bench tasks`. Every one calls its model through `nesyc_cli.llm`."""

from __future__ import annotations

from collections.abc import Sequence

from nesyc_cli.errors import UsageError
from nesyc_cli.vocabulary import Method

TEXT_METHODS = (Method.LLM_PLANNER, Method.REACT, Method.REFLEXION, Method.AUTOGEN, Method.PROGPROMPT)
PLANNER_METHODS = (Method.NESYC_NAIVE, Method.NESYC_COT, Method.NESYC_SYMBCOT)
MODEL_METHODS = TEXT_METHODS + PLANNER_METHODS


def needs_model(method: str) -> bool:
    return method in MODEL_METHODS


def check_model(method: str, client) -> None:
    if needs_model(method) and client is None:
        raise UsageError(f"--method {method} acts with a model: add --llm MODEL, e.g. --llm openai/gpt-4o")


def make_text_agent(
    env_name: str,
    method: str,
    config,
    client,
    say,
    seed: int,
    experiences: str | None,
    rules: str | None = None,
):
    """The agent of a text baseline, with its retrieved experiences and (AutoGen, ProgPrompt) the expert
    knowledge: said from the rule file `rules` when given (Table 2's knowledge of matching quality), else
    from the env's true rules."""
    from nesyc_cli.baselines import methods
    from nesyc_cli.baselines.retrieval import seed_episodes

    episodes = seed_episodes(env_name, experiences)
    kinds = {
        Method.LLM_PLANNER: methods.LLMPlanner,
        Method.REACT: methods.ReAct,
        Method.REFLEXION: methods.Reflexion,
        Method.AUTOGEN: methods.AutoGen,
        Method.PROGPROMPT: methods.ProgPrompt,
    }
    extra = {}
    if method in (Method.AUTOGEN, Method.PROGPROMPT):
        extra = expert_knowledge(env_name, method, seed, rules)
    return kinds[Method(method)](env_name, config, client, episodes, say, **extra)


def expert_knowledge(env_name: str, method: str, seed: int, rules: str | None = None) -> dict[str, str]:
    from pathlib import Path

    from nesyc_cli.baselines import knowledge
    from nesyc_cli.envs import load_templates
    from nesyc_cli.envs.ground_truth import expert_rules

    text = Path(rules).read_text(encoding="utf-8") if rules else expert_rules(env_name, "static", seed)
    skills = knowledge.skills(text, load_templates(env_name))
    if method == Method.AUTOGEN:
        return {"knowledge": knowledge.natural_language(skills)}
    return {"skills": knowledge.program(skills)}


def make_planner_agent(env_name: str, rules_text: str, examples: Sequence, config, seed, say, client, origin):
    from nesyc_cli.baselines.planners import ModelPlannerAgent

    return ModelPlannerAgent(
        env_name, rules_text, examples, config, seed, say, None, origin, planner_client=client
    )
