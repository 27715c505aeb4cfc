"""Sweeps keep one file a cell, resume, and give the same results on every executor."""

import json

import pytest

from nesyc_cli.bench import tasks
from nesyc_cli.bench.rule_quality import default_params, quality_cell
from nesyc_cli.bench.sweep import Cell, Executor, SweepStats, run_sweep
from nesyc_cli.errors import UsageError


def test_a_rerun_computes_only_the_cells_not_yet_kept(tmp_path):
    calls = []

    def square(params):
        calls.append(params["x"])
        return {"y": params["x"] ** 2}

    cells = [Cell("toy", {"x": x}) for x in (1, 2, 3)]
    assert run_sweep(cells, square, tmp_path) == [{"y": 1}, {"y": 4}, {"y": 9}]
    assert sorted(p.name.split("-")[0] for p in (tmp_path / "cells" / "toy").iterdir()) == ["1", "2", "3"]
    cells[1].path(tmp_path).write_text('{"params": {"x": 2}, "res')  # a file cut short by an interruption
    stats = SweepStats()
    more = [*cells, Cell("toy", {"x": 4})]
    assert run_sweep(more, square, tmp_path, stats=stats) == [{"y": 1}, {"y": 4}, {"y": 9}, {"y": 16}]
    assert calls == [1, 2, 3, 2, 4]
    assert (stats.cells, stats.computed, stats.skipped) == (4, 2, 2)
    record = json.loads(cells[0].path(tmp_path).read_text())
    assert record["params"] == {"x": 1} and record["executor"] == "local" and record["cpu_seconds"] >= 0


def _busy_child(params):
    """A cell whose work is done by a child process it waits for, as the planner's forks are."""
    import subprocess
    import sys

    loop = f"import time\nfor i in range({params['n']}): pass\nprint(time.process_time())"
    child = subprocess.run([sys.executable, "-c", loop], capture_output=True, text=True, check=True)
    return {"child_cpu": float(child.stdout)}


def test_a_cells_cpu_seconds_count_the_children_it_waited_for(tmp_path):
    (record,) = run_sweep([Cell("child", {"n": 3_000_000})], _busy_child, tmp_path)
    kept = json.loads(Cell("child", {"n": 3_000_000}).path(tmp_path).read_text())
    assert record["child_cpu"] > 0.01
    assert kept["cpu_seconds"] >= round(record["child_cpu"], 3)


def test_cells_with_other_parameters_are_other_cells():
    assert Cell("t", {"x": 1, "n": 2}).key != Cell("t", {"x": 1, "n": 3}).key
    assert Cell("t", {"x": 1, "n": 2}).key == Cell("t", {"n": 2, "x": 1}).key


def test_an_unknown_executor_names_the_choices():
    with pytest.raises(UsageError, match="unknown executor 'slurm': choose one of local, ray"):
        Executor("slurm")


def _table(tmp_path, name, executor):
    # CLMASP needs no induction: the cheapest real runs, two seeds so that two cells run at once
    return tasks.run_table(
        ["crafting"], ["static"], ["clmasp"], 1, 2, 0, results=tmp_path / name, executor=executor
    )


def _results(folder):
    out = {}
    for path in sorted((folder / "cells" / "tasks").iterdir()):
        record = json.loads(path.read_text())
        out[path.name] = (record["params"], record["result"])
    return out


def test_processes_give_the_results_of_one_process(tmp_path):
    one = _table(tmp_path, "one", Executor("local", 1))
    two = _table(tmp_path, "two", Executor("local", 2))
    assert one == two and one[0]["episodes"] == 2 and one[0]["seeds"] == [0, 1]
    assert _results(tmp_path / "one") == _results(tmp_path / "two")


def test_ray_gives_the_results_of_local_processes(tmp_path):
    pytest.importorskip("ray", reason="Ray is not installed: pip install 'nesyc[ray]' to run this test")
    local = _table(tmp_path, "local", Executor("local", 1))
    on_ray = _table(tmp_path, "ray", Executor("ray", 2))
    assert local == on_ray
    assert _results(tmp_path / "local") == _results(tmp_path / "ray")
    record = json.loads(next((tmp_path / "ray" / "cells" / "tasks").iterdir()).read_text())
    assert record["executor"] == "ray"
    # inductions too: their CPU times differ run to run, so they are kept beside the results
    cells = [Cell("induction", default_params("crafting", examples=n, episodes=0)) for n in (20, 40)]
    here = run_sweep(cells, quality_cell, tmp_path / "local", Executor("local", 1))
    there = run_sweep(cells, quality_cell, tmp_path / "ray", Executor("ray", 2))
    assert [r.pop("timings") and r for r in here] == [r.pop("timings") and r for r in there]
    assert here[0]["rule_file"] != here[1]["rule_file"]


def test_bench_tasks_cells_and_rows_are_keyed_by_observability(tmp_path):
    rows = tasks.run_table(
        ["crafting"], ["static"], ["clmasp"], 1, 1, 0, results=tmp_path, observability=("full", "partial")
    )
    assert [r["observability"] for r in rows] == ["full", "partial"]
    kept = sorted(params["observability"] for params, _ in _results(tmp_path).values())
    assert kept == ["full", "partial"]
    text = tasks.markdown(rows)
    assert text.index("### crafting, full observability") < text.index("### crafting, partial observability")


def test_bench_tasks_refuses_partial_observability_where_no_env_has_it(tmp_path):
    message = "--observability partial works with household, virtualhome and crafting, not tabletop"
    with pytest.raises(UsageError, match=message):
        tasks.run_table(
            ["tabletop"], ["static"], ["clmasp"], 1, 1, 0, results=tmp_path, observability=["partial"]
        )


def test_a_terminal_sees_cells_done_left_and_the_time_left(tmp_path, monkeypatch):
    import io

    from rich.console import Console

    from nesyc_cli import console

    screen = io.StringIO()
    monkeypatch.setattr(console, "err", Console(file=screen, force_terminal=True, width=100))
    cells = [Cell("toy", {"x": x}) for x in (1, 2, 3)]
    run_sweep(cells[:1], lambda p: {"y": p["x"]}, tmp_path)
    monkeypatch.setattr(console, "show_progress", lambda: False)
    run_sweep(cells, lambda p: {"y": p["x"]}, tmp_path / "quiet")
    assert screen.getvalue() == ""
    monkeypatch.setattr(console, "show_progress", lambda: True)
    run_sweep(cells, lambda p: {"y": p["x"]}, tmp_path)
    drawn = screen.getvalue()
    assert "toy cells" in drawn and "1/3" in drawn and "2 left, ETA" in drawn
    assert "3/3" in drawn and "0 left" in drawn
