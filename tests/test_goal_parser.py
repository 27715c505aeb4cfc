"""Unseen phrasings: the paraphrase banks, the slot-filling goal parser, and its accuracy on held-out phrasings."""

from __future__ import annotations

import json
import re

import pytest
from typer.testing import CliRunner

from nesyc_cli.bench.goal_parse import accuracy, cases
from nesyc_cli.cli import app
from nesyc_cli.envs import load_templates, make_env
from nesyc_cli.errors import InputError
from nesyc_cli.llm import Client, LLMConfig
from nesyc_cli.paraphrases import PhraseBank, load_bank, read_bank
from nesyc_cli.parsers import parse_instruction
from nesyc_cli.parsers.goal_parser import GoalParser, goal_parser
from nesyc_cli.templates import TemplateSet

ENVS = ["household", "virtualhome", "crafting"]
SLOT = re.compile(r"\{(\w+)\}")
KITCHEN = [
    "receptacle(countertop_1)",
    "receptacle(fridge_1)",
    "can_cool(fridge_1)",
    "receptacle(microwave_1)",
    "can_heat(microwave_1)",
    "object(apple_1)",
    "pickupable(apple_1)",
    "heatable(apple_1)",
    "coolable(apple_1)",
    "object(mug_1)",
    "object(mug_2)",
    "pickupable(mug_1)",
    "pickupable(mug_2)",
    "cleanable(mug_1)",
    "cleanable(mug_2)",
    "at(apple_1,countertop_1)",
]


@pytest.mark.parametrize("env", ENVS)
def test_each_task_type_has_ten_phrasings_with_its_slots_and_a_held_out_part(env):
    bank = load_bank(env)
    tasks = make_env(env).unwrapped.world.config["tasks"]
    templates = {t.pattern for t in load_templates(env).instructions}
    assert set(bank.tasks) == set(tasks)
    for name, task in tasks.items():
        train, held_out = bank.part(name, "train"), bank.part(name, "held_out")
        assert len(train) + len(held_out) >= 10 and len(held_out) >= 5, name
        slots = {s for g in task["goal"] for s in SLOT.findall(g)}
        for phrasing in train + held_out:
            assert set(SLOT.findall(phrasing)) == slots, phrasing
        assert not set(held_out) & (set(train) | templates), name


@pytest.mark.parametrize("env", ENVS)
def test_held_out_phrasings_parse_to_their_goals(env):
    result = accuracy(env, scenes=10)
    held_out, train = result["held_out"], result["train"]
    assert held_out["total"] >= 200 and train["total"] >= 100
    assert held_out["accuracy"] >= 0.95, held_out["misread"]
    assert train["accuracy"] >= 0.95, train["misread"]


@pytest.mark.parametrize("env", ENVS)
def test_templates_alone_read_none_of_the_held_out_phrasings(env):
    """The accuracy above is slot filling's: no instruction template enumerates a held-out phrasing."""
    templates = load_templates(env)
    held_out = [(text, known, goal) for part, text, known, goal in cases(env, scenes=3) if part == "held_out"]
    assert held_out
    assert all(templates.parse_instruction(text, known) != goal for text, known, goal in held_out)


@pytest.mark.parametrize("env", ENVS)
def test_low_and_high_say_held_out_phrasings_and_static_the_templates(env):
    bank = load_bank(env)
    templates = load_templates(env)
    for setting in ("static", "low", "high"):
        environment = make_env(env, setting)
        for seed in range(4):
            _, info = environment.reset(seed=seed)
            known = info["facts"] + info["statics"]
            by_template = templates.parse_instruction(info["instruction"], known)
            assert (by_template == info["goal"]) == (setting == "static"), info["instruction"]
            patterns = bank.part(info["task_type"], "held_out")
            said = any(_says(p, info["instruction"]) for p in patterns)
            assert said == (setting != "static"), info["instruction"]
            assert parse_instruction(info["instruction"], env, known) == info["goal"]


def _says(pattern: str, text: str) -> bool:
    parts = [re.escape(p) for p in SLOT.split(pattern)[::2]]
    return re.fullmatch(".+?".join(parts), text) is not None


def test_synonyms_cues_and_slot_constraints_choose_the_goal():
    def parse(text):
        return parse_instruction(text, "household", KITCHEN)

    assert parse("Microwave the apple and put it on the counter.") == [
        "at(apple_1,countertop_1)",
        "is_hot(apple_1)",
    ]
    assert parse("Could you leave a chilled apple in the refrigerator?") == [
        "at(apple_1,fridge_1)",
        "is_cool(apple_1)",
    ]
    assert parse("Give coffee cup 2 a scrub, then set it on the worktop.") == [
        "at(mug_2,countertop_1)",
        "is_clean(mug_2)",
    ]
    # a template matches with a name no constant has ("hot apple"); slot filling reads it instead
    assert parse("Put the hot apple in the fridge.") == ["at(apple_1,fridge_1)", "is_hot(apple_1)"]
    assert parse("Put the mug 1 and the mug 2 on the counter.") == [
        "at(mug_1,countertop_1)",
        "at(mug_2,countertop_1)",
    ]


