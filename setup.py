"""Build glue for what pyproject.toml cannot say: the top-level ``worlds/`` and ``urdf/`` folders
ship inside the package as ``ffs_bullet.worlds`` and ``ffs_bullet.urdf`` (every subfolder too, so
a new folder of worlds ships without editing this file). The files live in one place only."""

from pathlib import Path

from setuptools import find_namespace_packages, setup

#: Package name -> folder of the source tree it is built from.
DATA_PACKAGES = {"ffs_bullet.worlds": "worlds", "ffs_bullet.urdf": "urdf"}

packages = find_namespace_packages(include=["ffs_bullet", "ffs_bullet.*"], exclude=["*.__pycache__"])
package_data = {}
for package, folder in DATA_PACKAGES.items():
    for sub in [Path(folder), *sorted(p for p in Path(folder).rglob("*") if p.is_dir() and p.name != "__pycache__")]:
        name = ".".join([package, *sub.relative_to(folder).parts])
        packages.append(name)
        package_data[name] = ["*"]

setup(packages=packages, package_dir={"ffs_bullet": "ffs_bullet", **DATA_PACKAGES}, package_data=package_data)
