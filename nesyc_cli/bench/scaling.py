"""Induction against size, the one code path of `nesyc bench speed --only scale` (collected sets of
growing episode counts) and `nesyc bench scaling` (the first N examples of a seed set, beside the rule
quality of its cells).

Each point is one `nesyc induce` in a fresh process, so its CPU seconds (with the forked children that
solve the batches) and its peak MB are its own and not the caller's; the curve's exponent is the slope
of log CPU seconds against log examples.
"""

from __future__ import annotations

import atexit
import math
import os
import resource
import subprocess
import sys
import tempfile
import time
from collections.abc import Iterable, Sequence
from pathlib import Path

from nesyc_cli.errors import NesycError
from nesyc_cli.formats.records import Example, dumps_jsonl


def curve(sets: Iterable[tuple[dict, Sequence[Example]]], seed: int = 0) -> dict:
    """One point per (labels, examples): the labels, the number of examples, CPU seconds, wall seconds and
    peak MB of inducing from them; and the growth exponent of the points."""
    points = []
    with tempfile.TemporaryDirectory(prefix="nesyc-scale-") as folder:
        for index, (labels, examples) in enumerate(sets):
            path = Path(folder) / f"set-{index}.jsonl"
            path.write_text(dumps_jsonl(e.to_json() for e in examples))
            points.append({**labels, "examples": len(examples), **induce_process(path, seed)})
    return {"points": points, "exponent": growth_exponent(points)}


def induce_process(path: Path, seed: int) -> dict:
    """CPU seconds (with its forked children), wall seconds and peak MB of one `nesyc induce`."""
    with tempfile.NamedTemporaryFile("r", suffix=".peak") as peak:
        run = "from nesyc_cli.bench.scaling import measured_main; measured_main()"
        argv = [
            sys.executable,
            "-c",
            run,
            peak.name,
            "induce",
            str(path),
            "--seed",
            str(seed),
            "-o",
            os.devnull,
        ]
        started = time.perf_counter()
        process = subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        assert process.stderr is not None
        error = process.stderr.read()
        _, status, usage = os.wait4(process.pid, 0)
        process.returncode = os.waitstatus_to_exitcode(status)
        if process.returncode:
            raise NesycError(f"nesyc induce {path.name} failed: {error.decode().strip()}")
        peak_kb = int(peak.read() or 0)
    return {
        "cpu_seconds": round(usage.ru_utime + usage.ru_stime, 3),
        "seconds": round(time.perf_counter() - started, 3),
        "peak_mb": round(peak_kb / 1024, 1),
    }


def measured_main() -> None:
    """`nesyc ARGS` (sys.argv[2:]) that writes its peak resident KB, its own or a forked child's, to the
    file sys.argv[1]. The process's own high-water mark is read from /proc where it exists: ru_maxrss
    would also count the memory of the process that spawned it."""
    out, sys.argv = sys.argv[1], ["nesyc", *sys.argv[2:]]

    def report() -> None:
        peak = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
        try:
            with open("/proc/self/status") as status:
                own = next(int(line.split()[1]) for line in status if line.startswith("VmHWM:"))
        except (OSError, StopIteration):
            own = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
        Path(out).write_text(str(max(peak, own)))

    atexit.register(report)
    from nesyc_cli.cli import main

    main()


def growth_exponent(points: Sequence[dict], x: str = "examples", y: str = "cpu_seconds") -> float | None:
    """The slope of log y against log x: 1 is linear growth, below 1 slower."""
    pairs = [(math.log(p[x]), math.log(p[y])) for p in points if p[x] > 0 and p[y] > 0]
    if len(pairs) < 2 or len({a for a, _ in pairs}) < 2:
        return None
    mean_x = sum(a for a, _ in pairs) / len(pairs)
    mean_y = sum(b for _, b in pairs) / len(pairs)
    slope = sum((a - mean_x) * (b - mean_y) for a, b in pairs) / sum((a - mean_x) ** 2 for a, _ in pairs)
    return round(slope, 2)
