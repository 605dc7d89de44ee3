import json
import os
import random
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from ffs_bullet.errors import InputError
from ffs_bullet.cli.batch import batch_params
from ffs_bullet.experiments.batch import Batch, run_batch, run_one
from ffs_bullet.experiments.metrics import figures
from ffs_bullet.experiments.study import write_study
from ffs_bullet.experiments.trial import Budget, TrialSettings
from ffs_bullet.sim.scene import SimConfig
from helpers import without_timing

#: Quick trials: 60 Hz physics, and the budget stops a search after 1.3 x its initial distance
#: (the oracle still succeeds where its path is no longer than that).
QUICK = TrialSettings(sim=SimConfig(physics_hz=60, control_hz=20), budget=Budget(travel_factor=1.3, min_travel=4.0))
CONTROLLERS = ("oracle", "gacrw", "tgs", "chemotaxis")


def reduced(trials=2, controllers=CONTROLLERS, seed=3, world="steinman6", sources=("A", "B", "C")):
    return Batch(world=world, controllers=controllers, sources=sources, trials=trials, seed=seed, settings=QUICK)


def lines(folder):
    return (Path(folder) / "trials.jsonl").read_text().splitlines()


@pytest.fixture(scope="module")
def uninterrupted(tmp_path_factory):
    out = tmp_path_factory.mktemp("whole")
    batch = reduced()
    run = run_batch(batch, out, workers=2, progress=False)
    return batch, out, run, write_study(out, batch, run)


def test_reduced_study_has_one_row_per_trial_and_paired_starts(uninterrupted):
    batch, out, run, summary = uninterrupted
    rows = [json.loads(line) for line in lines(out)]
    assert len(rows) == len(batch.plan()) == 24 and len({r["key"] for r in rows}) == 24
    by = {(r["source"], r["trial"], r["controller"]): r for r in rows}
    for s in batch.sources:
        starts = [tuple(by[s, t, "oracle"]["start"]) for t in range(batch.trials)]
        assert len(set(starts)) == batch.trials  # trials start in different places
        for t in range(batch.trials):
            assert {tuple(by[s, t, c]["start"]) for c in batch.controllers} == {starts[t]}  # paired
    assert set(summary["controllers"]) == set(CONTROLLERS)
    for c in CONTROLLERS:  # the summary's rates are the rows' successes
        mine = [r for r in rows if r["controller"] == c]
        assert summary["controllers"][c]["success_rate"] == sum(r["success"] for r in mine) / len(mine)
    # the oracle fails only where its shortest path is longer than the 1.3 x budget allows
    oracle = [r for r in rows if r["controller"] == "oracle"]
    assert any(r["success"] for r in oracle)
    for r in oracle:
        assert r["success"] or (r["reason"] == "travel_budget" and r["path_length_m"] > 1.3 * r["initial_distance_m"])
    for name in ("histogram.png", "table.md", "table.csv", "summary.json", "batch.json"):
        assert (out / name).stat().st_size > 0


def test_rerun_skips_finished_trials(uninterrupted):
    batch, out, run, summary = uninterrupted
    again = run_batch(batch, out, workers=1, progress=False)
    assert again.computed == 0 and again.skipped == 24 and len(lines(out)) == 24
    assert again.rows == run.rows


def test_interrupted_batch_resumes_to_identical_figures(uninterrupted, tmp_path):
    batch, whole, run, summary = uninterrupted
    kept = lines(whole)[:19]
    (tmp_path / "batch.json").write_text((whole / "batch.json").read_text())
    torn = lines(whole)[19][:40]
    (tmp_path / "trials.jsonl").write_text("\n".join(kept) + "\n" + torn)  # killed in the middle of a line
    resumed = run_batch(batch, tmp_path, workers=2, progress=False)
    assert resumed.computed == 24 - 19
    rows = [json.loads(line) for line in lines(tmp_path)]
    assert len(rows) == 24 and len({r["key"] for r in rows}) == 24
    assert [without_timing(r) for r in resumed.rows] == [without_timing(r) for r in run.rows]
    again = write_study(tmp_path, batch, resumed)
    assert again["controllers"] == summary["controllers"]
    assert (tmp_path / "histogram.png").read_bytes() == (whole / "histogram.png").read_bytes()
    assert (tmp_path / "table.csv").read_text() == (whole / "table.csv").read_text()


def test_a_rerun_with_other_arguments_is_refused(uninterrupted):
    batch, out, run, summary = uninterrupted
    with pytest.raises(InputError, match=r"batch.json: this folder holds a batch with other arguments \(seed 3"):
        run_batch(reduced(seed=4), out, progress=False)


