"""ffs-bullet tune: scenario sets, search spaces, a tiny study, kill-and-resume, shared studies,
grid sweeps. Trials run in a 7 m hall at 60 Hz with a budget of 3 x the initial distance."""

import contextlib
import csv
import importlib.util
import io
import json
import os
import random
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml

from ffs_bullet.cli import main
from ffs_bullet.cli.batch import batch_params
from ffs_bullet.controllers import controller_class
from ffs_bullet.controllers.params import spec
from ffs_bullet.errors import InputError
from ffs_bullet.experiments.options import controller_params
from ffs_bullet.experiments.tuning.scenarios import DEFAULT_SCENARIOS, Objective, load_scenarios, parse_scenarios
from ffs_bullet.experiments.tuning.space import declared, load_space, parse_grid, parse_space

pytest.importorskip("optuna")

HALL = {"name": "hall", "walls": [{"polyline": [[0, 0], [7, 0], [7, 2], [0, 2]], "closed": True}],
        "sources": [{"name": "A", "position": [6.0, 1.0]}, {"name": "B", "position": [1.5, 1.0]}],
        "start": {"min_distance": 2.0}}
TINY = {"name": "tiny", "starts": 3, "heldout_starts": 2, "tuning": [{"world": "hall.yaml", "sources": ["A"]}],
        "heldout": [{"world": "hall.yaml", "sources": ["B"]}], "budget": {"travel_factor": 3, "min_travel": 4}}
EVALUATIONS = 5
#: Trials of the tiny study: the defaults, the evaluations, best and defaults on the held-out source.
TOTAL_TRIALS = 3 + 3 * EVALUATIONS + 2 * 2
TIMING = ("trials_run", "elapsed_s", "study")


@pytest.fixture(scope="module")
def tiny(tmp_path_factory):
    folder = tmp_path_factory.mktemp("tiny")
    (folder / "hall.yaml").write_text(yaml.safe_dump(HALL))
    (folder / "tiny.yaml").write_text(yaml.safe_dump(TINY))
    (folder / "no_heldout.yaml").write_text(yaml.safe_dump({k: v for k, v in TINY.items() if k != "heldout"}))
    return folder / "tiny.yaml"


def tune_args(scenarios, study, *extra, trials=EVALUATIONS, workers=2) -> list[str]:
    args = ["tune", "--scenarios", str(scenarios), "--study", str(study), "--workers", str(workers),
            "--physics-hz", "60", "--control-hz", "20", "--seed", "4", "--json"]
    return args + (["--trials", str(trials)] if trials else []) + list(extra)


def command(*args):
    return [sys.executable, "-c", "import sys; from ffs_bullet.cli import main; sys.exit(main())", *args]


def run_inline(args) -> dict:
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        assert main(args) == 0
    return json.loads(out.getvalue().strip().splitlines()[-1])


def evaluations(study) -> list[dict]:
    with open(Path(study) / "evaluations.csv") as fh:
        return list(csv.DictReader(fh))


def figures_of(study) -> dict:
    """Everything a study reports except wall times."""
    study = Path(study)
    summary = json.loads((study / "summary.json").read_text())
    return {"csv": [{k: v for k, v in r.items() if k != "wall_time_s"} for r in evaluations(study)],
            "summary": {k: v for k, v in summary.items() if k not in TIMING},
            **{n: (study / n).read_bytes() for n in ("best_params.yaml", "heldout.csv", "objective.png",
                                                     "importance.png", "heldout.png")}}


def rows_on_disk(study) -> dict[str, list[str]]:
    """Evaluation name -> keys of its complete trial rows."""
    out = {}
    for path in sorted((Path(study) / "evals").glob("*.jsonl")):
        keys = []
        for line in path.read_text().splitlines():
            try:
                keys.append(json.loads(line)["key"])
            except ValueError:  # a line torn by the kill
                pass
        out[path.stem] = keys
    return out


@pytest.fixture(scope="module")
def whole(tiny, tmp_path_factory):
    study = tmp_path_factory.mktemp("whole") / "study"
    return study, run_inline(tune_args(tiny, study))


# --- scenario sets ---------------------------------------------------------------------------

