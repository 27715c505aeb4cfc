"""The environments: the one place that maps an env name to its Gymnasium id and to its templates.

Names users type: household, virtualhome, crafting, tabletop, or pddl:DOMAIN.pddl:PROBLEM.pddl.
Importing this package registers every id with Gymnasium, so after `import nesyc_cli.envs`,
`gymnasium.make("nesyc/Household-v0")` works. Entry points are strings: the env modules (PDDL
engine, pybullet) load only when an env is made.
"""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path

from gymnasium.envs.registration import register, registry

from nesyc_cli.errors import EnvError
from nesyc_cli.templates import TemplateSet
from nesyc_cli.vocabulary import SETTINGS, Setting, choose

__all__ = [
    "ENTRY_POINTS",
    "ENV_IDS",
    "SETTINGS",
    "check_setting",
    "env_id_and_kwargs",
    "load_templates",
    "make_env",
    "pddl_files",
    "templates_path",
]

ENV_IDS = {
    "household": "nesyc/Household-v0",
    "virtualhome": "nesyc/VirtualHome-v0",
    "crafting": "nesyc/Crafting-v0",
    "tabletop": "nesyc/Tabletop-v0",
}
PDDL_ID = "nesyc/Pddl-v0"

ENTRY_POINTS = {
    "nesyc/Household-v0": "nesyc_cli.envs.text:HouseholdEnv",
    "nesyc/VirtualHome-v0": "nesyc_cli.envs.text:VirtualHomeEnv",
    "nesyc/Crafting-v0": "nesyc_cli.envs.text:CraftingEnv",
    "nesyc/Pddl-v0": "nesyc_cli.envs.text:PddlEnv",
    "nesyc/Tabletop-v0": "nesyc_cli.envs.tabletop:TabletopEnv",
}

for _env_id, _entry_point in ENTRY_POINTS.items():
    if _env_id not in registry:
        register(id=_env_id, entry_point=_entry_point)


def _unknown(name: str) -> EnvError:
    return EnvError(
        f"unknown env {name!r}: choose one of {', '.join(ENV_IDS)} or pddl:DOMAIN.pddl:PROBLEM.pddl"
    )


def pddl_files(name: str) -> tuple[str, str]:
    """The domain and problem file of a pddl:DOMAIN.pddl:PROBLEM.pddl env name."""
    parts = name.split(":")
    if len(parts) != 3 or parts[0] != "pddl" or not all(parts[1:]):
        raise EnvError(f"bad env {name!r}: use pddl:DOMAIN.pddl:PROBLEM.pddl")
    return parts[1], parts[2]


def env_id_and_kwargs(name: str) -> tuple[str, dict]:
    """Map a user-facing env name to its Gymnasium id and constructor kwargs."""
    if name.startswith("pddl:"):
        domain_file, problem_file = pddl_files(name)
        return PDDL_ID, {"domain_file": domain_file, "problem_file": problem_file}
    if name not in ENV_IDS:
        raise _unknown(name)
    return ENV_IDS[name], {}


def check_setting(setting: str) -> Setting:
    return choose(Setting, setting, "setting", EnvError)


def make_env(name: str, setting: str = "static", **kwargs):
    """Build an environment by its user-facing name, e.g. make_env("household", "high")."""
    import gymnasium as gym

    check_setting(setting)
    env_id, extra = env_id_and_kwargs(name)
    return gym.make(env_id, setting=setting, **extra, **kwargs)


def templates_path(name: str) -> Path:
    """The templates.yaml of a built-in env (env.yaml may name another file)."""
    import yaml

    from nesyc_cli.data import data_path

    if name not in ENV_IDS:
        raise _unknown(name)
    root = data_path("envs", name)
    config = root / "env.yaml"
    chosen = (yaml.safe_load(config.read_text(encoding="utf-8")) or {}) if config.is_file() else {}
    return root / chosen.get("templates", "templates.yaml")


def load_templates(name: str) -> TemplateSet:
    """The templates an env writes its observations and reads its commands with: those of a built-in
    env, the generic ones of a pddl:DOMAIN.pddl:PROBLEM.pddl env, or a templates.yaml file's."""
    if name.startswith("pddl:"):
        from nesyc_cli.envs.text import load_pddl_world

        return load_pddl_world(*pddl_files(name)).templates
    return _load_template_file(name)


@lru_cache(maxsize=32)
def _load_template_file(name: str) -> TemplateSet:
    if name.endswith((".yaml", ".yml")):
        return TemplateSet.load(name)
    if name not in ENV_IDS:
        raise EnvError(
            f"unknown env {name!r}: choose one of {', '.join(ENV_IDS)}, pddl:DOMAIN.pddl:PROBLEM.pddl "
            "or a templates.yaml path"
        )
    return TemplateSet.load(templates_path(name))
