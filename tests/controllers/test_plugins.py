"""A controller defined outside the package (tests/controllers/own_search.py) plugs in by import
path and by an entry point, in run, batch, tune and record; its recording replays equal, and a
changed controller makes the replay report where it diverged."""

import json
from pathlib import Path

import pytest
import yaml

from ffs_bullet.cli import main
from ffs_bullet.controllers import controller_class, controller_names

HERE = Path(__file__).resolve().parent
PATH = "own_search:Climber"
HALL = {"name": "hall", "walls": [{"polyline": [[0, 0], [7, 0], [7, 2], [0, 2]], "closed": True}],
        "sources": [{"name": "A", "position": [6.0, 1.0]}, {"name": "B", "position": [1.5, 1.0]}]}


@pytest.fixture
def own(monkeypatch):
    """own_search importable (as a user's module on PYTHONPATH), for this process and its workers."""
    monkeypatch.syspath_prepend(str(HERE))
    import own_search

    return own_search


@pytest.fixture
def entry_point(own, tmp_path, monkeypatch):
    """An installed distribution that registers own_search.Climber as 'climb'."""
    info = tmp_path / "site" / "ffs_plugin_demo-1.0.dist-info"
    info.mkdir(parents=True)
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: ffs-plugin-demo\nVersion: 1.0\n")
    (info / "entry_points.txt").write_text("[ffs_bullet.controllers]\nclimb = own_search:Climber\n")
    monkeypatch.syspath_prepend(str(info.parent))
    return "climb"


@pytest.fixture
def hall(tmp_path):
    path = tmp_path / "hall.yaml"
    path.write_text(yaml.safe_dump(HALL))
    return path


def last_json(capsys) -> dict:
    return json.loads(capsys.readouterr().out.strip().splitlines()[-1])


def test_both_routes_give_the_users_class(own, entry_point):
    assert controller_class(PATH) is own.Climber
    assert controller_class(entry_point) is own.Climber
    names = controller_names()
    assert entry_point in names and names[:3] == ["ffs", "ffs-paper", "gacrw"]  # the package's own come first


@pytest.mark.parametrize("route", ["path", "entry point"])
def test_run_batch_and_record_take_a_plugged_in_controller(capsys, tmp_path, hall, own, entry_point, route):
    name = PATH if route == "path" else entry_point
    assert main(["run", "--world", str(hall), "--controller", name, "--param", "spread=0.2", "--out",
                 str(tmp_path / "run"), "--json"]) == 0
    d = last_json(capsys)
    assert d["controller"] == "climber" and d["success"]
    assert main(["batch", "--world", str(hall), "--controllers", f"{name},oracle", "--source", "all", "--trials", "1",
                 "--workers", "2", "--out", str(tmp_path / "batch"), "--json", "--no-progress"]) == 0
    summary = last_json(capsys)
    assert summary["controllers"][name]["trials"] == 2 and summary["controllers"]["oracle"]["trials"] == 2
    assert summary["controllers"][name]["success_rate"] == 1.0
    assert main(["record", "--world", str(hall), "--controller", name, "--seed", "2", "--out",
                 str(tmp_path / "rec"), "--json"]) == 0
    recording = Path(last_json(capsys)["recording"])
    assert recording.parent == tmp_path / "rec" and recording.suffix == ".npz"
    assert recording.name == ("hall_A_own_search-Climber_s2_t0.npz" if route == "path" else "hall_A_climb_s2_t0.npz")
    assert main(["replay", str(recording)]) == 0
    assert capsys.readouterr().out.splitlines()[0] == f"{recording}: equal"


def test_a_changed_controller_makes_the_replay_diverge(capsys, tmp_path, hall, own, monkeypatch):
    assert main(["record", "--world", str(hall), "--controller", PATH, "--out", str(tmp_path), "--json"]) == 0
    recording = last_json(capsys)["recording"]
    hall.unlink()  # the recording carries the world it ran in
    assert main(["replay", recording, "--json"]) == 0
    assert last_json(capsys)["recordings"][0]["equal"] is True
    monkeypatch.setattr(own, "BIAS", 0.3)
    assert main(["replay", recording, "--json"]) == 1
    report = last_json(capsys)["recordings"][0]
    assert report["equal"] is False
    assert report["quantity"] == "decision_heading" and report["index"] == 0  # the first decision turned by 0.3 rad
    assert abs(report["replayed"] - report["recorded"] - 0.3) < 1e-9


def test_tune_takes_a_plugged_in_controller(capsys, tmp_path, hall, own):
    pytest.importorskip("optuna")
    scenarios = tmp_path / "tiny.yaml"
    scenarios.write_text(yaml.safe_dump({"name": "tiny", "starts": 1, "heldout_starts": 1,
                                         "tuning": [{"world": "hall.yaml", "sources": ["A"]}],
                                         "heldout": [{"world": "hall.yaml", "sources": ["B"]}],
                                         "budget": {"travel_factor": 3, "min_travel": 4}}))
    assert main(["tune", "--controller", PATH, "--scenarios", str(scenarios), "--trials", "2", "--workers", "1",
                 "--physics-hz", "60", "--out", str(tmp_path / "tune"), "--json", "--no-progress"]) == 0
    summary = last_json(capsys)
    assert summary["evaluations"] == 2 and set(summary["best_params"]) == {"spread"}


@pytest.mark.parametrize("name, message", [
    ("no_such_module:Thing", "cannot import 'no_such_module' (ModuleNotFoundError"),
    ("own_search:Nope", "module 'own_search' has no 'Nope'"),
    ("own_search:NotAController", "'own_search:NotAController' is not a controller: expected a subclass"),
    ("ffs_bullet.controllers.base:Controller", "is not a controller: it does not implement decide"),
    ("own_search:", "expected package.module:ClassName"),
    ("climbr", "unknown controller 'climbr'"),
])
def test_a_controller_that_does_not_load_is_a_one_line_error(capsys, tmp_path, own, name, message):
    for command in (["run"], ["batch", "--trials", "1"], ["record"]):
        assert main([*command, "--world", "corridor", "--controller", name, "--out", str(tmp_path)]) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and message in err[0] and "--controller" in err[0], err


def test_replay_of_the_projects_recording_and_of_a_file_that_is_none(capsys, tmp_path):
    shipped = HERE.parent / "recordings" / "corridor_A_oracle_s1_t0.npz"
    assert main(["replay", str(shipped)]) == 0
    assert capsys.readouterr().out.splitlines()[-1] == "1 recording: all equal"
    bad = tmp_path / "x.npz"
    bad.write_text("not a recording")
    assert main(["replay", str(bad)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and f"{bad}: not a recording" in err[0]