def test_shipped_scenario_set_splits_steinman6_and_office():
    s = load_scenarios(DEFAULT_SCENARIOS)
    tuning, heldout = {x.label for x in s.tuning}, {x.label for x in s.heldout}
    assert not tuning & heldout and {x.split("/")[0] for x in tuning | heldout} == {"steinman6", "office"}
    assert len(s.specs("tuning", "ffs", (), 0)) == s.starts * len(s.tuning)


@pytest.mark.parametrize("change, message", [
    ({"tuning": None}, r"tuning: missing required key"),
    ({"tunning": []}, r"tunning: unknown key \(did you mean 'tuning'\?\)"),
    ({"starts": 0}, r"starts: expected a value >= 1, got 0"),
    ({"starts": 2.5}, r"starts: expected an integer"),
    ({"tuning": [{"world": "steinmann6", "sources": ["A"]}]}, r"tuning\[0\].world: unknown world 'steinmann6' "
                                                              r"\(did you mean 'steinman6'\?\)"),
    ({"tuning": [{"world": "office", "sources": ["A", "E"]}]}, r"tuning\[0\].sources\[1\]: unknown source 'E'.*"
                                                               r"has A, B, C, D"),
    ({"heldout": [{"world": "steinman6", "sources": ["A"]}]}, r"heldout\[0\].sources\[0\]: scenario steinman6/A "
                                                              r"is already in tuning"),
    ({"tuning": [{"world": "nowhere/x.yaml", "sources": ["A"]}]}, r"tuning\[0\].world: world file not found"),
    ({"objective": {"statistic": "max"}}, r"objective.statistic: unknown value 'max'; expected one of mean, median"),
    ({"objective": {"failure_penalty": 0.5}}, r"objective.failure_penalty: expected a value >= 1"),
    ({"budget": {"travel_factr": 3}}, r"budget.travel_factr: unknown key \(did you mean 'travel_factor'\?\)"),
    ({"budget": {"travel_factor": -1}}, r"budget.travel_factor: expected a value > 0"),
])
def test_scenario_set_errors_name_the_file_and_key(change, message):
    doc = yaml.safe_load(DEFAULT_SCENARIOS.read_text())
    doc.update(change)
    with pytest.raises(InputError, match=r"^set.yaml: " + message):
        parse_scenarios(doc, "set.yaml", DEFAULT_SCENARIOS.parent)


def test_objective_counts_failures_at_the_penalty():
    ok = {"success": True, "cost_indicator": 2.0}
    slow_ok = {"success": True, "cost_indicator": 80.0}
    slow_fail = {"success": False, "cost_indicator": 70.0}
    quick_fail = {"success": False, "cost_indicator": 3.0}
    give_up = {"success": False, "cost_indicator": 1.0}
    error = {"success": False, "cost_indicator": None, "status": "error"}
    obj = Objective(failure_penalty=50)
    assert [obj.score(r) for r in (ok, slow_ok, slow_fail, quick_fail, give_up, error)] == [2.0, 50.0, 70.0, 50.0,
                                                                                             50.0, 50.0]
    assert max(obj.score(r) for r in (ok, slow_ok)) <= min(obj.score(r) for r in (slow_fail, give_up, error))
    assert obj.value([ok, quick_fail]) == 26.0
    assert Objective(statistic="median").value([ok, ok, quick_fail]) == 2.0


# --- search spaces ---------------------------------------------------------------------------

def test_declared_space_follows_the_controllers_params():
    for name in ("ffs", "tgs", "gacrw"):
        meta = spec(controller_class(name).Params)
        dims = declared(name)
        assert set(dims) == {n for n, m in meta.items() if m["tunable"] and m["low"] is not None}
        for n, d in dims.items():
            assert (d.low, d.high, d.log, d.integer) == (meta[n]["low"], meta[n]["high"], meta[n]["scale"] == "log",
                                                         meta[n]["integer"])
    assert "cell_size" not in declared("ffs") and "random_kick" not in declared("ffs")


