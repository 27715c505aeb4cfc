"""Humans read stderr: messages, tables and progress go here, never to stdout."""

from __future__ import annotations

import sys
from collections.abc import Iterable, Iterator
from contextlib import contextmanager
from typing import TypeVar

from rich.console import Console

T = TypeVar("T")

# a log file or pipe has no width; 120 columns keep tables readable there
err = Console(stderr=True, highlight=False, soft_wrap=True, width=None if sys.stderr.isatty() else 120)


def info(message: str) -> None:
    err.print(message, markup=False)


def show_progress() -> bool:
    return sys.stderr.isatty()


def track(items: Iterable[T], description: str, total: int | None = None) -> Iterator[T]:
    """Iterate with a progress bar on stderr, shown only when stderr is a terminal."""
    if not show_progress():
        yield from items
        return
    from rich.progress import track as rich_track

    yield from rich_track(items, description=description, total=total, console=err, transient=True)


@contextmanager
def status(message: str):
    if not show_progress():
        yield
        return
    with err.status(message):
        yield
