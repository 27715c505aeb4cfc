"""The ablation planners of the paper's Table 5: NeSyC with its learned rules, but a model in place of
the ASP solver in Ψ_plan (naive prompting, chain of thought, symbolic chain of thought)."""

from __future__ import annotations

import re

from nesyc_cli.agent.agent import Agent, EpisodeState
from nesyc_cli.baselines import prompts
from nesyc_cli.logic.terms import TermSyntaxError, parse_atom

PROMPT_PART = {"nesyc-naive": "naive", "nesyc-cot": "cot", "nesyc-symbcot": "symbcot"}
PLANS_PER_STEP = 1  # model plans an episode may ask for: this times max_steps, plus one


class ModelPlannerAgent(Agent):
    """The NeSyC agent (perception, refinement over T ∪ M) whose plans come from a model."""

    def __init__(self, *args, planner_client=None, **kwargs):
        super().__init__(*args, **kwargs)
        self.planner_client = planner_client
        self.part = PROMPT_PART[self.config.method]

    @property
    def learns(self) -> bool:
        return True

    def plan(self, episode: EpisodeState) -> bool:
        if episode.replans >= PLANS_PER_STEP * self.config.max_steps + 1:
            episode.note = f"spent its {episode.replans} model plans"
            return False
        episode.replans += 1
        reply = self.planner_client.complete(
            prompts.messages(
                "planner",
                self.part,
                rules=self.rules.text.strip() or "(none)",
                state=", ".join(sorted(episode.state)) or "(empty)",
                statics=", ".join(sorted(episode.statics)) or "(none)",
                goal=", ".join(episode.goal),
                failed=", ".join(sorted(episode.tried)) or "(none)",
            )
        )
        actions = self.plan_actions(reply)
        if not actions:
            episode.note = "the model gave no plan of known actions"
            return False
        episode.plan = actions
        return True

    def plan_actions(self, reply: str) -> list[str]:
        """The ground action atoms after the reply's last `Plan:`, up to the first that is no known action."""
        parts = re.split(r"^\s*plan\s*:", reply, flags=re.I | re.M)
        out = []
        for raw in parts[-1].splitlines() if len(parts) > 1 else []:
            text = re.sub(r"^\s*(?:\d+\s*[.)]|[-*])\s*", "", raw).strip().strip("`").rstrip(".")
            if not text:
                continue
            try:
                atom = str(parse_atom(text))
            except TermSyntaxError:
                break
            if self.templates.render_action(atom) is None:
                break
            out.append(atom)
        return out