def crash_once_then_raise(spec, settings):
    """A runner for the tests: trial 1 kills its worker on the first attempt (and, for the oracle
    on source B, on the retry too); trial 0 of source C raises."""
    marker = Path(os.environ["FFS_TEST_MARKERS"]) / spec.key.replace("/", "_")
    if spec.trial == 1:
        if not marker.exists() or (spec.controller == "oracle" and spec.source == "B"):
            marker.touch()
            os._exit(3)
    if spec.trial == 0 and spec.source == "C":
        raise RuntimeError("broken on purpose")
    return run_one(spec, settings)


def test_a_dead_worker_is_that_trials_error_and_is_retried_once(tmp_path, monkeypatch):
    root = Path(__file__).resolve().parents[len(__name__.split(".")) - 1]
    monkeypatch.syspath_prepend(str(root))  # so that worker processes can import this module's runner
    monkeypatch.setenv("FFS_TEST_MARKERS", str(tmp_path))
    batch = reduced(controllers=("oracle",))
    run = run_batch(batch, tmp_path / "out", workers=2, progress=False, runner=crash_once_then_raise)
    rows = {(r["source"], r["trial"]): r for r in run.rows}
    assert len(lines(tmp_path / "out")) == 6
    assert rows["A", 1]["status"] == "ok" and rows["A", 1]["attempts"] == 2
    assert rows["A", 1]["errors"] == ["worker process died (exit code 3)"]
    assert rows["B", 1]["status"] == "error" and rows["B", 1]["attempts"] == 2
    assert rows["C", 0]["status"] == "error" and rows["C", 0]["errors"] == ["RuntimeError: broken on purpose"] * 2
    assert rows["A", 0]["status"] == "ok" and rows["A", 0]["attempts"] == 1
    f = figures(run.rows)
    assert f["failures"]["error"] == 2 and f["trials"] == 6


def test_sigkill_at_a_random_moment_then_rerun_ends_with_the_uninterrupted_figures(tmp_path):
    def command(out):
        return [sys.executable, "-c", "import sys; from ffs_bullet.cli import main; sys.exit(main())", "batch",
                "--world", "corridor", "--sources", "A,B", "--controllers", "oracle", "--trials", "6", "--seed", "5",
                "--workers", "2",
                "--out", str(out), "--json", "--no-progress"]

    def figures_of(stdout):
        return json.loads(stdout.strip().splitlines()[-1])["controllers"]

    out = tmp_path / "killed"
    proc = subprocess.Popen(command(out), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and not ((out / "trials.jsonl").exists() and lines(out)):
        time.sleep(0.02)
    delay = random.Random(2013).uniform(0.0, 1.0)  # seeded: a failure can be reproduced
    time.sleep(delay)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    before = len(lines(out))
    assert 1 <= before < 12, f"killed after {delay:.2f} s"
    resumed = subprocess.run(command(out), capture_output=True, text=True, check=True)
    assert json.loads(resumed.stdout.strip().splitlines()[-1])["computed"] == 12 - before
    keys = [json.loads(line)["key"] for line in lines(out)]
    assert len(keys) == len(set(keys)) == 12
    whole = subprocess.run(command(tmp_path / "whole"), capture_output=True, text=True, check=True)
    assert figures_of(resumed.stdout) == figures_of(whole.stdout), f"killed after {delay:.2f} s"


def test_ray_backend_gives_the_local_backends_trials(tmp_path):
    pytest.importorskip("ray")
    small = reduced(trials=1, controllers=("oracle", "gacrw"), sources=("A", "C"))
    local = run_batch(small, tmp_path / "local", workers=2, progress=False)
    ray_run = run_batch(small, tmp_path / "ray", workers=2, backend="ray", progress=False)
    assert [without_timing(r) for r in ray_run.rows] == [without_timing(r) for r in local.rows]


def test_parameters_per_controller(tmp_path):
    f = tmp_path / "params.yaml"
    f.write_text("gacrw: {sigma: 1.2}\ntgs: {cell: 0.6}\n")
    params = dict(batch_params(["gacrw", "tgs", "chemotaxis"], str(f), ["chemotaxis.tumble_rising=0.3", "eta2=1.5"]))
    assert params["gacrw"] == (("eta2", 1.5), ("sigma", 1.2))
    assert params["tgs"] == (("cell", 0.6), ("eta2", 1.5))
    assert params["chemotaxis"] == (("eta2", 1.5), ("tumble_rising", 0.3))
    with pytest.raises(InputError, match="--param"):
        batch_params(["gacrw"], None, ["nosuch=1"])
    with pytest.raises(InputError, match="not a controller of this batch"):
        batch_params(["gacrw"], None, ["tgs.cell=1"])
