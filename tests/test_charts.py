"""The shared table and chart helpers of the experiments (bench/charts.py)."""

from nesyc_cli.bench.charts import bar_chart, markdown_table, mean_std, method_grid, sr_panels


def test_markdown_table_writes_header_rule_and_cells():
    assert markdown_table(["Method", "SR"], [["nesyc", 80.0], ["clmasp", "-"]]) == [
        "| Method | SR |",
        "|---|---|",
        "| nesyc | 80.0 |",
        "| clmasp | - |",
    ]


def test_mean_std_marks_cells_that_were_not_run():
    assert mean_std({"sr": {"mean": 66.666, "std": 4.71}}, "sr") == "66.7 ± 4.7"
    assert mean_std(None, "sr") == "-"


def test_method_grid_keeps_first_seen_method_order():
    rows = [{"method": "b", "x": 1}, {"method": "a", "x": 2}, {"method": "b", "x": 3}]
    grid = method_grid(rows, ["sum"], lambda mine, _: [str(sum(r["x"] for r in mine))])
    assert grid == [["b", "4"], ["a", "2"]]


def test_charts_are_the_same_bytes_for_the_same_rows(tmp_path):
    rows = [
        {"method": m, "setting": s, "sr": {"mean": v, "std": 1.0}}
        for m, s, v in [("nesyc", "static", 90.0), ("nesyc", "high", 80.0), ("clmasp", "static", 100.0)]
    ]
    for name in ("a", "b"):
        sr_panels({"household": rows}, "setting", tmp_path / f"{name}.png")
        bar_chart(tmp_path / f"bars_{name}.png", ["x", "y"], {"F1": [50.0, 75.0]}, "%")
    assert (tmp_path / "a.png").read_bytes() == (tmp_path / "b.png").read_bytes()
    assert (tmp_path / "bars_a.png").read_bytes() == (tmp_path / "bars_b.png").read_bytes()
    assert (tmp_path / "a.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert b"Software" not in (tmp_path / "a.png").read_bytes()
