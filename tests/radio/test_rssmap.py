"""``ffs-bullet rss-map``: map, statistics, JSON contract, survey output and bad input."""

import json

import pytest

from ffs_bullet.cli import main
from ffs_bullet.radio import RadioConfig
from ffs_bullet.radio.survey import load_survey
from ffs_bullet.world import load_world


def last_json(out: str) -> dict:
    return json.loads(out.strip().splitlines()[-1])


def test_stats_map_and_json(tmp_path, capsys):
    png = tmp_path / "rss_corridor_A.png"
    assert main(["rss-map", "--world", "corridor", "--source", "A", "--stats", "--out", str(tmp_path), "--json"]) == 0
    out = capsys.readouterr().out
    d = last_json(out)
    for key in ("path_loss_exponent", "shadow_sigma_db", "eps_p01", "local_maxima", "basin_sizes_m2", "rician_k_db"):
        assert key in d
    assert d["world"] == "corridor" and d["source"] == "A" and d["map"] == str(png)
    assert png.stat().st_size > 10_000 and png.read_bytes()[:4] == b"\x89PNG"
    assert "path_loss_exponent:" in out and "local_maxima:" in out  # the human-readable report


def test_several_sources_get_a_map_each_and_a_survey(tmp_path, capsys):
    csv = tmp_path / "survey_corridor.csv"
    args = ["rss-map", "--world", "corridor", "--source", "all", "--out", str(tmp_path), "--write-survey", "--json"]
    assert main(args) == 0
    d = last_json(capsys.readouterr().out)
    assert set(d["sources"]) == {"A", "B"} and d["survey"] == str(csv)
    assert (tmp_path / "rss_corridor_A.png").exists() and (tmp_path / "rss_corridor_B.png").exists()
    cells = load_survey(csv, load_world("corridor"))
    assert set(cells) == {"A", "B"} and all(c.count.min() == RadioConfig().readings_per_position
                                            for c in cells.values())


def test_radio_settings_file_is_used_and_checked(tmp_path, capsys):
    good, bad = tmp_path / "good.yaml", tmp_path / "bad.yaml"
    good.write_text("shadow_sigma_db: 0\n")
    bad.write_text("shadow_sigma: 0\n")
    out = ["--out", str(tmp_path)]
    assert main(["rss-map", "--world", "corridor", "--source", "B", "--stats", "--radio", str(good), "--json", *out]) == 0
    flat = last_json(capsys.readouterr().out)
    assert main(["rss-map", "--world", "corridor", "--source", "B", "--stats", "--json", *out]) == 0
    assert last_json(capsys.readouterr().out)["shadow_sigma_db"] != flat["shadow_sigma_db"]
    assert main(["rss-map", "--world", "corridor", "--stats", "--radio", str(bad), *out]) == 2
    assert "did you mean 'shadow_sigma_db'" in capsys.readouterr().err


@pytest.mark.parametrize("args, message", [
    (["--source", "Z"], "unknown source 'Z'"),
    (["--world", "nowhere"], "unknown world 'nowhere'"),
    (["--seed", "-1", "--write-survey"], "--seed: expected a non-negative integer"),
])
def test_bad_input_is_one_line_and_exit_2(capsys, tmp_path, args, message):
    assert main(["rss-map", "--world", "corridor", "--stats", "--out", str(tmp_path), *args]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and message in err[0]
