"""Pictures of what the arm did: one PNG per step and a contact sheet per episode (matplotlib, Agg).

    from nesyc_cli.envs import make_env
    from nesyc_cli.envs.tabletop.render import render_episode
    env = make_env("tabletop", "high", render_mode="rgb_array")
    env.reset(seed=0)
    paths = render_episode(env, ["grasp(red_cube_1,standard)", "place(red_cube_1,goal_tray)"], "out/")

`render_episode` does not reset: it renders the current state as step 0, then steps each command.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from nesyc_cli.errors import OutputError


def save_png(image: np.ndarray, path: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.image as mpimg

    try:
        mpimg.imsave(path, image)
    except OSError as exc:
        raise OutputError(f"{path}: cannot write: {exc.strerror}") from None
    return path


def contact_sheet(
    frames: Sequence[np.ndarray], captions: Sequence[str], path: Path, columns: int = 4
) -> Path:
    """All frames of an episode on one page, each with its caption (the command and its outcome)."""
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure

    rows = max(1, math.ceil(len(frames) / columns))
    height, width = frames[0].shape[:2]
    figure = Figure(figsize=(columns * width / 100, rows * (height + 40) / 100), dpi=100)
    for i, (frame, caption) in enumerate(zip(frames, captions, strict=True)):
        axes = figure.add_subplot(rows, columns, i + 1)
        axes.imshow(frame)
        axes.set_title(caption, fontsize=7, wrap=True)
        axes.axis("off")
    figure.tight_layout()
    try:
        figure.savefig(path)
    except OSError as exc:
        raise OutputError(f"{path}: cannot write: {exc.strerror}") from None
    return path


def render_episode(
    env, plan_commands: Sequence[str], out_dir: str | Path, prefix: str = "step"
) -> list[Path]:
    """Step `env` through `plan_commands`, saving step_000.png (the state before the first command),
    step_001.png, ... and contact_sheet.png in `out_dir`. Stops early when the episode ends.
    Returns the paths written, the contact sheet last. `env` needs render_mode="rgb_array"."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    frames, captions = [_frame(env)], ["start"]
    for command in plan_commands:
        _, reward, terminated, truncated, info = env.step(command)
        mark = "ok" if info.get("success") else "FAILED"
        frames.append(_frame(env))
        captions.append(f"{len(frames) - 1}. {command} [{mark}]" + (" goal reached" if terminated else ""))
        if terminated or truncated:
            break
    paths = [save_png(f, out / f"{prefix}_{i:03d}.png") for i, f in enumerate(frames)]
    paths.append(contact_sheet(frames, captions, out / "contact_sheet.png"))
    return paths


def _frame(env) -> np.ndarray:
    image = env.render()
    if image is None:
        raise OutputError("the environment renders no pictures: make it with render_mode='rgb_array'")
    return image
