"""What a worker does with one trial: run it, and turn a failure into that trial's error."""

from __future__ import annotations

from ..trial import TrialSettings, TrialSpec, run_trial


def run_one(spec: TrialSpec, settings: TrialSettings) -> dict:
    """The default runner: one trial in a worker, as ``{"status": "ok", "result": {...}}``."""
    return {"status": "ok", "result": run_trial(spec, settings).to_dict()}


def guarded(runner, spec: TrialSpec, settings: TrialSettings) -> dict:
    """``runner(spec, settings)``, or ``{"status": "error", "error": "Type: message"}`` if it raised."""
    try:
        return runner(spec, settings)
    except Exception as exc:  # noqa: BLE001 - any failure of one trial is that trial's error
        return {"status": "error", "error": f"{type(exc).__name__}: {exc}"}
