"""Sweeps: many independent cells (one run or one induction each), kept one JSON file a cell.

A cell is a function of plain JSON parameters. Its file is `RESULTS/cells/EXPERIMENT/KEY.json`, KEY
being a readable slug plus a hash of the parameters, so a rerun finds what is finished and computes
only the rest (resume), and a changed parameter is a new cell. The function must depend on nothing
but its parameters (seeded): then the local and the Ray executor give the same results, and only the
timings, kept beside the result (a cell's `timings` too), differ.
"""

from __future__ import annotations

import hashlib
import json
import os
import re
import subprocess
import sys
import time
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from nesyc_cli.errors import UsageError

EXECUTORS = ("local", "ray")


@dataclass(frozen=True)
class Cell:
    experiment: str
    params: dict

    @property
    def key(self) -> str:
        canonical = json.dumps(self.params, sort_keys=True)
        values = [self.params[k] for k in sorted(self.params)]  # equal parameters, one file
        slug = "-".join(str(v) for v in values if isinstance(v, str | int | float))
        slug = re.sub(r"[^A-Za-z0-9_.]+", "_", slug)[:80]
        return f"{slug}-{hashlib.sha256(canonical.encode()).hexdigest()[:10]}"

    def path(self, results: Path) -> Path:
        return results / "cells" / self.experiment / f"{self.key}.json"


@dataclass(frozen=True)
class Executor:
    kind: str = "local"
    workers: int = 1
    address: str | None = None  # a Ray cluster's address; None starts Ray on this machine

    def __post_init__(self) -> None:
        if self.kind not in EXECUTORS:
            raise UsageError(f"unknown executor {self.kind!r}: choose one of {', '.join(EXECUTORS)}")
        if self.workers < 1:
            raise UsageError("--workers must be at least 1")


@dataclass
class SweepStats:
    cells: int = 0
    computed: int = 0
    skipped: int = 0
    cpu_seconds: float = 0.0  # of the computed cells, in their workers
    wall_seconds: float = 0.0
    per_cell: list[dict] = field(default_factory=list)


def timed(function: Callable[[dict], dict], params: dict) -> dict:
    """Run one cell; the worker's own CPU time, with the children it waited for (the planner's and the
    scorer's forks), is measured there, so load from others does not count. A result's `timings`
    (measurements that differ run to run) are kept beside it, not in it."""
    from nesyc_cli.bench.speed import cpu_seconds

    cpu, wall = cpu_seconds(), time.perf_counter()
    result = function(params)
    timings = result.pop("timings", None)
    return {
        "result": result,
        **({"timings": timings} if timings is not None else {}),
        "cpu_seconds": round(cpu_seconds() - cpu, 3),
        "wall_seconds": round(time.perf_counter() - wall, 3),
    }


def run_sweep(
    cells: Sequence[Cell],
    function: Callable[[dict], dict],
    results: Path,
    executor: Executor = Executor(),
    stats: SweepStats | None = None,
) -> list[dict]:
    """The results of every cell, in order: read where a cell's file exists, else computed and saved."""
    stats = stats if stats is not None else SweepStats()
    stats.cells += len(cells)
    done: dict[int, dict] = {}
    todo = []
    for index, cell in enumerate(cells):
        kept = _kept(cell, results)
        if kept is None:
            todo.append(index)
        else:
            done[index] = _with_timings(kept)
    stats.skipped += len(done)
    start = time.perf_counter()
    with _progress(len(cells), len(done), cells[0].experiment if cells else "") as advance:
        for index, record in _execute(executor, function, [cells[i].params for i in todo]):
            cell = cells[todo[index]]
            _save(cell, record, executor, results)
            done[todo[index]] = _with_timings(record)
            stats.computed += 1
            stats.cpu_seconds += record["cpu_seconds"]
            stats.per_cell.append(
                {"key": cell.key, **{k: record[k] for k in ("cpu_seconds", "wall_seconds")}}
            )
            advance()
    stats.wall_seconds += time.perf_counter() - start
    return [done[i] for i in range(len(cells))]


def _with_timings(record: dict) -> dict:
    return {**record["result"], "timings": record["timings"]} if "timings" in record else record["result"]


def _kept(cell: Cell, results: Path) -> dict | None:
    path = cell.path(results)
    try:
        record = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None  # absent, or cut short by an interruption: compute it again
    return record if record.get("params") == cell.params else None


def _save(cell: Cell, record: dict, executor: Executor, results: Path) -> None:
    path = cell.path(results)
    path.parent.mkdir(parents=True, exist_ok=True)
    body = {"experiment": cell.experiment, "key": cell.key, "params": cell.params, **record}
    body["executor"] = executor.kind
    partial = path.with_suffix(".part")
    partial.write_text(json.dumps(body, indent=1, sort_keys=True) + "\n", encoding="utf-8")
    os.replace(partial, path)


