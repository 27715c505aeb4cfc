"""Where the shipped data folders live: inside the wheel, or at the repository root when editable."""

from __future__ import annotations

from pathlib import Path

from nesyc_cli.errors import NesycError

_PACKAGE = Path(__file__).resolve().parent
FOLDERS = ("envs", "rules", "experiences", "prompts")


def data_path(folder: str, *parts: str) -> Path:
    """Path of a shipped data file, e.g. data_path("rules", "household.lp")."""
    if folder not in FOLDERS:
        raise ValueError(f"unknown data folder {folder!r}")
    for root in (_PACKAGE / "_data" / folder, _PACKAGE.parent / folder):
        if root.is_dir():
            return root.joinpath(*parts)
    raise NesycError(f"data folder {folder!r} is missing from this installation; reinstall nesyc")
