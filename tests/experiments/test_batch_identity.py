"""A batch folder knows the code of its results: the package version and each controller's
identity; a resumed batch whose code changed is refused, ``--fresh`` starts again, and
``--retry-failed`` reruns the trials that raised."""

import hashlib
import json
import os
from pathlib import Path

import pytest

from ffs_bullet import __version__
from ffs_bullet.cli import main
from ffs_bullet.controllers import controller_identity
from ffs_bullet.errors import InputError
from ffs_bullet.experiments.batch import Batch, claim, run_batch

GIVE_UP = '''"""A user's controller that gives up at once."""
from dataclasses import dataclass
from ffs_bullet.controllers import Controller
from ffs_bullet.observation import Decision


@dataclass(frozen=True)
class GiveUpParams:
    pass


class GiveUp(Controller):
    name = "giveup"
    Params = GiveUpParams

    def reset(self, task, rng):
        self.task = task

    def decide(self, obs):
        return Decision(heading=HEADING, step_length=0.0, done=True, reason="gave_up")


HEADING = 0.0
'''


@pytest.fixture
def plugin(tmp_path, monkeypatch):
    """A module ``giveup_user`` of the user's on the path (also of spawned workers); its file."""
    folder = tmp_path / "user"
    folder.mkdir()
    path = folder / "giveup_user.py"
    path.write_text(GIVE_UP)
    monkeypatch.syspath_prepend(str(folder))
    monkeypatch.setenv("PYTHONDONTWRITEBYTECODE", "1")
    monkeypatch.delitem(os.sys.modules, "giveup_user", raising=False)
    return path


