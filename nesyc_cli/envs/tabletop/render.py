"""Pictures of what the arm did: one PNG per step, a contact sheet and an animated GIF per episode.

Every picture carries a caption (the step, the command, ok or FAILED with the measured reason, the
step's events and any new task) and each object's name. PNGs and the sheet come from matplotlib (Agg),
labels from Pillow, the GIF from imageio.

    from nesyc_cli.envs import make_env
    from nesyc_cli.envs.tabletop.render import render_episode
    env = make_env("tabletop", "high", render_mode="rgb_array")
    env.reset(seed=0)
    paths = render_episode(env, ["grasp(red_cube_1,standard)", "place(red_cube_1,goal_tray)"], "out/")

`render_episode` does not reset: it renders the current state as step 0, then steps each command, and
records a GIF frame every `Sim.watch_every` simulation steps in between.
"""

from __future__ import annotations

import math
import textwrap
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from nesyc_cli.errors import OutputError
from nesyc_cli.templates import to_display

GIF_SIZE = (320, 240)
GIF_FPS = 8
GIF_HOLD = 4  # frames that show the outcome of each step before the next one starts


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


def annotate(image: np.ndarray, caption: str, labels=(), scale: float = 1.0) -> np.ndarray:
    """The picture with each object's name over it and the caption in a band along the bottom."""
    from PIL import Image, ImageDraw, ImageFont

    picture = Image.fromarray(image)
    draw = ImageDraw.Draw(picture, "RGBA")
    small = ImageFont.load_default(size=max(8, round(11 * scale)))
    for name, u, v in labels:
        box = draw.textbbox((u, v - 14 * scale), to_display(name), font=small, anchor="mb")
        draw.rectangle(box, fill=(255, 255, 255, 190))
        draw.text((u, v - 14 * scale), to_display(name), fill=(0, 0, 0), font=small, anchor="mb")
    font = ImageFont.load_default(size=max(9, round(13 * scale)))
    width = image.shape[1]
    lines = [line for part in caption.split("\n") for line in textwrap.wrap(part, int(width / (7 * scale)))]
    height = round((6 + 16 * len(lines)) * scale)
    draw.rectangle((0, image.shape[0] - height, width, image.shape[0]), fill=(0, 0, 0, 170))
    for i, line in enumerate(lines):
        y = image.shape[0] - height + round((3 + 16 * i) * scale)
        draw.text((round(6 * scale), y), line, fill=_colour(line), font=font)
    return np.asarray(picture)


def _colour(line: str) -> tuple[int, int, int]:
    if "FAILED" in line:
        return (255, 120, 110)
    if line.startswith(("event:", "new task:")):
        return (255, 220, 120)
    return (255, 255, 255)


def save_gif(frames: Sequence[np.ndarray], path: Path, fps: float = GIF_FPS) -> Path:
    import imageio.v3 as iio

    try:
        iio.imwrite(path, np.stack(frames), extension=".gif", duration=1000 / fps, loop=0)
    except OSError as exc:
        raise OutputError(f"{path}: cannot write: {exc.strerror}") from None
    return path


def caption(index: int, command: str, info: dict) -> str:
    """`3. grasp(disc_2,focus): FAILED - The grasp fails. ...`, then the step's events and new task."""
    said = info.get("caption") or {}
    mark = "ok" if info.get("success") else "FAILED"
    head = f"{index}. {command}: {mark}"
    if not info.get("success") and said.get("reason"):
        head += " - " + said["reason"]
    lines = [head] + [f"event: {e}" for e in said.get("events", [])]
    if said.get("new_task"):
        lines.append(f"new task: {said['new_task']}")
    return "\n".join(lines)


def render_episode(
    env, plan_commands: Sequence[str], out_dir: str | Path, prefix: str = "step"
) -> list[Path]:
    """Step `env` through `plan_commands`, saving step_000.png (the state before the first command),
    step_001.png, ..., contact_sheet.png and episode.gif (frames every few sim steps, also during a
    skill) in `out_dir`; every picture carries its caption and the objects' names. Stops early when
    the episode ends. Returns the paths written, the contact sheet and the GIF last. `env` needs
    render_mode="rgb_array"."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    sim = env.unwrapped.live_sim
    instruction = env.unwrapped.instruction
    frames, captions = [_frame(env, f"0. start\ntask: {instruction}")], ["0. start"]
    movie = [_small(sim, f"0. start\ntask: {instruction}")]
    now = [""]
    sim.watcher = lambda: movie.append(_small(sim, now[0]))
    try:
        for command in plan_commands:
            now[0] = f"{len(frames)}. {command} ..."
            _, _, terminated, truncated, info = env.step(command)
            text = caption(len(frames), command, info) + ("\ngoal reached" if terminated else "")
            frames.append(_frame(env, text))
            captions.append(text.split("\n")[0][:60])
            movie += [_small(sim, text)] * GIF_HOLD
            if terminated or truncated:
                break
    finally:
        sim.watcher = None
    paths = [save_png(f, out / f"{prefix}_{i:03d}.png") for i, f in enumerate(frames)]
    paths.append(contact_sheet(frames, captions, out / "contact_sheet.png"))
    paths.append(save_gif(movie, out / "episode.gif"))
    return paths


def _frame(env, text: str) -> np.ndarray:
    image = env.render()
    if image is None:
        raise OutputError("the environment renders no pictures: make it with render_mode='rgb_array'")
    sim = env.unwrapped.live_sim
    return annotate(image, text, sim.labels(image.shape[1], image.shape[0]))


def _small(sim, text: str) -> np.ndarray:
    width, height = GIF_SIZE
    return annotate(sim.render(width, height), text, sim.labels(width, height), scale=0.6)
