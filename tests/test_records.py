import json

import pytest

from nesyc_cli.errors import InputError, OutputError
from nesyc_cli.formats.records import read_episodes, read_examples, write_output
from tests.conftest import GOLDEN


def test_reads_both_experience_layouts():
    episodes = read_episodes(str(GOLDEN / "experiences.jsonl"))
    assert [len(e.trajectory) for e in episodes] == [2, 1]
    paper = episodes[1]
    assert paper.trajectory[0].affordance is True
    assert paper.trajectory[0].action_atom == "open(fridge_1)"
    assert episodes[0].trajectory[1].affordance is False
    assert episodes[0].line == 1 and paper.line == 2


def test_examples_round_trip():
    examples = read_examples(str(GOLDEN / "examples.jsonl"))
    lines = (GOLDEN / "examples.jsonl").read_text().splitlines()
    assert [json.loads(line) for line in lines] == [e.to_json() for e in examples]


@pytest.mark.parametrize(
    "line, message",
    [
        (
            '{"id": "a", "label": 1, "action": "p(a)", "state": [',
            "bad.jsonl:2: invalid JSON: Expecting value (column 53)",
        ),
        ('{"id": "a", "action": "p(a)", "state": []}', 'bad.jsonl:2: missing field "label"'),
        ('{"id": "a", "label": 1, "action": "p(a)"}', 'bad.jsonl:2: missing field "state"'),
        (
            '{"id": "a", "label": 1, "action": "p(a)", "state": "at(a,b)"}',
            'bad.jsonl:2: field "state" must be an array, got string',
        ),
        (
            '{"id": "a", "label": 2, "action": "p(a)", "state": []}',
            'bad.jsonl:2: unknown label 2: use 1/0, true/false or "true"/"false"',
        ),
        (
            '{"id": "a", "label": 1, "action": "p(a", "state": []}',
            "bad.jsonl:2: field \"action\": unexpected end of atom 'p(a'",
        ),
        (
            '{"id": "a", "label": 1, "action": "p(a)", "state": [], "source": "X"}',
            'bad.jsonl:2: field "source" must be "T" or "M", got "X"',
        ),
        ("[1, 2]", "bad.jsonl:2: expected a JSON object, got array"),
    ],
)
def test_bad_example_lines_name_file_and_line(tmp_path, line, message):
    good = '{"id": "g", "label": 0, "action": "p(a)", "state": []}'
    path = tmp_path / "bad.jsonl"
    path.write_text(good + "\n" + line + "\n")
    with pytest.raises(InputError) as info:
        read_examples(str(path))
    assert str(info.value).replace(str(tmp_path) + "/", "") == message


def test_empty_file_is_an_error(tmp_path):
    path = tmp_path / "empty.jsonl"
    path.write_text("\n\n")
    with pytest.raises(InputError, match="empty.jsonl: empty file: expected one JSON object per line"):
        read_examples(str(path))


def test_bad_trajectory_step_is_located(tmp_path):
    path = tmp_path / "exp.jsonl"
    path.write_text(
        json.dumps({"episode": "e", "trajectory": [{"action": "go", "affordance": "maybe"}]}) + "\n"
    )
    with pytest.raises(InputError) as info:
        read_episodes(str(path))
    assert str(info.value).endswith(
        'exp.jsonl:1: trajectory step 0: unknown affordance "maybe": use 1/0, true/false or "true"/"false"'
    )


def test_atomic_write_keeps_old_file_on_failure(tmp_path):
    target = tmp_path / "out.lp"
    target.write_text("old\n")
    write_output(str(target), "new\n")
    assert target.read_text() == "new\n"
    with pytest.raises(OutputError, match="directory .* does not exist"):
        write_output(str(tmp_path / "missing" / "x.lp"), "x")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.lp"]
