import json

import numpy as np
import pytest

from ffs_bullet.cli import main


def test_run_json_reports_the_localization_and_its_pose_error(capsys, tmp_path):
    code = main(["run", "--world", "corridor", "--controller", "oracle", "--source", "B", "--seed", "2",
                 "--localization", "odometry", "--out", str(tmp_path), "--json"])
    out, _ = capsys.readouterr()
    assert code == 0
    d = json.loads(out.strip().splitlines()[-1])
    assert d["localization"] == "odometry"
    assert set(d["pose_error_m"]) == {"p50", "p95", "max"} and set(d["heading_error_rad"]) == {"p95"}
    assert 0 < d["pose_error_m"]["p50"] <= d["pose_error_m"]["p95"] <= d["pose_error_m"]["max"]
    with np.load(d["trajectory_file"]) as t:
        err = np.hypot(t["est_x"] - t["x"], t["est_y"] - t["y"])
        assert d["pose_error_m"]["max"] == pytest.approx(err.max())
        assert json.loads(str(t["meta"]))["settings"]["localization"]["mode"] == "odometry"


@pytest.mark.parametrize("command", ["run", "batch", "tune"])
def test_an_unknown_localization_is_a_one_line_error(capsys, command):
    code = main([command, "--localization", "scan_matching"])
    _, err = capsys.readouterr()
    assert code == 2
    assert "--localization: unknown localization 'scan_matching' (did you mean 'scan-matching'?)" in err
    assert len(err.strip().splitlines()) == 1


def test_plot_adds_the_believed_path_and_a_pose_error_panel(capsys, tmp_path):
    from matplotlib.image import imread

    heights = {}
    for mode in ("truth", "odometry"):
        code = main(["run", "--world", "corridor", "--controller", "oracle", "--source", "B", "--seed", "2",
                     "--localization", mode, "--out", str(tmp_path / mode), "--plot"])
        assert code == 0
        heights[mode] = imread(tmp_path / mode / "corridor_B_oracle_s2_t0.png").shape[0]
    capsys.readouterr()
    assert heights["odometry"] > heights["truth"] + 150  # the error panel below the plan
