"""A batch over a suite: paired starts in every world, one resumable folder, per-world and
per-kind figures with the ratio to the oracle (checked against the trial rows)."""

import json
import shutil
import statistics

import numpy as np
import pytest

from ffs_bullet.cli import main
from ffs_bullet.errors import InputError
from ffs_bullet.experiments.batch import SuiteBatch, run_batch
from ffs_bullet.experiments.metrics import figures, p90, ratios, summarize
from ffs_bullet.experiments.suite_study import write_suite_study
from ffs_bullet.experiments.trial import Budget, TrialSettings
from ffs_bullet.sim.scene import SimConfig
from ffs_bullet.worldgen.suite import SUITES_DIR, load_suite

QUICK = TrialSettings(sim=SimConfig(physics_hz=60, control_hz=20), budget=Budget(travel_factor=1.3, min_travel=4.0))
SUITE = """name: small
worlds:
  - {world: mine.yaml, sources: [A]}
  - {generate: {kind: hallway, seed: 1}, sources: [A, B]}
"""


def make_suite(tmp_path):
    shutil.copy(SUITES_DIR.parent / "corridor.yaml", tmp_path / "mine.yaml")
    (tmp_path / "small.yaml").write_text(SUITE)
    return load_suite(tmp_path / "small.yaml", tmp_path / "out" / "worlds")


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("suite")
    batch = SuiteBatch(suite=make_suite(tmp), controllers=("oracle", "chemotaxis"), trials=2, seed=4, settings=QUICK)
    run = run_batch(batch, tmp / "out", workers=2, progress=False)
    return tmp, batch, run, write_suite_study(tmp / "out", batch, run)


def test_every_world_source_and_start_once_with_paired_starts(study):
    tmp, batch, run, _ = study
    rows = [json.loads(line) for line in (tmp / "out" / "trials.jsonl").read_text().splitlines()]
    assert len(rows) == len(batch.plan()) == (1 + 2) * 2 * 2
    starts = {}
    for r in rows:
        starts.setdefault((r["world"], r["source"], r["trial"]), set()).add(tuple(r["start"]))
    assert set(starts) == {("corridor", "A", 0), ("corridor", "A", 1), ("hallway_1", "A", 0), ("hallway_1", "A", 1),
                           ("hallway_1", "B", 0), ("hallway_1", "B", 1)}
    assert all(len(s) == 1 for s in starts.values())  # the same start for both controllers
    again = run_batch(batch, tmp / "out", workers=1, progress=False)
    assert again.computed == 0 and again.skipped == len(rows)


def test_summary_keeps_the_batch_keys_and_adds_worlds_and_kinds(study):
    tmp, batch, run, summary = study
    for key in ("controllers", "world", "sources", "trials_per_source", "seed", "trials", "computed", "skipped",
                "out", "elapsed_s", "trials_per_min", "trial_wall_s_mean"):
        assert key in summary
    assert summary["sources"] == ["corridor/A", "hallway_1/A", "hallway_1/B"]
    assert set(summary["worlds"]) == {"corridor", "hallway_1"} and set(summary["kinds"]) == {"file", "hallway"}
    rows = run.rows
    for world, w in summary["worlds"].items():
        mine = [r for r in rows if r["world"] == world]
        oracle = {(r["source"], r["trial"]): r["cost_indicator"] for r in mine
                  if r["controller"] == "oracle" and r["success"]}
        chem = [r for r in mine if r["controller"] == "chemotaxis"]
        expect = statistics.median(r["cost_indicator"] / oracle[r["source"], r["trial"]] if r["success"] else 10.0
                                   for r in chem if (r["source"], r["trial"]) in oracle)
        f = w["controllers"]["chemotaxis"]
        assert f["ci_ratio_oracle_median"] == pytest.approx(expect)
        assert f["trials"] == len(chem) and f["success_rate"] == sum(r["success"] for r in chem) / len(chem)
        assert w["controllers"]["oracle"]["ci_ratio_oracle_median"] == 1.0
    assert summary["controllers"]["chemotaxis"]["trials"] == 6
    assert summary["kinds"]["hallway"]["controllers"]["chemotaxis"]["trials"] == 4
    names = {"summary.json", "ratio_by_kind.png", "histogram.png", "table.md", "table.csv"}
    assert set(summary["files"]) == names
    for name in names:
        assert (tmp / "out" / name).stat().st_size > 0 and summary["files"][name] == str((tmp / "out" / name).resolve())
    assert "| hallway | chemotaxis |" in (tmp / "out" / "table.md").read_text()