def test_a_tuning_file_narrows_selects_and_fixes():
    space = parse_space("ffs", {"tune": ["tau_G", "zeta_B"], "ranges": {"tau_G": [0.05, 0.5], "zeta_B": {
        "low": 10, "high": 1000, "scale": "linear"}}, "fixed": {"step_length": "0.5", "random_kick": True}}, "s.yaml")
    tau, zeta = space.dimensions
    assert (tau.name, tau.low, tau.high, tau.log) == ("tau_G", 0.05, 0.5, True)
    assert (zeta.low, zeta.high, zeta.log) == (10.0, 1000.0, False)
    assert space.fixed == (("random_kick", True), ("step_length", 0.5))
    assert space.params({"tau_G": 0.2, "zeta_B": 50.0}) == (
        ("random_kick", True), ("step_length", 0.5), ("tau_G", 0.2), ("zeta_B", 50.0))
    assert "step_length" not in parse_space("ffs", {"fixed": {"step_length": 0.5}}, "s.yaml").names


@pytest.mark.parametrize("doc, message", [
    ({"tune": ["tau_g"]}, r"tune\[0\]: unknown parameter 'tau_g' \(did you mean 'tau_G'\?\)"),
    ({"ranges": {"zeta_c": [1, 2]}}, r"ranges.zeta_c: unknown parameter 'zeta_c' \(did you mean 'zeta_C'\?\)"),
    ({"ranges": {"cell_size": [0.1, 0.2]}}, r"ranges.cell_size: parameter 'cell_size' is not tunable"),
    ({"ranges": {"tau_G": [0.001, 0.5]}}, r"ranges.tau_G.low: expected a value >= 0.01"),
    ({"ranges": {"tau_G": [0.5, 0.2]}}, r"ranges.tau_G: expected low < high"),
    ({"ranges": {"eps_hat": {"low": -0.9, "high": -0.1, "scale": "log"}}}, r"ranges.eps_hat: a log scale needs"),
    ({"ranges": {"tau_G": 0.3}}, r"ranges.tau_G: expected \[low, high\]"),
    ({"tune": ["tau_G"], "fixed": {"tau_G": 0.2}}, r"fixed.tau_G: is both searched"),
    ({"fixed": {"step_lenght": 0.5}}, r"fixed.step_lenght: unknown parameter \(did you mean 'step_length'\?\)"),
    ({"fixed": {"step_length": 7}}, r"fixed.step_length: expected a value <= 1"),
    ({"controller": "tgs"}, r"controller: this space is for controller 'tgs', not 'ffs'"),
    ({"tunes": []}, r"tunes: unknown key \(did you mean 'tune'\?\)"),
])
def test_space_errors_are_one_line_with_a_hint(doc, message):
    with pytest.raises(InputError, match=r"^s.yaml: " + message):
        parse_space("ffs", doc, "s.yaml")


def test_nothing_to_tune_is_refused():
    with pytest.raises(InputError, match="controller 'oracle' has nothing to tune"):
        load_space("oracle")


def test_grid_values_follow_the_scale():
    space = load_space("ffs")
    tau, eta = parse_grid("tau_G=0.01:1:3, eta1=0.5:1.5:3", space)
    assert tau.values == pytest.approx((0.01, 0.1, 1.0)) and eta.values == pytest.approx((0.5, 1.0, 1.5))
    (directions,) = parse_grid("directions=4:6:5", load_space("tgs"))
    assert directions.values == (4, 5, 6)


@pytest.mark.parametrize("text, message", [
    ("tau_g=0.1:0.5:3", r"unknown or untunable parameter 'tau_g' \(did you mean 'tau_G'\?\)"),
    ("cell_size=0.1:0.3:3", r"unknown or untunable parameter 'cell_size'"),
    ("tau_G=0.001:0.5:3", r"expected a value >= 0.01"),
    ("tau_G=0.5:0.1:3", r"expected A < B"),
    ("tau_G=0.1:0.5:1", r"2 <= N <= 50"),
    ("tau_G=0.1:0.5", r"expected PARAM=A:B:N"),
    ("tau_G=a:0.5:3", r"expected numbers"),
    ("tau_G=0.1:0.5:3,eta1=1:2:3,eta2=1:2:3", r"expected one or two"),
    ("tau_G=0.1:0.5:3,tau_G=0.1:0.5:3", r"two different parameters"),
])
def test_grid_errors(text, message):
    with pytest.raises(InputError, match=message):
        parse_grid(text, load_space("ffs"))


