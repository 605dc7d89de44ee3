"""``ffs-bullet plot TRIAL.npz`` redraws a saved trial; ``run`` names every file it wrote."""

import json
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from ffs_bullet.cli import main
from ffs_bullet.figures.animation import decision_frames

RECORDING = Path(__file__).resolve().parents[1] / "recordings" / "corridor_A_oracle_s1_t0.npz"


def cli(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, [line for line in err.splitlines() if line.strip()]


def test_decision_frames_are_the_decisions_of_the_file():
    arrays = {"decision_t": np.array([0.0, 1.5]), "decision_x": np.array([1.0, 2.0]),
              "decision_y": np.array([0.5, 0.6]), "decision_yaw": np.array([0.0, 0.1])}
    assert decision_frames(arrays) == [{"step": 0, "time": 0.0, "pose": [1.0, 0.5, 0.0], "scan": []},
                                       {"step": 1, "time": 1.5, "pose": [2.0, 0.6, 0.1], "scan": []}]
    assert decision_frames({}) == []


def test_plot_redraws_a_recording_and_says_what_it_lacks(capsys, tmp_path):
    code, out, _ = cli(capsys, "plot", str(RECORDING), "--out", str(tmp_path), "--animate", "--json")
    d = json.loads(out.strip().splitlines()[-1])
    assert code == 0 and d["frames"] is False and "no per-decision frames" in d["note"]
    assert d["plot_file"] == str(tmp_path / "corridor_A_oracle_s1_t0.png")
    assert Image.open(d["plot_file"]).format == "PNG"
    decisions = len(np.load(RECORDING)["decision_t"])
    gif = Image.open(d["animation_file"])
    assert gif.format == "GIF" and gif.n_frames == decisions + 1  # a frame per decision, the end held


def test_plot_prints_the_note_and_the_files(capsys, tmp_path):
    code, out, _ = cli(capsys, "plot", str(RECORDING), "--out", str(tmp_path))
    lines = out.splitlines()
    assert code == 0 and lines[0].startswith("note: the file keeps no per-decision frames")
    assert lines[1:] == [f"plot: {tmp_path / 'corridor_A_oracle_s1_t0.png'}"]


@pytest.mark.parametrize("content, needle", [(None, "no such file"), (b"not a zip", "not a trajectory file"),
                                             ("arrays", "not a trajectory file")])
def test_a_file_that_is_no_trajectory_is_one_line_exit_2_before_any_output(capsys, tmp_path, content, needle):
    bad = tmp_path / "bad.npz"
    if content == "arrays":
        np.savez(bad, x=np.zeros(3))
    elif content is not None:
        bad.write_bytes(content)
    code, out, err = cli(capsys, "plot", str(bad), "--out", str(tmp_path / "o"))
    assert code == 2 and out == "" and len(err) == 1 and err[0].startswith(f"ffs-bullet: error: {bad}: {needle}")
    assert not (tmp_path / "o").exists()


def test_run_names_every_file_it_wrote(capsys, tmp_path):
    code, out, _ = cli(capsys, "run", "--world", "corridor", "--controller", "oracle", "--out", str(tmp_path),
                       "--plot")
    stem = tmp_path / "corridor_A_oracle_s0_t0"
    assert code == 0
    assert out.splitlines()[1:] == [f"trajectory: {stem}.npz", f"summary: {stem}.json", f"plot: {stem}.png"]
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(Path(f"{stem}{s}").name for s in (".npz", ".json",
                                                                                                  ".png"))
    code, out, _ = cli(capsys, "run", "--world", "corridor", "--controller", "oracle", "--out", str(tmp_path),
                       "--json")
    d = json.loads(out.strip().splitlines()[-1])
    assert (d["trajectory_file"], d["summary_file"]) == (f"{stem}.npz", f"{stem}.json")
    assert "plot_file" not in d and json.loads(Path(d["summary_file"]).read_text())["success"] is True
