"""Worlds and sources drawn for episodes: deterministic per seed, a list or a suite."""

from pathlib import Path

import pytest

pytest.importorskip("gymnasium")

from ffs_bullet.envs import RadioSearchEnv  # noqa: E402
from ffs_bullet.envs.tasks import TaskPool  # noqa: E402
from ffs_bullet.errors import InputError  # noqa: E402
from ffs_bullet.world import WORLDS_DIR  # noqa: E402


def test_a_pool_draws_the_same_task_for_a_seed_and_covers_its_worlds_and_sources():
    pool = TaskPool(["corridor", "office", "steinman6"])
    draws = [pool.draw(seed, 0) for seed in range(60)]
    assert draws == [TaskPool(["corridor", "office", "steinman6"]).draw(seed, 0) for seed in range(60)]
    assert {w for w, _ in draws} == {"corridor", "office", "steinman6"}
    assert {s for w, s in draws if w == "steinman6"} == {"A", "B", "C"}
    assert pool.draw(3, 0) != pool.draw(3, 1) or pool.draw(3, 1) != pool.draw(3, 2)  # trials draw anew


def test_named_sources_restrict_the_draw_and_options_fix_it():
    pool = TaskPool(["steinman6", "office"], source=["A", "C"])
    assert {s for _, s in (pool.draw(seed, 0) for seed in range(40))} == {"A", "C"}
    assert pool.draw(5, 0, world="corridor", source="B") == ("corridor", "B")
    with pytest.raises(InputError, match=r"options\['world'\]: world 'corridor' has none of the sources C"):
        TaskPool("steinman6", source="C").draw(0, 0, world="corridor")


def test_a_single_world_and_source_leave_the_trial_alone():
    assert {TaskPool("steinman6", "B").draw(seed, trial) for seed in range(5) for trial in range(3)} == \
        {("steinman6", "B")}


def test_a_suite_file_lists_worlds_by_name_or_by_path_relative_to_it(tmp_path):
    (tmp_path / "room.yaml").write_text((WORLDS_DIR / "corridor.yaml").read_text().replace("name: corridor",
                                                                                           "name: room"))
    suite = tmp_path / "suite.yaml"
    suite.write_text("name: mine\nworlds: [room.yaml, office]\n")
    assert TaskPool(suite=suite).worlds == [str(tmp_path / "room.yaml"), "office"]
    env = RadioSearchEnv(suite=suite, source="A")
    names = {env.reset(seed=seed)[1]["world"] for seed in range(12)}
    assert names == {"room", "office"}
    env.close()


@pytest.mark.parametrize("text, message", [
    ("name: s\nworlds: []\n", r"suite.yaml: worlds: expected at least 1"),
    ("name: s\nwolds: [office]\n", r"suite.yaml: wolds: unknown key \(did you mean 'worlds'\?\)"),
    ("name: s\nworlds: [nowhere]\n", r"suite.yaml: worlds\[0\]\.world: unknown world 'nowhere'"),
    ("name: s\nworlds: [3]\n", r"suite.yaml: worlds\[0\]"),
])
def test_bad_suites_are_refused_naming_the_file_and_key(tmp_path, text, message):
    suite = tmp_path / "suite.yaml"
    suite.write_text(text)
    with pytest.raises(InputError, match=message):
        TaskPool(suite=suite)


def test_world_and_suite_together_are_refused():
    with pytest.raises(InputError, match="suite: give world or suite, not both"):
        TaskPool("office", suite="x.yaml")


def test_a_shipped_suite_by_name_gives_its_worlds_and_only_their_named_sources(tmp_path):
    paper = TaskPool(suite="paper")
    assert paper.worlds == ["steinman6"]
    assert {paper.draw(seed, 0)[1] for seed in range(30)} == {"A", "B", "C"}
    suite = tmp_path / "suite.yaml"
    suite.write_text("name: mine\nworlds:\n  - {world: steinman6, sources: [B]}\n"
                     "  - {generate: {kind: hall, seed: 2}}\n")
    pool = TaskPool(suite=suite)
    draws = {pool.draw(seed, 0) for seed in range(40)}
    assert {s for w, s in draws if w == "steinman6"} == {"B"}  # the suite names B alone there
    hall = next(w for w in pool.worlds if w != "steinman6")
    assert Path(hall).is_file() and {s for w, s in draws if w == hall} == set(pool.plan(hall).source_names)
    with pytest.raises(InputError, match=r"suite: unknown suite 'nosuch'"):
        TaskPool(suite="nosuch")
