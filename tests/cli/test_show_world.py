"""``ffs-bullet show-world``: a world validated, described and drawn without a trial."""

import json

import pytest
import yaml

from ffs_bullet.cli import main
from ffs_bullet.world import load_world, resolve_world

SEALED = {"name": "sealed",
          "walls": [{"polyline": [[0, 0], [12, 0], [12, 5], [0, 5]], "closed": True}, {"from": [6, 0], "to": [6, 5]}],
          "sources": [{"name": "A", "position": [1.5, 2.5]}, {"name": "B", "position": [10.5, 2.5]}]}


def show(capsys, *argv):
    code = main(["show-world", *argv])
    out, err = capsys.readouterr()
    return code, out, err


def test_json_names_the_world_its_area_sources_and_figure(capsys, tmp_path):
    code, out, _ = show(capsys, "steinman6", "--out", str(tmp_path), "--json")
    assert code == 0
    d = json.loads(out.strip().splitlines()[-1])
    plan = load_world("steinman6")
    assert d["world"] == "steinman6" and d["file"] == str(resolve_world("steinman6").resolve())
    assert d["area_m2"] == pytest.approx(plan.free_space.area, abs=0.01)
    assert [s["name"] for s in d["sources"]] == ["A", "B", "C"]
    assert [s["position"] for s in d["sources"]] == [[4.5, 1.1], [29.9, 12.5], [11.1, 7.2]]
    assert all(s["reachable"] and s["start_area_m2"] > 50 for s in d["sources"])
    assert d["figure"] == str((tmp_path / "steinman6.png").resolve())
    assert (tmp_path / "steinman6.png").read_bytes()[:4] == b"\x89PNG"


def test_a_world_file_is_drawn_under_its_name_and_its_start_regions_are_per_source(capsys, tmp_path):
    path = tmp_path / "two-rooms.yaml"
    path.write_text(yaml.safe_dump(SEALED))
    code, out, _ = show(capsys, str(path), "--out", str(tmp_path / "w"))
    assert code == 0
    assert "sealed" in out and "source A at (1.5, 2.5): reachable from the start region" in out
    assert (tmp_path / "w" / "sealed.png").exists() and not (tmp_path / "w" / "two-rooms.png").exists()
    code, out, _ = show(capsys, "corridor", "--out", str(tmp_path / "w"), "--json")
    d = json.loads(out.strip().splitlines()[-1])
    assert d["fixed_starts"] == [[3.0, 1.0]] and all(s["start_area_m2"] is None for s in d["sources"])


def test_a_bad_world_is_one_line_and_exit_2_with_no_folder_left(capsys, tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump({**SEALED, "start": {"positions": [[3.0, 2.5]]}}))
    code, out, err = show(capsys, str(path), "--out", str(tmp_path / "w"))
    assert code == 2 and "cannot reach source 'B'" in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "w").exists()
