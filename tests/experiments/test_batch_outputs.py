"""Batch folders: the world is known by its content, more trials extend a batch, and the tables
fit the world (the paper's columns only on its hallway)."""

import json
import shutil
from pathlib import Path

import pytest

from ffs_bullet import WORLDS_DIR
from ffs_bullet.cli import main
from ffs_bullet.errors import InputError
from ffs_bullet.experiments.batch import Batch, run_batch
from ffs_bullet.experiments.files import csv_text
from ffs_bullet.experiments.metrics import summarize
from ffs_bullet.experiments.study import markdown, table_rows, write_study
from ffs_bullet.experiments.trial import Budget, TrialSettings
from ffs_bullet.sim.scene import SimConfig

QUICK = TrialSettings(sim=SimConfig(physics_hz=60, control_hz=20), budget=Budget(travel_factor=1.3, min_travel=4.0))


def batch(world, trials=2, controllers=("oracle",)):
    return Batch(world=str(world), controllers=controllers, sources=("A",), trials=trials, seed=2, settings=QUICK)


def test_the_same_world_by_name_path_or_copy_is_one_batch_and_more_trials_extend_it(tmp_path, monkeypatch):
    out = tmp_path / "out"
    first = run_batch(batch("corridor"), out, workers=1, progress=False)
    assert first.computed == 2
    copy = tmp_path / "elsewhere" / "my_corridor.yaml"
    copy.parent.mkdir()
    shutil.copy(WORLDS_DIR / "corridor.yaml", copy)
    monkeypatch.chdir(copy.parent)
    again = run_batch(batch("my_corridor.yaml"), out, workers=1, progress=False)
    assert again.computed == 0 and again.rows == first.rows
    more = run_batch(batch(WORLDS_DIR / "corridor.yaml", trials=3), out, workers=1, progress=False)
    assert more.computed == 1 and more.skipped == 2 and more.rows[:2] == first.rows
    assert [r["trial"] for r in more.rows] == [0, 1, 2]
    assert len((out / "trials.jsonl").read_text().splitlines()) == 3
    assert json.loads((out / "batch.json").read_text())["trials"] == 3
    fewer = run_batch(batch("corridor", trials=1), out, workers=1, progress=False)
    assert fewer.computed == 0 and fewer.rows == first.rows[:1]


def test_another_floor_plan_in_the_same_folder_is_refused(tmp_path):
    out = tmp_path / "out"
    run_batch(batch("corridor", trials=1), out, workers=1, progress=False)
    moved = tmp_path / "moved.yaml"
    moved.write_text((WORLDS_DIR / "corridor.yaml").read_text().replace("position: [26.0, 1.0]",
                                                                         "position: [25.0, 1.0]"))
    assert moved.read_text() != (WORLDS_DIR / "corridor.yaml").read_text()
    with pytest.raises(InputError, match=r"world: another floor plan"):
        run_batch(batch(moved, trials=1), out, workers=1, progress=False)


@pytest.mark.parametrize("world, hallway", [("corridor", False), ("steinman6", True)])
def test_the_paper_columns_appear_only_on_the_papers_hallway(tmp_path, world, hallway):
    b = batch(world, trials=1)
    summary = write_study(tmp_path, b, run_batch(b, tmp_path, workers=1, progress=False))
    table = (tmp_path / "table.md").read_text()
    header = (tmp_path / "table.csv").read_text().splitlines()[0].split(",")
    assert table.startswith("Hallway study (paper Fig. 11) on steinman6" if hallway else "Batch on corridor")
    assert ("paper" in table) == hallway and ("paper_share_1_5" in header) == hallway
    assert header[:3] == ["controller", "trials", "success_rate"]
    for name, path in summary["files"].items():
        assert Path(path) == (tmp_path / name).resolve() and Path(path).stat().st_size > 0


def test_batch_says_where_it_wrote_its_files(tmp_path, capsys):
    assert main(["batch", "--world", "corridor", "--controllers", "oracle", "--trials", "1", "--workers", "1",
                 "--physics-hz", "60", "--out", str(tmp_path), "--no-progress"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[-3] == f"summary: {tmp_path.resolve() / 'summary.json'}"
    assert lines[-2] == f"tables: {tmp_path.resolve() / 'table.md'}, {tmp_path.resolve() / 'table.csv'}"
    assert lines[-1] == f"histogram: {tmp_path.resolve() / 'histogram.png'}"


def test_the_table_says_cost_indicator_in_full_scores_a_give_up_as_failed_and_ends_with_its_legend():
    rows = [{"world": "w", "source": "A", "trial": t, "controller": c, "success": c == "oracle",
             "reason": "success" if c == "oracle" else "gave_up", "cost_indicator": 1.0 + 0.1 * t,
             "path_length_m": 10.0, "geodesic_m": 10.0} for c in ("giveup", "oracle") for t in range(2)]
    figures = summarize(rows, ["giveup", "oracle"], ["A"], ratio_penalty=7.0)
    summary = {"controllers": figures, "world": "w", "sources": ["A"], "trials_per_source": 2, "seed": 0,
               "ratio_penalty": 7.0}
    table = table_rows(figures)
    text = markdown(summary, table)
    assert "CI" not in text and "| median cost indicator |" in text
    assert "| giveup | 2 | 0 % [0 %, 0 %] | — | — | 0.00 | 7.00 [7.00, 7.00] | 0 % | 0/2 | 2/2 |" in text
    assert "| oracle (privileged) | 2 | 100 % [100 %, 100 %] | 1.05 [1.00, 1.10] | 1.05 | 1.00 | 1.00 [1.00, 1.00] |" \
        in text
    legend = text.split("\n\n")[-1]
    assert "over the successful trials only" in legend and "a failed trial counts at 7" in legend
    assert "SPL" in legend and "In [1, 5]" in legend and "straight run" in legend
    assert "Privileged: a reference handed what a robot cannot know" in legend
    assert [r["privileged"] for r in table] == [False, True]
    assert {"success_rate_ci95_low", "cost_indicator_median_ci95_high", "spl"} <= set(csv_text(table).split("\n")[0]
                                                                                     .split(","))


def test_a_ratio_penalty_below_1_is_refused_before_any_file_is_written(tmp_path, capsys):
    out = tmp_path / "never"
    assert main(["batch", "--world", "corridor", "--controllers", "oracle", "--ratio-penalty", "0.5",
                 "--out", str(out)]) == 2
    assert "--ratio-penalty" in capsys.readouterr().err and not out.exists()