def test_nothing_is_known_of_the_env_but_its_data():
    """A made-up world: its tasks, names and cues are all the parser has."""
    tasks = {
        "water_plant": {"goal": ["wet({p})"], "slots": {"p": {"where": ["plant({p})"]}}},
        "feed_pet": {"goal": ["fed({a})", "near({a},{b})"], "slots": {"a": {}, "b": {}}},
    }
    bank = PhraseBank(
        names={"cat": ["kitty"], "bowl": ["dish"]},
        cues={"wet": ["water", "sprinkle"], "fed": ["feed", "nourish"]},
    )
    parser = GoalParser(TemplateSet({}), tasks, bank)
    known = ["plant(fern_1)", "pet(cat_1)", "thing(bowl_1)"]
    assert parser.parse("Please sprinkle the fern.", known) == ["wet(fern_1)"]
    assert parser.parse("Nourish the kitty by its dish.", known) == ["fed(cat_1)", "near(cat_1,bowl_1)"]
    assert parser.parse("Sing a song.", known) is None


def test_an_instruction_no_task_fits_is_one_line_saying_what_to_do():
    result = CliRunner().invoke(app, ["parse", "--instruction", "Dance a jig.", "--env", "household"])
    assert result.exit_code == 1
    assert result.stderr == (
        "nesyc: error: no instruction template of env household matches 'Dance a jig.', nor does a task "
        "of the env fit its words; name the objects as the env does, or add words to the env's "
        "paraphrases.yaml\n"
    )


def test_parse_cli_reads_a_paraphrase_without_a_scene():
    text = "Could you chill the apple and leave it on the shelf?"
    result = CliRunner().invoke(app, ["parse", "--instruction", text, "--env", "household"])
    assert result.exit_code == 0, result.stderr
    assert json.loads(result.stdout)["goal"] == ["at(apple,shelf)", "is_cool(apple)"]


def test_bank_files_are_checked():
    with pytest.raises(InputError) as error:
        read_bank("cues:\n  on: [put]\n", "bank.yaml")
    assert str(error.value) == (
        "bank.yaml: cues: key True is not a name; quote it (YAML reads on/off/yes/no)"
    )
    with pytest.raises(InputError) as error:
        read_bank("words: {}\n", "bank.yaml")
    assert str(error.value) == "bank.yaml: unknown sections ['words']; use names, cues and tasks"
    with pytest.raises(InputError) as error:
        read_bank("tasks:\n  t: {test: [x]}\n", "bank.yaml")
    assert str(error.value) == "bank.yaml: task t: give its phrasings as lists under train and held_out"


def _scripted(tmp_path, *replies):
    path = tmp_path / "replies.jsonl"
    path.write_text("".join(json.dumps(r) + "\n" for r in replies))
    return Client(LLMConfig(model=f"scripted:{path}", cache_dir=tmp_path / "cache"))


def test_with_a_model_the_model_reads_the_goal(tmp_path):
    client = _scripted(tmp_path, "Sure:\n```asp\nis_cool(apple_1).\nat(apple_1,fridge_1).\n```", "no idea")
    text = "Put the apple in the fridge."  # a template would say at(apple_1,fridge_1) alone
    goal = parse_instruction(text, "household", KITCHEN, client=client)
    assert goal == ["at(apple_1,fridge_1)", "is_cool(apple_1)"]
    with pytest.raises(InputError) as error:
        goal_parser("household").parse(text, KITCHEN, client)
    assert str(error.value) == f"the model gave no goal atoms for {text!r}; try again or drop --llm"


def test_bench_goals_reports_accuracy_per_part(tmp_path):
    out = tmp_path / "goals.jsonl"
    args = ["bench", "goals", "--env", "crafting", "--scenes", "2", "-o", str(out)]
    result = CliRunner().invoke(app, args)
    assert result.exit_code == 0, result.stderr
    row = json.loads(out.read_text())
    assert row["env"] == "crafting" and row["parser"] == "offline"
    assert row["held_out"]["total"] == 2 * 6 * 7 and row["held_out"]["accuracy"] >= 0.95
    assert "crafting: goal parse held-out" in result.stderr
