"""Recordings: write a trial into ``tests/recordings/`` and replay it against a tolerance."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np

from .. import PROJECT_ROOT
from ..errors import InputError
from .outputs import run_with_outputs, trial_stem
from .recording import TICK_FIELDS, load_trajectory
from .trial import TrialSettings, TrialSpec

RECORDINGS_DIR = PROJECT_ROOT / "tests" / "recordings"
#: Replay tolerance on poses, speeds and decisions (m, rad, m/s, rad/s). Replays on one machine
#: are bit-identical; the tolerance absorbs last-bit differences of other CPUs' maths libraries.
TOLERANCE = 1e-6
COMPARED = TICK_FIELDS + ("decision_x", "decision_y", "decision_heading", "decision_step")
#: Fields of recordings made before the believed pose was logged; compared where recorded.
LATER_FIELDS = ("est_x", "est_y", "est_yaw")


def from_plain(cls, data):
    """Rebuild dataclass ``cls`` from the plain data :func:`outputs.describe` wrote."""
    if data is None:
        return None
    kwargs = {}
    for f in dataclasses.fields(cls):
        if f.name not in data:
            continue
        value = data[f.name]
        default = f.default if f.default is not dataclasses.MISSING else None
        if dataclasses.is_dataclass(default) and isinstance(value, dict):
            value = from_plain(type(default), value)
        elif f.name == "radio" and isinstance(value, dict):
            from ..radio import RadioConfig

            value = from_plain(RadioConfig, value)
        elif f.name == "faults" and isinstance(value, dict):
            from .faults import FaultSpec

            value = from_plain(FaultSpec, value)
        elif isinstance(value, list):
            value = _tuples(value)
        kwargs[f.name] = value
    return cls(**kwargs)


def _tuples(value):
    return tuple(_tuples(v) for v in value) if isinstance(value, list) else value


def record(spec: TrialSpec, settings: TrialSettings = TrialSettings(), *, force: bool = False,
           folder: Path = RECORDINGS_DIR):
    """Run ``spec`` and store it as a recording; refuses to overwrite unless ``force``."""
    path = Path(folder) / f"{trial_stem(spec)}.npz"
    if path.exists() and not force:
        raise InputError(f"recording exists: pass --force to re-record it deliberately", source=str(path))
    result = run_with_outputs(spec, settings, path.parent, trajectory_path=path, extra_meta={"recording": True})
    path.with_suffix(".json").unlink(missing_ok=True)  # the summary lives in the recording's meta
    return result, path


def replay(path: str | Path, tolerance: float = TOLERANCE) -> str | None:
    """Rerun a recording; None if it matches within ``tolerance``, else where it first diverged."""
    expected, meta = load_trajectory(path)
    spec = from_plain(TrialSpec, meta["spec"])
    # A recording made before trials had a localization setting drove on the simulator's pose.
    settings = from_plain(TrialSettings, {"localization": {"mode": "truth"}, **meta["settings"]})
    import tempfile

    with tempfile.TemporaryDirectory() as tmp:
        result = run_with_outputs(spec, settings, tmp)
        actual, _ = load_trajectory(result.trajectory_file)
    for name in COMPARED:
        if name in LATER_FIELDS and name not in expected:
            continue
        a, b = expected[name], actual[name]
        n = min(len(a), len(b))
        bad = np.flatnonzero(~np.isclose(a[:n], b[:n], rtol=0.0, atol=tolerance, equal_nan=True))
        if len(bad):
            i = int(bad[0])
            return f"{Path(path).name}: '{name}' diverged at index {i}: recorded {a[i]!r}, replayed {b[i]!r}"
        if len(a) != len(b):
            return f"{Path(path).name}: '{name}' has {len(a)} entries recorded, {len(b)} replayed"
    if meta["result"]["reason"] != result.reason:
        return f"{Path(path).name}: reason recorded '{meta['result']['reason']}', replayed '{result.reason}'"
    return None