def test_a_changed_world_file_is_refused_on_rerun(study, tmp_path):
    tmp, batch, _, _ = study
    out = tmp_path / "copy"
    shutil.copytree(tmp / "out", out)
    (tmp / "mine.yaml").write_text((tmp / "mine.yaml").read_text().replace("A straight", "A plain"))
    changed = SuiteBatch(suite=load_suite(tmp / "small.yaml", out / "worlds"), controllers=batch.controllers,
                         trials=batch.trials, seed=batch.seed, settings=QUICK)
    with pytest.raises(InputError, match="digest"):
        run_batch(changed, out, workers=1, progress=False)


def test_ratio_and_p90_figures_by_hand():
    rows = [{"world": "w", "source": "A", "trial": t, "controller": c, "success": True, "cost_indicator": ci}
            for t, (a, b) in enumerate([(1.0, 2.0), (2.0, 3.0), (1.5, 6.0)]) for c, ci in (("oracle", a), ("x", b))]
    rows.append({"world": "w", "source": "A", "trial": 9, "controller": "x", "success": False, "cost_indicator": 60.0})
    rows.append({"world": "v", "source": "A", "trial": 0, "controller": "x", "success": False, "cost_indicator": None})
    x = [r for r in rows if r["controller"] == "x"]
    assert ratios(x, [r for r in rows if r["controller"] == "oracle"]) == [1.5, 2.0, 4.0]  # unpaired rows left out
    s = summarize(rows, ["oracle", "x"])["x"]
    assert s["ci_ratio_oracle_median"] == 2.0 and s["ci_ratio_oracle_pairs"] == 3
    assert s["ci_ratio_oracle_p90"] == pytest.approx(np.percentile([1.5, 2.0, 4.0], 90))
    assert s["cost_indicator_p90"] == pytest.approx(np.percentile([2.0, 3.0, 6.0], 90))  # successes only
    assert p90([]) is None and p90([3.0]) == 3.0
    assert "ci_ratio_oracle_median" not in summarize(rows, ["x"])["x"]  # no oracle in the batch
    assert figures(x)["trials"] == 5


def test_cli_suite_errors(capsys, tmp_path):
    assert main(["batch", "--suite", "papre", "--out", str(tmp_path)]) == 2
    assert "unknown suite 'papre' (did you mean 'paper'?)" in capsys.readouterr().err
    assert main(["batch", "--suite", "paper", "--world", "office", "--out", str(tmp_path)]) == 2
    assert "leave --world and --source out" in capsys.readouterr().err


def test_cli_suite_batch_says_where_it_wrote_its_files(capsys, tmp_path):
    shutil.copy(SUITES_DIR.parent / "corridor.yaml", tmp_path / "mine.yaml")
    (tmp_path / "one.yaml").write_text("name: one\nworlds:\n  - {world: mine.yaml, sources: [A]}\n")
    out = tmp_path / "out"
    assert main(["batch", "--suite", str(tmp_path / "one.yaml"), "--controllers", "oracle", "--trials", "1",
                 "--workers", "1", "--physics-hz", "60", "--out", str(out), "--no-progress"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[-3:] == [f"summary: {out.resolve() / 'summary.json'}",
                          f"tables: {out.resolve() / 'table.md'}, {out.resolve() / 'table.csv'}",
                          f"histogram: {out.resolve() / 'histogram.png'}"]