# --- a tiny study -----------------------------------------------------------------------------

def test_tiny_study_outputs(whole, tiny, tmp_path):
    study, summary = whole
    table = evaluations(study)
    assert [int(r["number"]) for r in table] == list(range(EVALUATIONS))
    assert summary["evaluations"] == EVALUATIONS and summary["trials_run"] == TOTAL_TRIALS
    objectives = [float(r["objective"]) for r in table]
    assert summary["best_objective"] == min(objectives)
    assert summary["best_evaluation"] == objectives.index(min(objectives))
    for key in ("best_params", "best_objective", "default_objective", "heldout_best", "heldout_default"):
        assert summary[key] is not None
    assert set(summary["best_params"]) == set(declared("ffs"))
    assert summary["best_params"] == {k: float(table[summary["best_evaluation"]][k]) for k in declared("ffs")}
    assert set(summary["heldout"]["best"]) == {"hall/B"} and summary["tuning"]["default"]["hall/A"]["trials"] == 3
    for name in summary["files"]:
        assert (study / name).stat().st_size > 0
    for name in ("objective.png", "importance.png", "heldout.png"):
        assert (study / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert json.loads((study / "summary.json").read_text())["best_objective"] == summary["best_objective"]


def test_best_params_file_is_accepted_by_run_and_batch(whole, tiny, tmp_path, capsys):
    study, summary = whole
    best = str(study / "best_params.yaml")
    assert dict(controller_params("ffs", best, None)) == summary["best_params"]
    assert dict(dict(batch_params(["ffs", "oracle"], best, None))["ffs"]) == summary["best_params"]
    assert main(["run", "--world", str(tiny.parent / "hall.yaml"), "--source", "B", "--params", best,
                 "--physics-hz", "60", "--control-hz", "20", "--out", str(tmp_path), "--json"]) == 0
    assert json.loads(capsys.readouterr().out.strip().splitlines()[-1])["controller"] == "ffs"


def test_rerun_reuses_everything_and_other_arguments_are_refused(whole, tiny, capsys):
    study, summary = whole
    before = figures_of(study)
    again = run_inline(tune_args(tiny, study, workers=1))
    assert again["trials_run"] == 0 and figures_of(study) == before
    assert main(tune_args(tiny, study, "--seed", "5")) == 2
    assert "study.json: this folder holds a study with other arguments (they differ in seed)" in capsys.readouterr().err


def test_sigkill_at_two_moments_then_resume_ends_with_the_uninterrupted_figures(whole, tiny, tmp_path):
    """Killed once mid-evaluation and once at a random moment, the study resumes to the same
    files as the uninterrupted one, running each trial once (only trials in flight are redone)."""
    study, summary = whole
    killed = tmp_path / "killed"
    cmd = command(*tune_args(tiny, killed, "--no-progress"))
    # a moment while the second process still has work: what is left after the first kill takes
    # it about two thirds of the whole study's time, on top of its start-up
    delay = random.uniform(0.0, 0.6) * summary["elapsed_s"]
    for moment in ("mid-evaluation", "random"):
        proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline and not rows_on_disk(killed).get("t0001" if moment != "random" else
                                                                          "default"):
            time.sleep(0.02)
        if moment == "random":
            time.sleep(delay)
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()
    on_disk = sum(len(set(k)) for k in rows_on_disk(killed).values())
    assert on_disk < TOTAL_TRIALS, f"the study finished before the kill (delay {delay:.2f} s)"
    done = subprocess.run(cmd, capture_output=True, text=True, check=True)
    resumed = json.loads(done.stdout.strip().splitlines()[-1])
    assert resumed["trials_run"] == TOTAL_TRIALS - on_disk, f"delay {delay:.2f} s"
    assert all(len(k) == len(set(k)) for k in rows_on_disk(killed).values())
    assert figures_of(killed) == figures_of(study), f"random kill after {delay:.2f} s"


def test_a_kill_inside_an_ask_is_skipped_and_the_evaluations_keep_their_numbers(whole, tiny, tmp_path):
    """A process killed while Optuna was drawing a parameter set leaves a trial with only some of
    its parameters; the resumed study discards it and still repeats the uninterrupted one."""
    import optuna

    study, _ = whole
    killed = tmp_path / "killed"
    run_inline(tune_args(tiny, killed, trials=2))
    stored = optuna.load_study(study_name="tune", storage=f"sqlite:///{killed / 'study.db'}")
    name, distribution = next(iter(stored.trials[0].distributions.items()))
    stored.ask({name: distribution})  # left running with one parameter of several, as a kill would
    run_inline(tune_args(tiny, killed))
    assert figures_of(killed) == figures_of(study)
    assert sorted(p.stem for p in (killed / "evals").glob("t*.jsonl")) == [f"t{i:04d}" for i in range(EVALUATIONS)]


def test_two_processes_share_one_study(tiny, tmp_path):
    shared = tmp_path / "shared"
    cmd = command(*tune_args(tiny, shared, "--no-progress", trials=3, workers=1))
    procs = [subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True) for _ in range(2)]
    outs = [p.communicate(timeout=900) for p in procs]  # a hang guard, not a speed check
    assert [p.returncode for p in procs] == [0, 0], [o[1][-500:] for o in outs]
    summaries = [json.loads(o[0].strip().splitlines()[-1]) for o in outs]
    assert [s["evaluations"] for s in summaries] == [3, 3]
    rows = rows_on_disk(shared)
    assert sorted(k for k in rows if k.startswith("t")) == ["t0000", "t0001", "t0002"]
    assert all(len(k) == len(set(k)) == (2 if n.startswith("heldout") else 3) for n, k in rows.items())
    assert sum(s["trials_run"] for s in summaries) == 3 + 3 * 3 + 2 * 2  # each trial ran once, in one process
    assert summaries[0]["best_params"] == summaries[1]["best_params"]


