"""Recordings: write a trial into a folder (the project's are in ``tests/recordings/``) and
replay it: rerun it from what the recording holds and compare, within a tolerance.

A recording holds the trial's specification (world, source, controller as it was named: a
built-in name, an import path or an entry-point name; parameters, seed, trial), its settings,
and, for a world given as a file, that file's document, so the replay does not depend on where
the file is. Shipped worlds are read again by name, so a change to them shows in the replay.
"""

from __future__ import annotations

import dataclasses
import tempfile
from pathlib import Path

import numpy as np

from .. import SOURCE_ROOT
from ..config import load_yaml
from ..errors import InputError
from ..world import load_world, parse_world, resolve_world, world_names
from .outputs import run_with_outputs, trial_stem
from .recording import TICK_FIELDS, load_trajectory
from .trial import TrialSettings, TrialSpec

#: The project's recordings, inside a source checkout (None when the package is installed).
RECORDINGS_DIR = SOURCE_ROOT / "tests" / "recordings" if SOURCE_ROOT else None
#: Replay tolerance on poses, speeds and decisions (m, rad, m/s, rad/s). Replays on one machine
#: are bit-identical; the tolerance absorbs last-bit differences of other CPUs' maths libraries.
TOLERANCE = 1e-6
DECISION_FIELDS = ("decision_x", "decision_y", "decision_heading", "decision_step")
COMPARED = TICK_FIELDS + DECISION_FIELDS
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


def recording_path(spec: TrialSpec, folder: str | Path) -> Path:
    """Where :func:`record` writes ``spec``'s recording in ``folder``."""
    return Path(folder) / f"{trial_stem(spec, load_world(spec.world).name)}.npz"


def check_new(path: Path, force: bool) -> None:
    """Refuse to overwrite the recording at ``path`` unless ``force``."""
    if path.exists() and not force:
        raise InputError("recording exists: pass --force to re-record it deliberately", source=str(path))


def record(spec: TrialSpec, settings: TrialSettings, folder: str | Path, *, force: bool = False):
    """Run ``spec`` and store it as a recording in ``folder``; refuses to overwrite unless ``force``."""
    path = recording_path(spec, folder)
    check_new(path, force)
    shipped = spec.world in world_names()
    extra = {"recording": True, "world_document": None if shipped else load_yaml(resolve_world(spec.world))}
    result = run_with_outputs(spec, settings, path.parent, trajectory_path=path, extra_meta=extra)
    path.with_suffix(".json").unlink(missing_ok=True)  # the summary lives in the recording's meta
    return result, path


@dataclasses.dataclass(frozen=True)
class Divergence:
    """Where a replay first left its recording: ``quantity`` at ``index`` (sim time ``time`` s)."""

    quantity: str
    index: int | None
    time: float | None
    recorded: object
    replayed: object

    def __str__(self) -> str:
        where = f" at index {self.index}" if self.index is not None else ""
        when = f" (t = {self.time:.2f} s)" if self.time is not None else ""
        return f"'{self.quantity}' diverged{where}{when}: recorded {self.recorded!r}, replayed {self.replayed!r}"


def read_recording(path: str | Path) -> tuple[dict, dict]:
    """(arrays, meta) of a recording; a one-line InputError for a file that is not one."""
    try:
        arrays, meta = load_trajectory(path)
    except FileNotFoundError:
        raise InputError("file not found", source=str(path)) from None
    except (OSError, ValueError, EOFError) as exc:
        raise InputError(f"not a recording ({type(exc).__name__})", source=str(path)) from None
    missing = [f for f in COMPARED if f not in arrays and f not in LATER_FIELDS]
    if not {"spec", "settings", "result"} <= set(meta) or missing:
        raise InputError("not a recording (no trial specification or trajectory in it)", source=str(path))
    return arrays, meta


def rerun(path: str | Path) -> tuple[dict, dict, dict, object]:
    """Run a recording's trial again: (recorded arrays, meta, replayed arrays, replayed result)."""
    expected, meta = read_recording(path)
    spec = from_plain(TrialSpec, meta["spec"])
    # A recording made before trials had a localization setting drove on the simulator's pose.
    settings = from_plain(TrialSettings, {"localization": {"mode": "truth"}, **meta["settings"]})
    document = meta.get("world_document")
    plan = parse_world(document, f"{path} (world {spec.world})") if document is not None else load_world(spec.world)
    with tempfile.TemporaryDirectory() as tmp:
        result = run_with_outputs(spec, settings, tmp, plan=plan)
        actual, _ = load_trajectory(result.trajectory_file)
    return expected, meta, actual, result


def first_divergence(expected: dict, actual: dict, tolerance: float = TOLERANCE) -> Divergence | None:
    """The earliest (in sim time) quantity of :data:`COMPARED` that differs by more than
    ``tolerance``, or that has another number of entries; None if none does."""
    found = []
    for order, name in enumerate(COMPARED):
        if name in LATER_FIELDS and name not in expected:
            continue
        a, b = expected[name], actual[name]
        times = expected["t"] if name in TICK_FIELDS else expected["decision_t"]
        n = min(len(a), len(b))
        bad = np.flatnonzero(~np.isclose(a[:n], b[:n], rtol=0.0, atol=tolerance, equal_nan=True))
        if len(bad):
            i = int(bad[0])
            found.append((float(times[i]), order, Divergence(name, i, float(times[i]), a[i].item(), b[i].item())))
        elif len(a) != len(b):
            t = float(times[n]) if n < len(times) else (float(times[-1]) if len(times) else 0.0)
            found.append((t, order, Divergence(f"{name} entries", None, None, len(a), len(b))))
    return min(found, key=lambda f: f[:2])[2] if found else None


def check(path: str | Path, tolerance: float = TOLERANCE) -> Divergence | None:
    """Rerun a recording; None if it matches within ``tolerance``, else where it first diverged
    (the trajectory and decisions, then the trial's ending)."""
    expected, meta, actual, result = rerun(path)
    divergence = first_divergence(expected, actual, tolerance)
    if divergence is None and meta["result"]["reason"] != result.reason:
        divergence = Divergence("reason", None, None, meta["result"]["reason"], result.reason)
    return divergence


def replay(path: str | Path, tolerance: float = TOLERANCE) -> str | None:
    """Rerun a recording; None if it matches within ``tolerance``, else a line saying where it
    first diverged."""
    divergence = check(path, tolerance)
    return None if divergence is None else f"{Path(path).name}: {divergence}"
