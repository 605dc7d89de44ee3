"""Every input is checked before any work: a one-line error naming the file or option, exit
status 2, and no trial run and no file written (the --out folder is not even created)."""

import sys

import pytest

from ffs_bullet.cli import main
from ffs_bullet.config import parse_yaml
from ffs_bullet.sim.display import display_problem

BATCH = ["batch", "--world", "corridor", "--controllers", "oracle", "--trials", "1", "--workers", "1", "--no-progress"]
RUN = ["run", "--world", "corridor", "--controller", "oracle"]


def refused(capsys, tmp_path, *argv, out=True):
    """Run ``argv`` (with ``--out`` a folder that does not exist yet); its one stderr line, after
    checking exit status 2 and that nothing was written."""
    target = tmp_path / "out"
    code = main(list(argv) + (["--out", str(target)] if out else []))
    err = [line for line in capsys.readouterr().err.splitlines() if line.strip()]
    assert code == 2 and len(err) == 1 and "Traceback" not in err[0], err
    assert not target.exists()
    return err[0]


@pytest.mark.parametrize("command", [BATCH, RUN])
def test_a_missing_survey_is_refused_even_for_the_oracle_that_reads_no_radio(capsys, tmp_path, command):
    missing = tmp_path / "nowhere.csv"
    assert f"{missing}: survey file not found" in refused(capsys, tmp_path, *command, "--survey", str(missing))


@pytest.mark.parametrize("command", [BATCH, RUN])
def test_a_malformed_survey_is_refused_naming_its_row(capsys, tmp_path, command):
    survey = tmp_path / "survey.csv"
    survey.write_text("x_m,y_m,source,rss_dbm\n1.0,1.0,A,loud\n")
    line = refused(capsys, tmp_path, *command, "--survey", str(survey))
    assert f"{survey}: row 2, column rss_dbm: expected a reading in dBm, got 'loud'" in line


def test_a_survey_without_the_chosen_source_is_refused(capsys, tmp_path):
    survey = tmp_path / "survey.csv"
    survey.write_text("x_m,y_m,source,rss_dbm\n1.0,1.0,A,-40\n")
    line = refused(capsys, tmp_path, *BATCH, "--source", "B", "--survey", str(survey))
    assert f"{survey}: source: no readings for source 'B'; the survey has A" in line


def test_a_duplicate_key_in_a_world_is_refused_naming_file_key_and_line(capsys, tmp_path):
    world = tmp_path / "dup.yaml"
    world.write_text("name: dup\nwalls:\n  - {from: [0, 0], to: [4, 0]}\nsources:\n  - {name: A, position: [1, 1]}\n"
                     "name: other\n")
    line = refused(capsys, tmp_path, "run", "--world", str(world), "--controller", "oracle")
    assert f"{world}: line 6, column 1: duplicate key 'name' (first on line 1)" in line


def test_a_duplicate_key_in_a_parameter_file_is_refused(capsys, tmp_path):
    params = tmp_path / "p.yaml"
    params.write_text("gacrw:\n  sigma: 1.0\n  sigma: 2.0\n")
    line = refused(capsys, tmp_path, *BATCH[:4], "gacrw", *BATCH[5:], "--params", str(params))
    assert f"{params}: line 3, column 3: duplicate key 'sigma' (first on line 2)" in line


def test_yaml_without_duplicates_reads_as_before():
    assert parse_yaml("a: 1\nb: {a: 2}\nbase: &m {p: 1, q: 2}\nc: {<<: *m, p: 3}\n") == \
        {"a": 1, "b": {"a": 2}, "base": {"p": 1, "q": 2}, "c": {"p": 3, "q": 2}}


@pytest.mark.parametrize("names", ["oracle,", ",oracle", "oracle,,gacrw", " "])
def test_an_empty_controller_name_is_refused(capsys, tmp_path, names):
    argv = BATCH[:4] + [names] + BATCH[5:]
    assert f"--controllers: expected a comma-separated list of names without empty ones, got '{names}'" in \
        refused(capsys, tmp_path, *argv)


def test_generate_world_count_0_is_refused(capsys, tmp_path):
    line = refused(capsys, tmp_path, "generate-world", "--kind", "hall", "--seed", "0", "--count", "0")
    assert "--count: expected a count >= 1, got 0" in line


def test_replay_with_a_negative_tolerance_is_refused(capsys, tmp_path):
    recording = tmp_path / "r.npz"
    line = refused(capsys, tmp_path, "replay", str(recording), "--tolerance", "-1", out=False)
    assert "--tolerance: expected a value >= 0, got -1" in line


@pytest.mark.parametrize("extra,needle", [
    (["--param", "nosuch=1"], "--param: expected [CONTROLLER.]NAME=VALUE naming a parameter of ffs, oracle, bayes, "
                              "got 'nosuch=1'"),
    (["--param", "gacrw.sigma=1"], "--param: 'gacrw' is not a controller of this batch"),
    (["--seeds", "-1"], "--seeds: expected at least 1 seeded trial per source, got -1"),
])
def test_bench_refuses_an_unknown_parameter_and_a_negative_seed_count(capsys, tmp_path, extra, needle):
    assert needle in refused(capsys, tmp_path, "bench", "--world", "corridor", *extra, out=False)


def test_the_ray_backend_without_ray_is_refused_before_the_folder_is_made(capsys, tmp_path, monkeypatch):
    monkeypatch.setitem(sys.modules, "ray", None)  # import ray fails as if it were not installed
    line = refused(capsys, tmp_path, *BATCH, "--backend", "ray")
    assert "--backend: the ray backend needs Ray: pip install 'ffs-bullet[ray]'" in line


def test_gui_on_a_display_that_cannot_be_opened_is_refused(capsys, tmp_path, monkeypatch):
    monkeypatch.setenv("DISPLAY", ":7391")  # set, but no X server answers there
    assert display_problem() is not None
    line = refused(capsys, tmp_path, *RUN, "--gui")
    assert "--gui: no display to show the GUI on (" in line and "run without --gui" in line


def test_gui_without_display_is_refused(capsys, tmp_path, monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    line = refused(capsys, tmp_path, *RUN, "--gui")
    assert "--gui: no display to show the GUI on (DISPLAY is not set): run without --gui" in line


NONE_DECIDER = '''from dataclasses import dataclass
from ffs_bullet.controllers import Controller


@dataclass(frozen=True)
class P:
    pass


class Silent(Controller):
    name = "silent"
    Params = P

    def decide(self, obs):
        return None
'''


def test_a_decide_that_returns_none_is_a_message_naming_the_controller(capsys, tmp_path, monkeypatch):
    (tmp_path / "silent_user.py").write_text(NONE_DECIDER)
    monkeypatch.syspath_prepend(str(tmp_path))
    code = main(["run", "--world", "corridor", "--controller", "silent_user:Silent", "--out", str(tmp_path / "o")])
    err = [line for line in capsys.readouterr().err.splitlines() if line.strip()]
    assert code == 2 and err == ["ffs-bullet: error: controller 'silent_user:Silent': decide() returned None: "
                                 "expected an ffs_bullet.observation.Decision"]


def test_tune_with_the_ray_backend_without_ray_is_refused_before_the_folder_is_made(capsys, tmp_path, monkeypatch):
    pytest.importorskip("optuna")
    monkeypatch.setitem(sys.modules, "ray", None)
    line = refused(capsys, tmp_path, "tune", "--controller", "gacrw", "--backend", "ray")
    assert "--backend: the ray backend needs Ray" in line
