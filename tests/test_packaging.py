"""The wheel carries the package and, inside it, every file of the top-level worlds/ and urdf/."""

import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_the_wheel_ships_worlds_and_urdf_inside_the_package(tmp_path):
    tree = tmp_path / "src"
    for name in ("pyproject.toml", "setup.py", "README.md"):
        shutil.copy(ROOT / name, tree / name if tree.exists() else (tree.mkdir() or tree / name))
    for name in ("ffs_bullet", "worlds", "urdf"):
        shutil.copytree(ROOT / name, tree / name, ignore=shutil.ignore_patterns("__pycache__"))
    done = subprocess.run([sys.executable, "-m", "pip", "wheel", "-q", "--no-deps", "-w", str(tmp_path / "dist"),
                           str(tree)], capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr[-2000:]
    (wheel,) = (tmp_path / "dist").glob("*.whl")
    names = set(zipfile.ZipFile(wheel).namelist())
    for folder in ("worlds", "urdf"):
        files = [p for p in (ROOT / folder).rglob("*") if p.is_file() and "__pycache__" not in p.parts]
        assert files
        for p in files:
            assert f"ffs_bullet/{p.relative_to(ROOT).as_posix()}" in names
    for p in (ROOT / "ffs_bullet").rglob("*.py"):
        assert p.relative_to(ROOT).as_posix() in names
    assert not any(n.startswith(("worlds/", "urdf/", "tests/")) for n in names)