def _execute(
    executor: Executor, function: Callable[[dict], dict], params: list[dict]
) -> Iterator[tuple[int, dict]]:
    """(index into params, timed record) as each cell finishes, in any order."""
    if not params:
        return
    if executor.kind == "ray":
        yield from _ray(executor, function, params)
    elif executor.workers == 1 or len(params) == 1:
        for index, p in enumerate(params):
            yield index, timed(function, p)
    else:
        yield from _processes(executor.workers, function, params)


def _processes(workers: int, function: Callable[[dict], dict], params: list[dict]):
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor, as_completed

    # spawn, not fork: a forked clingo or matplotlib state is not safe to share
    context = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(min(workers, len(params)), mp_context=context) as pool:
        futures = {pool.submit(timed, function, p): i for i, p in enumerate(params)}
        for future in as_completed(futures):
            yield futures[future], future.result()


def _ray(executor: Executor, function: Callable[[dict], dict], params: list[dict]):
    try:
        import ray
    except ImportError:
        raise UsageError("--executor ray needs Ray: pip install 'nesyc[ray]'") from None
    started = not ray.is_initialized()
    if started:
        options: dict = {"address": executor.address} if executor.address else {"num_cpus": executor.workers}
        ray.init(
            **options,
            include_dashboard=False,
            log_to_driver=False,
            configure_logging=False,
            runtime_env={"env_vars": _worker_env()},
        )
    try:
        remote = ray.remote(timed)
        pending = {remote.remote(function, p): i for i, p in enumerate(params)}
        while pending:
            ready, _ = ray.wait(list(pending), num_returns=1)
            for ref in ready:
                yield pending.pop(ref), ray.get(ref)
    finally:
        if started:
            ray.shutdown()


def _worker_env() -> dict[str, str]:
    """What a Ray worker needs to import this very nesyc (a worktree on PYTHONPATH, say)."""
    keep = ("PYTHONPATH", "LITELLM_LOCAL_MODEL_COST_MAP")
    return {k: os.environ[k] for k in keep if k in os.environ}


class _progress:
    """Cells done, left and the time left, on stderr when it is a terminal."""

    def __init__(self, total: int, done: int, name: str):
        self.total, self.done, self.name = total, done, name
        self.bar: Any = None

    def __enter__(self) -> Callable[[], None]:
        from nesyc_cli.console import err, show_progress

        if show_progress() and self.done < self.total:
            from rich.progress import (
                BarColumn,
                MofNCompleteColumn,
                Progress,
                TextColumn,
                TimeRemainingColumn,
            )

            self.bar = Progress(
                TextColumn(f"{self.name} cells"),
                BarColumn(),
                MofNCompleteColumn(),
                TextColumn("{task.fields[left]} left, ETA"),
                TimeRemainingColumn(),
                console=err,
                transient=True,
            )
            self.bar.start()
            self.task = self.bar.add_task(
                self.name, total=self.total, completed=self.done, left=self.total - self.done
            )
        return self._advance

    def _advance(self) -> None:
        self.done += 1
        if self.bar is not None:
            self.bar.update(self.task, advance=1, left=self.total - self.done)

    def __exit__(self, *exc) -> None:
        if self.bar is not None:
            self.bar.stop()


def record_invocation(
    results: Path, experiment: str, seed: int, stats: SweepStats, executor: Executor
) -> None:
    """Append what ran to RESULTS/runs.jsonl: the command line, commit, seed, cells and CPU time."""
    results.mkdir(parents=True, exist_ok=True)
    line = {
        "experiment": experiment,
        "command": " ".join(["nesyc", *sys.argv[1:]]),
        "commit": commit(),
        "seed": seed,
        "executor": executor.kind,
        "workers": executor.workers,
        "cells": stats.cells,
        "computed": stats.computed,
        "skipped": stats.skipped,
        "cpu_seconds": round(stats.cpu_seconds, 2),
        "wall_seconds": round(stats.wall_seconds, 2),
        "finished": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
    }
    with open(results / "runs.jsonl", "a", encoding="utf-8") as out:
        out.write(json.dumps(line) + "\n")


def commit() -> str:
    """The git commit of the nesyc source in use (with `+dirty` for uncommitted changes), or `unknown`."""
    here = Path(__file__).parent
    try:
        head = subprocess.run(
            ["git", "rev-parse", "--short=12", "HEAD"], cwd=here, capture_output=True, text=True, check=True
        ).stdout.strip()
        dirty = subprocess.run(
            ["git", "status", "--porcelain", "--untracked-files=no"], cwd=here, capture_output=True, text=True
        ).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"
    return head + ("+dirty" if dirty else "")
