"""The paper's experiments as `nesyc bench NAME` at small size, and the report page in a real browser."""

import json
import shutil
import subprocess

import numpy as np
import pytest
from typer.testing import CliRunner

from nesyc_cli import asp
from nesyc_cli.bench.robustness import expert_rules_of_quality
from nesyc_cli.cli import app
from nesyc_cli.envs.ground_truth import expert_rules
from nesyc_cli.formats.records import read_episodes


@pytest.fixture(scope="module")
def results(tmp_path_factory):
    """One results folder that the experiments below fill, as a researcher's would be."""
    return tmp_path_factory.mktemp("results")


def _invoke(*args):
    result = CliRunner().invoke(app, list(args))
    assert result.exit_code == 0, result.stderr
    return result


def _texts(program_text):
    return {r.text for r in asp.load_rules(program_text).rules}


def test_imperfect_expert_knows_only_the_actions_its_seed_set_shows():
    true = asp.load_rules(expert_rules("crafting", "static", 0)).rules
    imperfect = asp.load_rules(expert_rules_of_quality("crafting", "imperfect", 0)).rules
    shown = {
        s.action_atom.split("(")[0]
        for e in read_episodes("experiences/crafting_imperfect.jsonl")
        for s in e.trajectory
        if s.affordance
    }
    assert {r.action for r in imperfect} == shown == {"equip", "move", "pick"}
    assert {r.text for r in imperfect} == {r.text for r in true if r.action in shown}
    assert len(imperfect) < len(true)


def test_noisy_expert_misses_the_share_of_rules_its_seed_set_has_wrong_labels():
    true = _texts(expert_rules("crafting", "static", 0))
    noisy = [_texts(expert_rules_of_quality("crafting", "noisy", s)) for s in (0, 0, 1)]
    assert noisy[0] == noisy[1] != noisy[2]
    for rules in noisy:
        assert rules < true and len(true) - len(rules) == round(0.1 * len(true))


def test_bench_robustness_lays_out_table_2_and_resumes(results):
    args = ["bench", "robustness", "--env", "crafting", "-m", "clmasp", "-n", "1", "--seeds", "1"]
    first = _invoke(*args, "--results", str(results), "-o", str(results / "rows.jsonl"))
    table = json.loads((results / "table2.json").read_text())
    assert table["paper"].startswith("Table 2")
    assert [(r["experiences"], r["method"], r["episodes"]) for r in table["rows"]] == [
        ("complete", "clmasp", 1),
        ("noisy", "clmasp", 1),
        ("imperfect", "clmasp", 1),
    ]
    assert "| clmasp |" in (results / "table2.md").read_text()
    assert (results / "table2.png").read_bytes()[:4] == b"\x89PNG"
    again = _invoke(*args, "--results", str(results))
    assert json.loads((results / "table2.json").read_text()) == table
    runs = [json.loads(line) for line in (results / "runs.jsonl").read_text().splitlines()]
    assert [(r["computed"], r["skipped"]) for r in runs] == [(3, 0), (0, 3)]
    assert first.stdout == "" and again.stdout.count("\n") == 3


def _rows(results, name):
    table = json.loads((results / f"{name}.json").read_text())
    assert table["paper"] and (results / f"{name}.png").read_bytes()[:4] == b"\x89PNG"
    assert table["paper"] in (results / f"{name}.md").read_text()
    return table["rows"]


def test_bench_rule_quality_measures_the_first_and_the_final_step(results):
    _invoke("bench", "rule-quality", "--env", "crafting", "-n", "1", "--results", str(results))
    first, final = _rows(results, "rule_quality")
    assert (first["step"], first["rounds"], final["step"]) == ("first", 1, "final")
    for row in (first, final):
        h = row["held_out"]
        assert h["tp"] + h["fn"] > 0 and h["tn"] + h["fp"] > 0
        assert h["f1"] == round(100 * 2 * h["tp"] / (2 * h["tp"] + h["fp"] + h["fn"]), 1)
        assert 0 < row["f1"]["matched"] <= row["f1"]["reference"]
        assert row["run"]["episodes"] == 1 and 0 <= row["run"]["sr"] <= 100


