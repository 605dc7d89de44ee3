"""``ffs-bullet worlds`` lists every shipped world with its floor area, sources and description."""

import json
import subprocess
import sys
from pathlib import Path

from ffs_bullet.cli import main

ROOT = Path(__file__).resolve().parents[2]


def test_every_shipped_world_is_listed_with_its_area_and_sources(capsys):
    assert main(["worlds", "--json"]) == 0
    rows = {r["name"]: r for r in json.loads(capsys.readouterr().out.strip().splitlines()[-1])["worlds"]}
    assert set(rows) == {p.stem for p in (ROOT / "worlds").glob("*.yaml")}
    corridor = rows["corridor"]
    # 30 m x 2 m between wall centre lines, walls 0.15 m thick: the inside is 29.85 m x 1.85 m
    assert corridor["area_m2"] == round(29.85 * 1.85, 1)
    assert corridor["sources"] == ["A", "B"]
    assert corridor["description"] == "A straight 30 m corridor, 2 m between wall centre lines; the simplest case."
    assert rows["office"]["sources"] == ["A", "B", "C", "D"]
    assert rows["office"]["description"].endswith("meeting room on its south side.")


def test_the_table_has_a_line_per_world(capsys):
    assert main(["worlds"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].split()[:3] == ["world", "floor", "m2"]
    assert [line.split()[0] for line in lines[1:4]] == ["corridor", "office", "steinman6"]
    assert lines[1].split()[1:3] == ["55.2", "A,B"]


def test_worlds_do_not_depend_on_the_current_directory(tmp_path):
    code = "import sys; from ffs_bullet.cli import main; sys.exit(main(['run', '--world', 'corridor', " \
           "'--controller', 'oracle', '--out', 'run', '--json']))"
    done = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert json.loads(done.stdout.strip().splitlines()[-1])["success"]
    assert (tmp_path / "run" / "corridor_A_oracle_s0_t0.npz").is_file()
