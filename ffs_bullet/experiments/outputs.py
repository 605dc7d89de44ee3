"""Running one trial with its outputs: the trajectory file, a JSON summary and an optional plot."""

from __future__ import annotations

import dataclasses
import hashlib
import json
import re
from pathlib import Path

from .. import __version__
from ..world import FloorPlan, load_world
from .recording import TrajectoryLog
from .trial import TrialResult, TrialSettings, TrialSpec, run_trial


def describe(obj):
    """Plain data (dicts, lists, numbers, strings) for a dataclass tree, for metadata and hashes."""
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        return {f.name: describe(getattr(obj, f.name)) for f in dataclasses.fields(obj)}
    if isinstance(obj, (list, tuple)):
        return [describe(v) for v in obj]
    if isinstance(obj, dict):
        return {str(k): describe(v) for k, v in obj.items()}
    return obj


def config_hash(spec: TrialSpec, settings: TrialSettings) -> str:
    """A short hash of everything that determines a trial (spec and settings, not the version)."""
    text = json.dumps({"spec": describe(spec), "settings": describe(settings)}, sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def result_record(result: TrialResult) -> dict:
    """A trial's result as the ``run`` JSON and the trial's ``.json`` file give it: with the
    package version that ran it."""
    return {**result.to_dict(), "version": __version__}


def trial_stem(spec: TrialSpec, world: str) -> str:
    """The file name stem of a trial's outputs in the world named ``world`` (its checked
    ``name``, whatever file it came from); a controller named by import path (``pkg.mod:Class``)
    appears as ``pkg.mod-Class``."""
    controller = re.sub(r"[^\w.-]+", "-", spec.controller)
    return f"{world}_{spec.source}_{controller}_s{spec.seed}_t{spec.trial}"


def run_with_outputs(spec: TrialSpec, settings: TrialSettings, out_dir: str | Path, *, plot: bool = False,
                     animate: str | None = None, trajectory_path: str | Path | None = None,
                     extra_meta: dict | None = None, plan: FloorPlan | None = None) -> TrialResult:
    """Run a trial, write its trajectory (``.npz``) and summary (``.json``) into ``out_dir`` and,
    with ``plot``, a PNG of the trajectory (with the controller's layers where it has them); with
    ``animate`` ('gif' or 'mp4'), a movie of it. Returns the result with ``trajectory_file`` set
    (and ``info["summary_file"]``, ``info["plot_file"]``, ``info["animation_file"]``). ``plan`` is the world if it is
    already loaded (a recording's own document)."""
    plan = plan or load_world(spec.world)
    out_dir = Path(out_dir)
    log = TrajectoryLog(keep_frames=plot or bool(animate))
    result = run_trial(spec, settings, plan=plan, log=log)
    path = Path(trajectory_path) if trajectory_path else out_dir / f"{trial_stem(spec, plan.name)}.npz"
    meta = {"spec": describe(spec), "settings": describe(settings), "result": result.to_dict(),
            "version": __version__, "config_hash": config_hash(spec, settings), **(extra_meta or {})}
    log.save(path, meta)
    result.trajectory_file = str(path.resolve())
    summary = out_dir / f"{path.stem}.json"
    summary.parent.mkdir(parents=True, exist_ok=True)
    result.info["summary_file"] = str(summary.resolve())
    summary.write_text(json.dumps(result_record(result), indent=2, default=str) + "\n")
    if plot:
        from ..figures.layers import drawer_for

        png = out_dir / f"{path.stem}.png"
        if any(map(drawer_for, log.frames)):
            from ..figures.snapshots import plot_search

            plot_search(png, plan, log.arrays(), meta, log.frames)
        else:
            from ..figures.plots import plot_trajectory

            plot_trajectory(png, plan, log.arrays(), meta)
        result.info["plot_file"] = str(png.resolve())
    if animate:
        from ..figures.animation import animate_trial

        movie = animate_trial(out_dir / f"{path.stem}.{animate}", plan, log.arrays(), meta, log.frames, animate)
        result.info["animation_file"] = str(movie.resolve())
    return result