def test_bench_categories_reuses_the_rule_quality_cells(results):
    result = _invoke("bench", "categories", "--env", "crafting", "-n", "1", "--results", str(results))
    assert "cells: 0 run, 2 kept from before" in result.stderr
    for row in _rows(results, "categories"):
        per = row["f1_by_category"]
        assert set(per) == {"attribute", "status", "spatiality"}
        assert all(0 <= c["matched"] <= c["reference"] for c in per.values())
    assert "| Attribute | Status | Spatiality |" in (results / "categories.md").read_text()


def test_every_true_rule_but_pure_comparisons_has_a_category():
    from nesyc_cli.bench.rule_quality import predicate_categories, rule_categories
    from nesyc_cli.logic.rules import parse_rule

    for env in ("household", "virtualhome", "crafting"):
        categories = predicate_categories(env)
        for rule in asp.load_rules(expert_rules(env, "static", 0)).rules:
            if not rule_categories(rule, categories):
                assert all(literal.is_comparison for literal in parse_rule(rule.text).conditions), rule.text


def test_bench_ablations_label_repair_helps_on_noisy_labels(results):
    args = ["bench", "ablations", "--env", "crafting", "-n", "0", "--results", str(results)]
    _invoke(*args, "--experiences", "complete", "--experiences", "noisy")
    rows = {(r["experiences"], r["ablation"]): r for r in _rows(results, "ablations")}
    assert len(rows) == 8
    repaired, trusted = rows[("noisy", "nesyc")], rows[("noisy", "w/o label repair")]
    assert repaired["held_out"]["f1"] > trusted["held_out"]["f1"]
    assert repaired["f1"]["f1"] > trusted["f1"]["f1"]
    assert rows[("complete", "safe bias")]["rules"] > rows[("complete", "nesyc")]["rules"]


def test_bench_scaling_learns_better_rules_from_more_examples(results):
    args = ["bench", "scaling", "--env", "crafting", "--examples", "20", "--examples", "80", "--no-planning"]
    _invoke(*args, "--examples", "1000", "--examples", "2000", "--results", str(results))
    small, large, whole = _rows(results, "scaling")  # past the set's 87 examples, one row of them all
    assert (small["examples"], large["examples"], whole["examples"]) == (20, 80, 87)
    assert large["f1"]["f1"] > small["f1"]["f1"] and small["induction_cpu_seconds"] > 0
    # timed as `bench speed --only scale` times: a fresh `nesyc induce` per size, with its own peak memory
    assert all(10 < r["peak_mb"] < 150 for r in (small, large, whole))
    assert isinstance(whole["exponent"], float) and small["exponent"] == whole["exponent"]
    assert f"examples^k with k crafting {whole['exponent']}." in (results / "scaling.md").read_text()


def test_bench_scaling_draws_the_planning_curves_of_each_planner(tmp_path):
    from nesyc_cli.bench import PLANNING_DOMAINS
    from nesyc_cli.bench.problems import SUITE

    assert PLANNING_DOMAINS == tuple(SUITE)
    args = ["bench", "scaling", "--env", "crafting", "--examples", "20", "--results", str(tmp_path)]
    _invoke(*args, "--planning-domain", "gripper", "--plan-timeout", "3")
    rows = _rows(tmp_path, "planning_scaling")
    planners = {r["planner"] for r in rows}
    assert {"nesyc", "pyperplan"} <= planners and {r["domain"] for r in rows} == {"gripper"}
    by = {(r["size"], r["planner"]): r for r in rows}
    for size in (
        "balls=2",
        "balls=4",
        "balls=6",
    ):  # the symmetry reduction solves gripper 6 in well under 3 s
        ours = by[(size, "nesyc")]
        assert ours["status"] == "found" and ours["optimal"] and ours["cpu_s"] > 0
        assert all(
            by[(size, p)]["length"] == ours["length"] for p in planners if by[(size, p)]["status"] == "found"
        )
    assert [by[(s, "nesyc")]["objects"] for s in ("balls=2", "balls=4")] == [6, 8]
    markdown = (tmp_path / "planning_scaling.md").read_text()
    assert "| domain | size | objects | nesyc | pyperplan |" in markdown and "nesyc solved " in markdown


