"""The semantic parser Φ_sem: experiences → transition examples, instructions → goals.

Backends: `facts` reads the structured fields, `template` inverts an environment's text templates
(template_parser), `llm` asks a model (llm_parser, prompt in prompts/parse.yaml). What they share,
the walk from episode to transitions to examples, is in transitions; episodes picks the backend.
The templates of an env come from `nesyc_cli.envs.load_templates`.
"""

from nesyc_cli.parsers.episodes import parse_episodes
from nesyc_cli.parsers.template_parser import parse_instruction, template_reader
from nesyc_cli.parsers.transitions import (
    ParseContext,
    Transition,
    episode_examples,
    transitions_from_facts,
    transitions_from_text,
)

__all__ = [
    "ParseContext",
    "Transition",
    "episode_examples",
    "parse_episodes",
    "parse_instruction",
    "template_reader",
    "transitions_from_facts",
    "transitions_from_text",
]
