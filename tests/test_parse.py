import json

import pytest

from nesyc_cli.cli import app
from nesyc_cli.templates import TemplateSet, to_constant
from tests.conftest import GOLDEN

TEMPLATES = str(GOLDEN / "templates.yaml")


def test_facts_backend_uses_structured_fields(runner):
    result = runner.invoke(app, ["parse", str(GOLDEN / "experiences.jsonl"), "--parser", "facts"])
    assert result.exit_code == 0, result.stderr
    rows = [json.loads(line) for line in result.stdout.splitlines()]
    assert [(r["id"], r["label"], r["action"]) for r in rows] == [
        ("household/static/0000#0", 1, "pick_up(mug_1,countertop_1)"),
        ("household/static/0000#1", 0, "put(mug_1,fridge_1)"),
        ("paper/0001#0", 1, "open(fridge_1)"),
    ]
    assert rows[0]["next_state"] == ["holding(mug_1)", "robot_at(countertop_1)"]
    assert "parsed 2 episodes into 3 examples (2 admissible, 1 failed)" in result.stderr


def test_template_backend_rebuilds_the_structured_state(runner):
    facts = runner.invoke(app, ["parse", str(GOLDEN / "experiences.jsonl"), "--parser", "facts"])
    text = runner.invoke(app, ["parse", str(GOLDEN / "experiences.jsonl"), "--env", TEMPLATES])
    assert text.exit_code == 0, text.stderr
    by_text = [json.loads(line) for line in text.stdout.splitlines()]
    by_facts = [json.loads(line) for line in facts.stdout.splitlines()]
    for t, f in zip(by_text, by_facts, strict=True):
        assert (t["action"], t["state"], t["next_state"], t["label"]) == (
            f["action"],
            f["state"],
            f["next_state"],
            f["label"],
        )
        assert t["statics"] == f["statics"]


def test_unmatched_sentence_is_reported(runner, tmp_path):
    episode = {
        "episode": "x",
        "initial_observation": "You are at the desk 1. A ghost floats by.",
        "trajectory": [
            {"action": "open desk 1", "affordance": True, "next_observation": "You open the desk 1."}
        ],
    }
    path = tmp_path / "exp.jsonl"
    path.write_text(json.dumps(episode) + "\n")
    result = runner.invoke(app, ["parse", str(path), "--env", TEMPLATES])
    assert result.exit_code == 1
    assert result.stderr == (
        f"nesyc: error: {path}:1: episode x: initial observation: no template matches "
        "'A ghost floats by.'; add one to the env's templates.yaml\n"
    )
    assert result.stdout == ""
    lenient = runner.invoke(app, ["parse", str(path), "--env", TEMPLATES, "--lenient"])
    assert lenient.exit_code == 0
    assert "warning: no template matches 'A ghost floats by.'" in lenient.stderr


def test_facts_backend_explains_missing_fields(runner, tmp_path):
    path = tmp_path / "exp.jsonl"
    path.write_text(json.dumps({"episode": "x", "trajectory": [{"action": "go", "affordance": True}]}) + "\n")
    result = runner.invoke(app, ["parse", str(path), "--parser", "facts"])
    assert result.stderr == (
        f'nesyc: error: {path}:1: episode x: trajectory step 0 has no "state"; use --parser '
        "template, or collect experiences with structured fields\n"
    )


def test_instruction_to_goal(runner):
    result = runner.invoke(
        app, ["parse", "--instruction", "Put the mug 1 in the fridge 1.", "--env", TEMPLATES]
    )
    assert result.exit_code == 0, result.stderr
    assert json.loads(result.stdout)["goal"] == ["at(mug_1,fridge_1)"]
    bad = runner.invoke(app, ["parse", "--instruction", "Dance.", "--env", TEMPLATES])
    assert bad.exit_code == 1
    assert "no instruction template of env" in bad.stderr and "matches 'Dance.'" in bad.stderr


def test_bare_names_resolve_to_the_unique_instance():
    templates = TemplateSet.load(TEMPLATES)
    known = ["at(tomato_1,fridge_1)", "at(mug_1,c_1)", "at(mug_2,c_1)"]
    assert templates.parse_instruction("Chill the tomato.", known) == ["is_cool(tomato_1)"]
    assert templates.parse_instruction("Chill the mug.", known) == ["is_cool(mug)"]


def test_actions_render_back_to_commands():
    templates = TemplateSet.load(TEMPLATES)
    assert templates.render_action("pick_up(mug_1,countertop_1)") == "take mug 1 from countertop 1"
    assert templates.parse_action("take mug 1 from countertop 1") == "pick_up(mug_1,countertop_1)"
    assert templates.render_action("fly(mug_1)") is None


@pytest.mark.parametrize(
    "text, constant", [("mug 1", "mug_1"), ("a Coffee Machine 2", "coffee_machine_2"), ("the apple", "apple")]
)
def test_names_become_constants(text, constant):
    assert to_constant(text) == constant


def test_list_sentences_expand(runner):
    templates = TemplateSet.load(TEMPLATES)
    parsed = templates.apply("On the desk 1, you see a pen 1, an apple 2, and a mug 3.", {"at(x_1,desk_1)"})
    assert parsed.state == {"at(pen_1,desk_1)", "at(apple_2,desk_1)", "at(mug_3,desk_1)"}


def test_llm_backend_reads_replies_with_prose_and_fences(runner, tmp_path):
    replies = tmp_path / "replies.jsonl"
    replies.write_text(
        "\n".join(
            json.dumps(r)
            for r in [  # one reply per episode, batched, as changes: prose around fences, a fence without a language
                "Sure! Here is the episode:\n```asp\n% observation 0\nrobot_at(countertop_1)\n"
                "at(mug_1,countertop_1)\nstatic openable(fridge_1)\n% action 1\npick_up(mug_1,countertop_1)\n"
                "% observation 1\nholding(mug_1)\n-at(mug_1,countertop_1)\n% action 2\nput(mug_1,fridge_1)\n"
                "% observation 2\n```\nThe mug is now held.",
                "```\n% observation 0\nrobot_at(fridge_1)\n% action 1\nopen(fridge_1)\n% observation 1\n"
                "opened(fridge_1)\n```",
            ]
        )
        + "\n"
    )
    llm = runner.invoke(
        app,
        [
            "parse",
            str(GOLDEN / "experiences.jsonl"),
            "--parser",
            "llm",
            "--env",
            TEMPLATES,
            "--llm",
            f"scripted:{replies}",
        ],
    )
    assert llm.exit_code == 0, llm.stderr
    facts = runner.invoke(app, ["parse", str(GOLDEN / "experiences.jsonl"), "--parser", "facts"])
    by_llm = [json.loads(line) for line in llm.stdout.splitlines()]
    by_facts = [json.loads(line) for line in facts.stdout.splitlines()]
    assert [(r["action"], r["state"], r["next_state"]) for r in by_llm] == [
        (r["action"], r["state"], r["next_state"]) for r in by_facts
    ]


def test_llm_backend_without_a_model_says_so(runner):
    result = runner.invoke(
        app, ["parse", str(GOLDEN / "experiences.jsonl"), "--parser", "llm", "--env", TEMPLATES]
    )
    assert result.stderr == "nesyc: error: the llm parser needs a model: pass --llm MODEL\n"