def test_bench_phases_carries_rules_across_drifting_phases(results):
    from nesyc_cli.bench.phases import phase_shifts

    args = ["bench", "phases", "--env", "crafting", "--phases", "2", "-n", "1", "--zero-shot", "1"]
    _invoke(*args, "--held-out", "2", "--results", str(results))
    first, second = _rows(results, "phases")
    assert (first["shift"], second["shift"]) == tuple(phase_shifts("crafting", 2)) and first["shift"] is None
    assert first["delta"] is None and second["delta"] is not None
    folder = results / "phases" / "crafting"
    old, new = (asp.load_rule_file(str(folder / f"phase_{k}.lp")) for k in (1, 2))
    from nesyc_cli.compare.diff import diff, render

    assert (folder / "phase_2.diff").read_text() == render(diff(old, new))
    assert second["rules"] == len(new.of_kind(asp.PRECONDITION, asp.ADD, asp.DELETE))
    assert 0 < second["f1"]["matched"] <= second["f1"]["reference"]


CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")


def _chromium(*args, profile):
    return subprocess.run(
        [CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
         f"--user-data-dir={profile}", "--enable-logging=stderr", "--v=0", *args],
        capture_output=True, text=True, timeout=180, check=True,
    )  # fmt: skip


def _render_folder(tmp_path):
    from nesyc_cli.envs.tabletop.render import contact_sheet

    folder = tmp_path / "renders" / "episode_0000"
    folder.mkdir(parents=True)
    frames = [np.full((40, 60, 3), shade, dtype=np.uint8) for shade in (40, 160)]
    for i, frame in enumerate(frames, 1):
        import matplotlib.image

        matplotlib.image.imsave(folder / f"step_{i:03d}.png", frame)
    contact_sheet(frames, ["start", "pick"], folder / "contact_sheet.png")
    return tmp_path / "renders"


def test_the_report_opens_offline_in_chromium(results, tmp_path):
    if not list(results.glob("*.md")):
        test_bench_robustness_lays_out_table_2_and_resumes(results)
    (results / "phases").mkdir(exist_ok=True)
    (results / "phases" / "crafting_2.diff").write_text(
        "- :- action(pick(A,O,L),T), not holds(at(O,L),T).  % old\n+ holds(x(O),T+1) :- action(pick(A,O,L),T).\n"
    )  # a diff of known text, to check its highlighting
    page = tmp_path / "report.html"
    _invoke("report", str(results), "--render", str(_render_folder(tmp_path)), "-o", str(page))
    text = page.read_text()
    assert "http://" not in text and "https://" not in text  # nothing fetched: it opens offline
    assert '<span class="del">- <span class="k">:-</span> <span class="p">action</span>' in text
    assert text.count("data:image/gif;base64,") == 1  # made from the step pictures
    assert text.count("data:image/png;base64,") == 1 + len(list(results.glob("*.png")))
    if CHROMIUM is None:
        pytest.skip("chromium is not installed (apt-get install -y chromium); the page was not opened")
    shot = tmp_path / "shot.png"
    loaded = _chromium(
        f"--screenshot={shot}", "--window-size=1200,2400", page.as_uri(), profile=tmp_path / "p"
    )
    assert "CONSOLE" not in loaded.stderr, loaded.stderr  # no error, nor any message, in the console
    pixels = __import__("matplotlib.image").image.imread(shot)[..., :3]
    assert (pixels < 0.5).mean() > 0.01  # text, tables and plots were drawn: not a blank page
    dom = _chromium("--dump-dom", page.as_uri(), profile=tmp_path / "p").stdout
    tables, images = text.count("<table>"), text.count("<img ")
    assert tables >= 2 and images >= 3
    assert f'data-rendered="tables={tables} images={images} broken=0"' in dom
    assert dom.count("<table>") == tables and "crafting_2.diff" in dom
