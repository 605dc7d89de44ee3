"""A rejected command leaves no empty output folder behind, and names never lead outside --out."""

import yaml

from ffs_bullet.cli import main
from ffs_bullet.world import resolve_world


def test_a_run_refused_after_its_folder_was_made_leaves_none(capsys, tmp_path):
    out = tmp_path / "a" / "b"
    code = main(["run", "--world", "corridor", "--controller", "oracle", "--start", "25,1", "--out", str(out)])
    assert code == 2 and "min_distance" in capsys.readouterr().err
    assert not (tmp_path / "a").exists()


def test_a_refused_command_keeps_a_folder_that_was_there(capsys, tmp_path):
    code = main(["run", "--world", "corridor", "--controller", "oracle", "--start", "25,1", "--out", str(tmp_path)])
    assert code == 2 and tmp_path.is_dir()


def test_a_batch_with_a_bad_suite_leaves_no_folder(capsys, tmp_path):
    suite = tmp_path / "suite.yaml"
    suite.write_text("worlds: nothing\n")
    code = main(["batch", "--suite", str(suite), "--controllers", "oracle", "--trials", "1", "--out",
                 str(tmp_path / "batch")])
    assert code == 2 and capsys.readouterr().err.startswith("ffs-bullet: error: ")
    assert not (tmp_path / "batch").exists()


def test_a_world_name_that_would_escape_is_refused_before_any_file(capsys, tmp_path):
    doc = yaml.safe_load(resolve_world("corridor").read_text())
    doc["name"] = "../../escaped"
    world = tmp_path / "esc.yaml"
    world.write_text(yaml.safe_dump(doc))
    out = tmp_path / "x" / "y" / "z"
    for argv in (["rss-map"], ["run", "--controller", "oracle"], ["batch", "--controllers", "oracle", "--trials", "1"]):
        code = main([*argv, "--world", str(world), "--out", str(out)])
        err = capsys.readouterr().err
        assert code == 2 and "name: expected a name of letters, digits" in err, err
    assert not (tmp_path / "x").exists() and not list(tmp_path.rglob("*escaped*"))


def test_outputs_name_a_world_by_its_name_not_its_file(capsys, tmp_path):
    doc = yaml.safe_load(resolve_world("corridor").read_text())
    doc["name"] = "hall-2"
    world = tmp_path / "some file.yaml"
    world.write_text(yaml.safe_dump(doc))
    code = main(["run", "--world", str(world), "--controller", "oracle", "--seed", "1", "--out", str(tmp_path / "o")])
    assert code == 0
    assert sorted(p.name for p in (tmp_path / "o").iterdir()) == ["hall-2_A_oracle_s1_t0.json",
                                                                  "hall-2_A_oracle_s1_t0.npz"]