def sha(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def test_a_builtin_is_its_name_and_the_package_version_with_every_parameter():
    assert controller_identity("oracle") == {"builtin": "oracle", "version": __version__, "params": {"clearance": 0.3}}
    assert controller_identity("oracle", {"clearance": 0.5})["params"] == {"clearance": 0.5}


def test_a_plugged_in_controller_is_the_digest_of_its_modules_source(plugin):
    assert controller_identity("giveup_user:GiveUp") == {"class": "giveup_user:GiveUp", "sha256": sha(plugin),
                                                         "params": {}}


def test_batch_json_records_the_version_and_the_code(plugin, tmp_path):
    batch = Batch(world="corridor", controllers=("giveup_user:GiveUp", "oracle"), sources=("A",), trials=1)
    claim(batch, tmp_path / "batch.json")
    data = json.loads((tmp_path / "batch.json").read_text())
    assert data["version"] == __version__
    assert data["batch"]["code"] == {"version": __version__, "controllers": {
        "giveup_user:GiveUp": {"class": "giveup_user:GiveUp", "sha256": sha(plugin), "params": {}},
        "oracle": {"builtin": "oracle", "version": __version__, "params": {"clearance": 0.3}}}}


def test_changed_source_is_refused_saying_what_changed_and_how_to_proceed(plugin, tmp_path):
    batch = Batch(world="corridor", controllers=("giveup_user:GiveUp",), sources=("A",), trials=1)
    claim(batch, tmp_path / "batch.json")
    claim(batch, tmp_path / "batch.json")  # the same code resumes
    before = sha(plugin)
    plugin.write_text(GIVE_UP.replace("HEADING = 0.0", "HEADING = 0.1"))
    with pytest.raises(InputError) as refused:
        claim(batch, tmp_path / "batch.json")
    message = str(refused.value)
    assert f"controller giveup_user:GiveUp: its source changed (digest {before[:12]} there, {sha(plugin)[:12]} " \
           "now)" in message
    assert "--fresh" in message and "another --out" in message


def test_another_package_version_is_refused(tmp_path, monkeypatch):
    batch = Batch(world="corridor", controllers=("oracle",), sources=("A",), trials=1)
    claim(batch, tmp_path / "batch.json")
    monkeypatch.setattr("ffs_bullet.experiments.batch.plan.__version__", "99.0")
    monkeypatch.setattr("ffs_bullet.__version__", "99.0")
    with pytest.raises(InputError, match=f"package version {__version__} there, 99.0 now"):
        claim(batch, tmp_path / "batch.json")


def test_a_folder_of_older_code_without_a_version_is_refused(tmp_path):
    batch = Batch(world="corridor", controllers=("oracle",), sources=("A",), trials=1)
    claim(batch, tmp_path / "batch.json")
    data = json.loads((tmp_path / "batch.json").read_text())
    del data["batch"]["code"], data["version"]  # as written before batches recorded their code
    (tmp_path / "batch.json").write_text(json.dumps(data))
    with pytest.raises(InputError, match=r"older ffs-bullet.*--fresh to start again in this folder"):
        claim(batch, tmp_path / "batch.json")


def batch_cli(out, *extra, controllers="giveup_user:GiveUp"):
    return main(["batch", "--world", "corridor", "--controllers", controllers, "--source", "A", "--trials", "2",
                 "--seed", "5", "--workers", "1", "--out", str(out), "--no-progress", "--json", *extra])


def test_a_resumed_batch_with_changed_code_exits_2_and_fresh_starts_again(plugin, tmp_path, capsys):
    out = tmp_path / "g"
    assert batch_cli(out) == 0
    summary = json.loads(capsys.readouterr().out.splitlines()[-1])
    assert summary["version"] == __version__ and summary["computed"] == 2
    (out / "keep.txt").write_text("the user's own file")
    plugin.write_text(GIVE_UP.replace("HEADING = 0.0", "HEADING = 0.1"))
    trials = (out / "trials.jsonl").read_text()
    assert batch_cli(out) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "its source changed" in err[0] and "--fresh" in err[0]
    assert (out / "trials.jsonl").read_text() == trials  # nothing was touched
    assert batch_cli(out, "--fresh") == 0
    summary = json.loads(capsys.readouterr().out.splitlines()[-1])
    assert summary["computed"] == 2 and summary["skipped"] == 0
    assert json.loads((out / "batch.json").read_text())["batch"]["code"]["controllers"]["giveup_user:GiveUp"][
        "sha256"] == sha(plugin)
    assert (out / "keep.txt").read_text() == "the user's own file"  # only the batch's own files go
    assert batch_cli(out) == 0  # the new code resumes


def flaky(spec, settings):
    """A runner for the tests: trial 1 raises while FFS_TEST_BROKEN is set; no physics."""
    if spec.trial == 1 and os.environ.get("FFS_TEST_BROKEN"):
        raise RuntimeError("broken on purpose")
    return {"status": "ok", "result": {"success": True, "reason": "success", "cost_indicator": 1.0 + spec.trial,
                                       "world": "corridor", "source": spec.source, "controller": spec.controller,
                                       "seed": spec.seed, "trial": spec.trial}}


def test_retry_failed_reruns_only_the_error_rows_and_replaces_them(tmp_path, monkeypatch):
    root = Path(__file__).resolve().parents[len(__name__.split(".")) - 1]
    monkeypatch.syspath_prepend(str(root))  # so that worker processes can import this module's runner
    batch = Batch(world="corridor", controllers=("oracle",), sources=("A",), trials=3)
    monkeypatch.setenv("FFS_TEST_BROKEN", "1")
    first = run_batch(batch, tmp_path, progress=False, runner=flaky)
    assert [r["status"] for r in first.rows] == ["ok", "error", "ok"]
    monkeypatch.delenv("FFS_TEST_BROKEN")
    resumed = run_batch(batch, tmp_path, progress=False, runner=flaky)
    assert resumed.computed == 0 and resumed.rows[1]["status"] == "error"  # a plain rerun keeps the error
    retried = run_batch(batch, tmp_path, progress=False, runner=flaky, retry_failed=True)
    assert retried.computed == 1 and retried.skipped == 2
    rows = [json.loads(line) for line in (tmp_path / "trials.jsonl").read_text().splitlines()]
    assert [(r["trial"], r["status"]) for r in rows] == [(0, "ok"), (2, "ok"), (1, "ok")]
    assert rows[2]["cost_indicator"] == 2.0 and rows[:2] == [first.rows[0], first.rows[2]]


NONE_DECIDER = GIVE_UP.replace('return Decision(heading=HEADING, step_length=0.0, done=True, reason="gave_up")',
                               "return None")


def test_a_trial_that_raised_is_an_error_printed_on_stderr_and_the_batch_exits_1(plugin, tmp_path, capsys):
    plugin.write_text(NONE_DECIDER)
    out = tmp_path / "b"
    assert batch_cli(out, controllers="giveup_user:GiveUp,oracle") == 1
    captured = capsys.readouterr()
    summary = json.loads(captured.out.splitlines()[-1])  # the summary is written all the same
    assert summary["controllers"]["giveup_user:GiveUp"]["failures"] == {"error": 2}
    assert (out / "summary.json").exists()
    err = [line for line in captured.err.splitlines() if line.strip()]
    expected = "controller 'giveup_user:GiveUp': decide() returned None: expected an ffs_bullet.observation.Decision"
    assert [line for line in err if expected in line] == err[:2] and len(err) == 3
    assert err[0].startswith("ffs-bullet: error: trial 0 of giveup_user:GiveUp on corridor, source A: InputError: ")
    assert "--retry-failed" in err[2]


def test_a_suite_batch_records_the_same_code_and_refuses_a_changed_controller(plugin, tmp_path):
    from ffs_bullet.experiments.batch import SuiteBatch
    from ffs_bullet.worldgen.suite import SUITES_DIR, load_suite

    (tmp_path / "small.yaml").write_text(f"name: small\nworlds:\n  - {{world: {SUITES_DIR.parent / 'corridor.yaml'}, "
                                         "sources: [A]}\n")
    suite = load_suite(tmp_path / "small.yaml", tmp_path / "worlds")
    batch = SuiteBatch(suite=suite, controllers=("giveup_user:GiveUp",), trials=1)
    claim(batch, tmp_path / "batch.json")
    assert batch.identity()["code"] == {"version": __version__, "controllers": {
        "giveup_user:GiveUp": {"class": "giveup_user:GiveUp", "sha256": sha(plugin), "params": {}}}}
    plugin.write_text(GIVE_UP.replace("HEADING = 0.0", "HEADING = 0.1"))
    with pytest.raises(InputError, match="controller giveup_user:GiveUp: its source changed"):
        claim(batch, tmp_path / "batch.json")


def test_run_json_and_its_json_file_carry_the_version(tmp_path, capsys):
    assert main(["run", "--world", "corridor", "--controller", "oracle", "--out", str(tmp_path), "--json"]) == 0
    printed = json.loads(capsys.readouterr().out.splitlines()[-1])
    written = json.loads(Path(printed["trajectory_file"]).with_suffix(".json").read_text())
    assert printed["version"] == written["version"] == __version__
