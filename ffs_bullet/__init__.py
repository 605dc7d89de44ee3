"""ffs_bullet: a PyBullet testbed for indoor radio-source search (Force Field Search and baselines)."""

from importlib.metadata import PackageNotFoundError, version as _version
from importlib.util import find_spec
from pathlib import Path

try:
    __version__ = _version("ffs-bullet")
except PackageNotFoundError:  # running from a source tree that was not installed
    __version__ = "0.0.0+source"


def _shipped(name: str) -> Path:
    """The folder of the shipped data package ``ffs_bullet.<name>`` (built from the top-level
    ``<name>/`` folder), wherever the package is installed: a wheel, or an editable checkout."""
    spec = find_spec(f"{__name__}.{name}")
    if spec is None or not spec.submodule_search_locations:
        raise ImportError(f"{__name__}.{name} is missing: reinstall ffs-bullet (pip install ffs-bullet)")
    return Path(next(iter(spec.submodule_search_locations)))


def _source_checkout() -> Path | None:
    """The root of the source checkout this package runs from, or None when it is installed."""
    root = Path(__file__).resolve().parent.parent
    return root if (root / "pyproject.toml").is_file() and (root / "tests").is_dir() else None


#: The shipped world files (``worlds/*.yaml``; scenario sets in ``worlds/scenarios/``).
WORLDS_DIR = _shipped("worlds")
#: The shipped robot descriptions (``urdf/``).
URDF_DIR = _shipped("urdf")
#: The source checkout (with ``tests/recordings/``) when running from one, else None.
SOURCE_ROOT = _source_checkout()
