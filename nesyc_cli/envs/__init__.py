"""Environment registry. Each environment is a Gymnasium env registered under a versioned id.

Names users type: household, virtualhome, crafting, tabletop, or pddl:DOMAIN.pddl:PROBLEM.pddl.
Entry points are strings, so nothing heavy (PDDL engine, pybullet) is imported until an env is made.
"""

from __future__ import annotations

from nesyc_cli.errors import EnvError
from nesyc_cli.vocabulary import SETTINGS, Setting, choose

__all__ = ["SETTINGS", "check_setting", "make_env"]

ENV_IDS = {
    "household": "nesyc/Household-v0",
    "virtualhome": "nesyc/VirtualHome-v0",
    "crafting": "nesyc/Crafting-v0",
    "tabletop": "nesyc/Tabletop-v0",
}
PDDL_ID = "nesyc/Pddl-v0"

_ENTRY_POINTS = {
    "nesyc/Household-v0": "nesyc_cli.envs.text:HouseholdEnv",
    "nesyc/VirtualHome-v0": "nesyc_cli.envs.text:VirtualHomeEnv",
    "nesyc/Crafting-v0": "nesyc_cli.envs.text:CraftingEnv",
    "nesyc/Pddl-v0": "nesyc_cli.envs.text:PddlEnv",
    "nesyc/Tabletop-v0": "nesyc_cli.envs.tabletop:TabletopEnv",
}

_registered = False


def register_all() -> None:
    global _registered
    if _registered:
        return
    from gymnasium.envs.registration import register, registry

    for env_id, entry_point in _ENTRY_POINTS.items():
        if env_id not in registry:
            register(id=env_id, entry_point=entry_point)
    _registered = True


def env_id_and_kwargs(name: str) -> tuple[str, dict]:
    """Map a user-facing env name to its Gymnasium id and constructor kwargs."""
    if name.startswith("pddl:"):
        parts = name.split(":")
        if len(parts) != 3 or not all(parts[1:]):
            raise EnvError(f"bad env {name!r}: use pddl:DOMAIN.pddl:PROBLEM.pddl")
        return PDDL_ID, {"domain_file": parts[1], "problem_file": parts[2]}
    if name not in ENV_IDS:
        raise EnvError(f"unknown env {name!r}: choose one of {', '.join(ENV_IDS)} or pddl:DOMAIN:PROBLEM")
    return ENV_IDS[name], {}


def check_setting(setting: str) -> Setting:
    return choose(Setting, setting, "setting", EnvError)


def make_env(name: str, setting: str = "static", **kwargs):
    """Build an environment by its user-facing name, e.g. make_env("household", "high")."""
    import gymnasium as gym

    check_setting(setting)
    register_all()
    env_id, extra = env_id_and_kwargs(name)
    return gym.make(env_id, setting=setting, **extra, **kwargs)


def pddl_templates(name: str):
    """The generic TemplateSet of a pddl:DOMAIN.pddl:PROBLEM.pddl env (what its observations are written with)."""
    from nesyc_cli.envs.text import load_pddl_world

    _, kwargs = env_id_and_kwargs(name)
    return load_pddl_world(kwargs["domain_file"], kwargs["problem_file"]).templates
