"""Trajectory logs (``.npz``) and the recordings that regression tests replay.

A trajectory file holds, per control tick: ``t`` (s), the true pose ``x``, ``y`` (m), ``yaw``
(rad), the commanded ``v`` (m/s) and ``omega`` (rad/s), wheel speeds ``wheel_left``/``wheel_right``
(rad/s) and the believed pose ``est_x``, ``est_y`` (m), ``est_yaw`` (rad); per decision:
``decision_t``, the believed pose ``decision_x/y/yaw``, the commanded
``decision_heading`` (rad) and ``decision_step`` (m), the aim point ``decision_target`` (m; the
decision's own position where ``decision_has_target`` is false), the ``decision_mode`` (string),
the RSS mean and count ``decision_rss_mean`` (dBm, averaged as powers; -inf without a reading)
/ ``decision_rss_n``, and the scan's ``decision_scan_min`` (m). No array holds NaN, so equal runs
compare equal. ``meta`` is a JSON string with the trial's specification, settings and result.
Files are written atomically (temporary file, then rename), so a kill never leaves half a file.
"""

from __future__ import annotations

import io
import json
import math
from pathlib import Path

import numpy as np

from ..observation import mean_dbm
from .files import atomic_write

TICK_FIELDS = ("t", "x", "y", "yaw", "v", "omega", "wheel_left", "wheel_right", "est_x", "est_y", "est_yaw")


class TrajectoryLog:
    """Collects a trial's ticks and decisions; :meth:`save` writes them as one ``.npz``."""

    def __init__(self, keep_frames: bool = False):
        self.ticks: list[tuple] = []
        self.decisions: list[dict] = []
        self.keep_frames = keep_frames
        self.frames: list[dict] = []  # per decision, for figures: pose, laser hits, the controller's snapshot

    def tick(self, t, pose, v, omega, left, right, estimate) -> None:
        """One control tick: the true ``pose`` and the believed ``estimate`` (x, y, yaw) at time ``t``."""
        self.ticks.append((t, pose[0], pose[1], pose[2], v, omega, left, right, estimate[0], estimate[1], estimate[2]))

    def decision(self, obs, decision, controller) -> None:
        rss = np.asarray(obs.rss, dtype=float)
        finite = rss[np.isfinite(rss)]
        rss_mean = mean_dbm(finite)
        target = decision.target if decision.target is not None else obs.pose[:2]
        scan_min = float(obs.scan.ranges.min()) if obs.scan is not None and len(obs.scan.ranges) else math.nan
        self.decisions.append({
            "t": obs.time, "x": obs.pose[0], "y": obs.pose[1], "yaw": obs.pose[2],
            "heading": decision.heading, "step": decision.step_length, "target_x": target[0], "target_y": target[1],
            "has_target": decision.target is not None,
            "mode": decision.mode, "rss_mean": rss_mean if finite.size else -math.inf,
            "rss_n": int(finite.size), "scan_min": scan_min})
        if self.keep_frames:
            hits = obs.scan.hit_points() if obs.scan is not None else np.empty((0, 2))
            self.frames.append({"step": obs.step, "time": obs.time, "pose": list(obs.pose), "scan": hits,
                                **controller.snapshot()})

    def arrays(self) -> dict[str, np.ndarray]:
        ticks = np.array(self.ticks, dtype=float).reshape(-1, len(TICK_FIELDS))
        out = {name: ticks[:, i] for i, name in enumerate(TICK_FIELDS)}
        d = self.decisions
        for key in ("t", "x", "y", "yaw", "heading", "step", "rss_mean", "scan_min"):
            out[f"decision_{key}"] = np.array([row[key] for row in d], dtype=float)
        out["decision_target"] = np.array([[row["target_x"], row["target_y"]] for row in d], dtype=float).reshape(-1, 2)
        out["decision_has_target"] = np.array([row["has_target"] for row in d], dtype=bool)
        out["decision_rss_n"] = np.array([row["rss_n"] for row in d], dtype=np.int64)
        out["decision_mode"] = np.array([row["mode"] for row in d], dtype=str)
        return out

    def save(self, path: str | Path, meta: dict) -> Path:
        """Write the log and ``meta`` (JSON-able) to ``path`` atomically."""
        arrays = self.arrays()
        arrays["meta"] = np.array(json.dumps(meta, sort_keys=True, default=_json_default))
        return save_npz_atomic(path, arrays)


def save_npz_atomic(path: str | Path, arrays: dict[str, np.ndarray]) -> Path:
    """``np.savez_compressed`` of ``arrays``, written to ``path`` atomically."""
    buffer = io.BytesIO()
    np.savez_compressed(buffer, **arrays)
    return atomic_write(path, buffer.getvalue())


def load_trajectory(path: str | Path) -> tuple[dict[str, np.ndarray], dict]:
    """(arrays, meta) of a trajectory or recording file."""
    with np.load(path, allow_pickle=False) as data:
        arrays = {k: data[k] for k in data.files if k != "meta"}
        meta = json.loads(str(data["meta"])) if "meta" in data.files else {}
    return arrays, meta


def _json_default(value):
    if hasattr(value, "item"):
        return value.item()
    if hasattr(value, "tolist"):
        return value.tolist()
    if hasattr(value, "__dict__"):
        return value.__dict__
    return str(value)
