"""Scenario sets over a suite: whole worlds held out, 'rest', suite sources by default."""

import pytest

from ffs_bullet import WORLDS_DIR
from ffs_bullet.errors import InputError
from ffs_bullet.experiments.tuning.scenarios import load_scenarios, parse_scenarios

SHIPPED = WORLDS_DIR / "scenarios" / "generated_unseen.yaml"


def suite_file(tmp_path):
    (tmp_path / "s.yaml").write_text("name: s\nsources: [A, B]\nworlds:\n  - steinman6\n  - office\n"
                                     "  - {generate: {kind: hallway, seed: 2}, sources: [C]}\n")
    return "s.yaml"


def parse(tmp_path, **doc):
    base = {"name": "t", "starts": 1, "suite": suite_file(tmp_path)}
    return parse_scenarios({**base, **doc}, "t.yaml", tmp_path, tmp_path / "worlds")


def test_named_worlds_take_the_suites_sources_and_rest_holds_out_whole_worlds(tmp_path):
    s = parse(tmp_path, tuning=["office", {"world": "steinman6", "sources": ["C"]}], heldout="rest")
    assert [x.label for x in s.tuning] == ["office/A", "office/B", "steinman6/C"]
    assert [x.label for x in s.heldout] == ["hallway_2/C"]  # steinman6 is named by tuning: not in the rest
    assert s.heldout[0].world == str((tmp_path / "worlds" / "hallway_2.yaml").resolve())
    s = parse(tmp_path, tuning="rest", heldout=["hallway_2"])
    assert {x.world_name for x in s.tuning} == {"steinman6", "office"} and len(s.tuning) == 4
    s = parse(tmp_path, tuning=["corridor"])  # a shipped world outside the suite: all its sources
    assert [x.label for x in s.tuning] == ["corridor/A", "corridor/B"]


@pytest.mark.parametrize("doc, message", [
    ({"tuning": "rest", "heldout": "rest"}, "heldout: at most one split can be 'rest'"),
    ({"tuning": ["office", "steinman6", "hallway_2"], "heldout": "rest"}, "heldout: 'rest' is empty"),
    ({"tuning": ["office"], "heldout": ["office"]}, r"heldout\[0\].sources\[0\]: scenario office/A is already in"),
    ({"suite": "nowhere.yaml", "tuning": ["office"]}, "suite: suite file not found"),
    ({"tuning": [{"world": "hallway_2", "sources": ["Q"]}]}, r"tuning\[0\].sources\[0\]: unknown source 'Q'"),
])
def test_errors_name_the_key(tmp_path, doc, message):
    with pytest.raises(InputError, match=r"^t.yaml: " + message):
        parse(tmp_path, **doc)


def test_rest_needs_a_suite_and_a_suite_needs_a_folder(tmp_path):
    with pytest.raises(InputError, match="'rest' means the suite's other worlds: name a suite"):
        parse_scenarios({"name": "t", "starts": 1, "tuning": ["office"], "heldout": "rest"}, "t.yaml", tmp_path)
    with pytest.raises(InputError, match="needs a folder for its generated worlds"):
        parse_scenarios({"name": "t", "starts": 1, "suite": suite_file(tmp_path), "tuning": ["office"]}, "t.yaml",
                        tmp_path)


def test_shipped_set_holds_out_whole_generated_worlds(tmp_path):
    s = load_scenarios(SHIPPED, tmp_path)
    tuned, held = {x.world_name for x in s.tuning}, {x.world_name for x in s.heldout}
    assert not tuned & held and len(tuned) == len(held) == 6
    for kind in ("hallway", "office", "hall"):
        assert sum(w.startswith(kind + "_") for w in held) == sum(w.startswith(kind + "_") for w in tuned) == 2
    assert len(s.heldout) == 18 and all(x.world.startswith(str(tmp_path)) for x in s.heldout)
