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
TITLE_POINTS, TITLE_CHAR_PX, TITLE_LINE_PX = 9, 8, 16  # contact-sheet titles: size, a character's width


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
    figure = sheet(frames, captions, columns)
    try:
        figure.savefig(path)
    except OSError as exc:
        raise OutputError(f"{path}: cannot write: {exc.strerror}") from None
    return path


def sheet(frames: Sequence[np.ndarray], captions: Sequence[str], columns: int = 4):
    """The contact sheet's figure: each frame under its whole caption, wrapped to the frame's width."""
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure

    rows = max(1, math.ceil(len(frames) / columns))
    height, width = frames[0].shape[:2]
    titles = ["\n".join(textwrap.wrap(c, int(width / TITLE_CHAR_PX))) for c in captions]
    cell = height + 20 + TITLE_LINE_PX * max(t.count("\n") + 1 for t in titles)
    page_width, page_height = columns * width, rows * cell
    figure = Figure(figsize=(page_width / 100, page_height / 100), dpi=100)
    for i, (frame, title) in enumerate(zip(frames, titles, strict=True)):
        row, column = divmod(i, columns)  # laid out by hand: each frame with its title's room above it
        bottom = (page_height - row * cell - cell) / page_height
        axes = figure.add_axes(
            (column * width / page_width, bottom, width / page_width, height / page_height)
        )
        axes.imshow(frame)
        axes.set_title(title, fontsize=TITLE_POINTS, loc="left")
        axes.axis("off")
    return figure


def annotate(image: np.ndarray, caption: str, labels=(), scale: float = 1.0) -> np.ndarray:
    """The picture with each object's name over it and the caption in a band along the bottom."""
    from PIL import Image, ImageDraw, ImageFont

    picture = Image.fromarray(image)
    draw = ImageDraw.Draw(picture, "RGBA")
    small = ImageFont.load_default(size=max(8, round(11 * scale)))
    for text, (u, v), box in label_layout(draw, labels, small, scale):
        if box[3] < v - 14 * scale:  # moved up off its object: a leader line says whose it is
            draw.line((u, v, u, box[3]), fill=(0, 0, 0, 160), width=1)
        draw.rectangle(box, fill=(255, 255, 255, 190))
        draw.text(((box[0] + box[2]) / 2, box[3]), text, fill=(0, 0, 0), font=small, anchor="md")
    font = ImageFont.load_default(size=max(9, round(13 * scale)))
    width = image.shape[1]
    lines = [line for part in caption.split("\n") for line in textwrap.wrap(part, int(width / (7 * scale)))]
    height = round((6 + 16 * len(lines)) * scale)
    draw.rectangle((0, image.shape[0] - height, width, image.shape[0]), fill=(0, 0, 0, 170))
    for i, line in enumerate(lines):
        y = image.shape[0] - height + round((3 + 16 * i) * scale)
        draw.text((round(6 * scale), y), line, fill=_colour(line), font=font)
    return np.asarray(picture)


def label_layout(draw, labels, font, scale: float = 1.0) -> list[tuple[str, tuple[float, float], tuple]]:
    """(text, anchor, box) per label: over its object, or moved up until it overlaps no label placed
    before it (the lowest in the picture first, so that a stack's labels read top to bottom as the
    pieces lie)."""
    placed: list[tuple[str, tuple[float, float], tuple]] = []
    for name, u, v in sorted(labels, key=lambda label: (-label[2], label[1], label[0])):
        text, lift = to_display(name), 14 * scale
        box = draw.textbbox((u, v - lift), text, font=font, anchor="md")
        while any(_overlap(box, other) for _, _, other in placed):
            lift += box[3] - box[1] + 2
            box = draw.textbbox((u, v - lift), text, font=font, anchor="md")
        placed.append((text, (u, v), box))
    return placed


def _overlap(a: tuple, b: tuple) -> bool:
    return a[0] < b[2] and b[0] < a[2] and a[1] < b[3] and b[1] < a[3]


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
            captions.append(text.split("\n")[0])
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
