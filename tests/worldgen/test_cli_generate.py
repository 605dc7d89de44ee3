"""``ffs-bullet generate-world``: files, the JSON contract and one-line errors."""

import json

import pytest
import yaml

from ffs_bullet.cli import main
from ffs_bullet.world import load_world


def run_cli(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_count_writes_consecutive_seeds_and_json(capsys, tmp_path):
    code, out, _ = run_cli(capsys, "generate-world", "--kind", "office", "--seed", "7", "--count", "3",
                           "--out", str(tmp_path / "w"), "--json")
    assert code == 0
    d = json.loads(out.strip().splitlines()[-1])
    assert [e["seed"] for e in d["worlds"]] == [7, 8, 9]
    for e in d["worlds"]:
        assert {"file", "kind", "seed", "area_m2", "sources", "rooms", "doorways"} <= set(e)
        plan = load_world(e["file"])
        assert plan.name == f"office_{e['seed']}" and e["kind"] == "office"
        assert abs(e["area_m2"] - plan.free_space.area) < 0.01
        assert [s["name"] for s in e["sources"]] == list(plan.source_names)
        doc = yaml.safe_load(open(e["file"]))
        assert [s["position"] for s in doc["sources"]] == [s["position"] for s in e["sources"]]
    assert sorted(p.name for p in (tmp_path / "w").iterdir()) == ["office_7.yaml", "office_8.yaml", "office_9.yaml"]


def test_same_arguments_same_files(capsys, tmp_path):
    for d in ("a", "b"):
        assert run_cli(capsys, "generate-world", "--kind", "hallway", "--seed", "2", "--count", "2",
                       "--out", str(tmp_path / d))[0] == 0
    for name in ("hallway_2.yaml", "hallway_3.yaml"):
        assert (tmp_path / "a" / name).read_bytes() == (tmp_path / "b" / name).read_bytes()


@pytest.mark.parametrize("extra,needle", [
    (["--kind", "ofice"], "--kind: unknown kind 'ofice' (did you mean 'office'?)"),
    (["--kind", "hall", "--count", "-1"], "--count: expected a count >= 1, got -1"),
    (["--kind", "hall", "--count", "0"], "--count: expected a count >= 1, got 0"),
    (["--kind", "hall", "--seed", "-4"], "--seed: expected an integer seed"),
])
def test_bad_arguments_one_line_exit_2(capsys, tmp_path, extra, needle):
    argv = ["generate-world", "--seed", "0", "--out", str(tmp_path)] + extra
    code, _, err = run_cli(capsys, *argv)
    lines = [line for line in err.splitlines() if line.strip()]
    assert code == 2 and len(lines) == 1 and needle in lines[0], err


def test_out_that_is_a_file_is_refused_before_any_work(capsys, tmp_path):
    f = tmp_path / "taken"
    f.write_text("x")
    code, _, err = run_cli(capsys, "generate-world", "--kind", "hall", "--seed", "0", "--out", str(f))
    assert code == 2 and "taken: --out: is a file: expected a folder" in err and f.read_text() == "x"
