"""The wheel carries the package and, inside it, every file of the top-level worlds/ and urdf/; wheel
and sdist carry the LICENSE and the project URLs; the sdist carries the docs."""

import email
import importlib.util
import shutil
import subprocess
import sys
import tarfile
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def test_the_wheel_ships_worlds_and_urdf_inside_the_package(tmp_path):
    tree = tmp_path / "src"
    for name in ("pyproject.toml", "setup.py", "README.md", "LICENSE"):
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
    (license_file,) = [n for n in names if n.endswith(".dist-info/licenses/LICENSE")]
    metadata = email.message_from_bytes(zipfile.ZipFile(wheel).read(license_file.replace("licenses/LICENSE",
                                                                                         "METADATA")))
    assert metadata["License-Expression"] == "MIT" and metadata["License-File"] == "LICENSE"
    assert sorted(metadata.get_all("Project-URL")) == [
        "Documentation, https://github.com/ffs-bullet/ffs_bullet/tree/main/docs",
        "Homepage, https://github.com/ffs-bullet/ffs_bullet", "Source, https://github.com/ffs-bullet/ffs_bullet"]


def test_the_license_is_mit_and_declared_for_wheel_and_sdist():
    text = (ROOT / "LICENSE").read_text()
    assert text.startswith("MIT License\n\nCopyright (c) 2026 the ffs_bullet developers\n")
    assert "THE SOFTWARE IS PROVIDED \"AS IS\"" in text
    tomllib = pytest.importorskip("tomllib")  # Python 3.11+
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    assert project["license"] == "MIT" and project["license-files"] == ["LICENSE"]
    assert set(project["urls"]) == {"Homepage", "Documentation", "Source"}


def test_the_sdist_is_told_to_carry_the_docs():
    lines = (ROOT / "MANIFEST.in").read_text().splitlines()
    assert "graft docs" in lines


@pytest.mark.slow
@pytest.mark.skipif(importlib.util.find_spec("build") is None, reason="needs the 'build' package")
def test_the_sdist_carries_license_and_every_docs_file(tmp_path):
    done = subprocess.run([sys.executable, "-m", "build", "--sdist", "-o", str(tmp_path), str(ROOT)],
                          capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr[-2000:]
    (sdist,) = tmp_path.glob("*.tar.gz")
    names = {n.split("/", 1)[1] for n in tarfile.open(sdist).getnames() if "/" in n}
    assert "LICENSE" in names
    docs = [p.relative_to(ROOT).as_posix() for p in (ROOT / "docs").rglob("*") if p.is_file()]
    assert docs and set(docs) <= names