def test_grid_sweep_runs_every_point_and_draws_a_heatmap(tiny, tmp_path, capsys):
    grid = tmp_path / "grid"
    axes = "tau_G=0.05:0.5:2,step_length=0.3:0.6:2"
    summary = run_inline(tune_args(tiny.parent / "no_heldout.yaml", grid, "--grid", axes, trials=None))
    table = evaluations(grid)
    points = {(float(r["tau_G"]), float(r["step_length"])) for r in table}
    assert points == {(0.05, 0.3), (0.05, 0.6), (0.5, 0.3), (0.5, 0.6)}
    assert summary["sampler"] == "grid" and summary["evaluations"] == 4
    assert set(summary["best_params"]) == {"tau_G", "step_length"}
    assert summary["heldout_best"] is None and not (grid / "heldout.png").exists()
    assert (grid / "grid.png").read_bytes()[:4] == b"\x89PNG"
    assert main(tune_args(tiny, grid, "--grid", axes, trials=3)) == 2
    assert "a grid runs one evaluation per point" in capsys.readouterr().err


def test_evaluations_depend_neither_on_how_many_follow_nor_on_the_workers_or_backend(whole, tiny, tmp_path):
    """A 2-evaluation study on one worker (Ray tasks where Ray is installed) repeats the first two
    evaluations of the 2-worker local study."""
    study, summary = whole
    backend = "ray" if importlib.util.find_spec("ray") else "local"
    short = tmp_path / "short"
    run_inline(tune_args(tiny, short, "--backend", backend, trials=2, workers=1))
    assert figures_of(short)["csv"] == figures_of(study)["csv"][:2]


def test_bad_input_exits_2_with_one_line(tiny, tmp_path, capsys):
    space = tmp_path / "space.yaml"
    space.write_text("tune: [tau_g]\n")
    assert main(tune_args(tiny, tmp_path / "s", "--space", str(space))) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "unknown parameter 'tau_g' (did you mean 'tau_G'?)" in err
    assert main(tune_args(tiny, tmp_path / "s", "--controller", "oracle")) == 2
    assert "nothing to tune" in capsys.readouterr().err


def test_without_optuna_the_command_says_how_to_install_it(tiny, tmp_path, monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, "optuna", None)
    assert main(tune_args(tiny, tmp_path / "s")) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "pip install 'ffs-bullet[tune]'" in err
    assert not (tmp_path / "s").exists()
