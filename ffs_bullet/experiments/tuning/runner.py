"""Tuning studies: Optuna's TPE sampler (or a grid) over a scenario set, resumable and shared.

An evaluation runs one parameter set on every tuning scenario (``starts`` paired trials each)
through the batch runner's worker pool and retry rule, and scores the trials with the scenario
set's objective. In the study folder ``DIR``:

- ``study.json``: what determines the results (controller and its defaults, scenarios, search
  space, grid, seed, trial settings); a rerun with other arguments is refused.
- ``study.db``: the Optuna study in SQLite. Several processes may run ``tune`` on one ``DIR`` at
  once: they share the study and together stop at the requested number of evaluations.
- ``evals/NAME.jsonl``: the trial rows of each evaluation (``tNNNN`` for study evaluation NNNN,
  ``default``, ``heldout-<hash>``), fsynced per trial; ``NAME.lock`` is held while it runs.

Resume: an evaluation left running by a killed process (its lock is free) is finished first,
with the parameters it was given, reusing its trials already on disk; only trials in flight
are lost. A process killed inside Optuna's ask leaves a trial with only some parameters: it is
marked failed and is not an evaluation. Evaluations are numbered in order over the study's
other trials, so the numbers (and the ``evals`` file names) do not depend on such kills. Each
ask seeds a fresh sampler from (seed, evaluations complete, evaluations running), so with one
tuning process the study is the same, evaluation for evaluation, whether it ran through or
was killed and resumed, and whatever ``--workers`` or backend. A grid study enqueues its
points instead, in order (first axis slowest), skipping those taken.
"""

from __future__ import annotations

import hashlib
import itertools
import json
import sys
import time
import warnings
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ...errors import InputError
from ...controllers.params import spec
from ...controllers import controller_class
from ..batch import BACKENDS, TrialStore, check_backend, run_one, schedule
from ..files import atomic_write
from ..outputs import describe
from ..trial import TrialSettings
from .scenarios import ScenarioSet
from .space import GridAxis, SearchSpace

STUDY_NAME = "tune"
POLL_S = 1.0


def require_optuna():
    """The optuna module, or a one-line InputError telling how to install it."""
    try:
        import optuna
    except ImportError:
        raise InputError("tuning needs Optuna: pip install 'ffs-bullet[tune]'", key="tune") from None
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    return optuna


@dataclass(frozen=True)
class Tuning:
    """What a study tunes: a controller's ``space`` (or a ``grid``) over ``scenarios``."""

    controller: str
    scenarios: ScenarioSet
    space: SearchSpace
    seed: int = 0
    grid: tuple[GridAxis, ...] = ()
    settings: TrialSettings = field(default_factory=TrialSettings)

    @property
    def dimensions(self):
        return tuple(a.dimension for a in self.grid) if self.grid else self.space.dimensions

    def identity(self) -> dict:
        defaults = {k: m["default"] for k, m in spec(controller_class(self.controller).Params).items()}
        data = {"controller": self.controller, "defaults": defaults, "scenarios": describe(self.scenarios),
                "dimensions": describe(self.dimensions), "fixed": describe(self.space.fixed),
                "grid": {a.name: list(a.values) for a in self.grid}, "seed": self.seed,
                "settings": describe(self.settings)}
        data["scenarios"].pop("path")
        return json.loads(json.dumps(data, default=str))

    def sampler(self, optuna, complete: int, running: int):
        """A TPE sampler seeded from the seed and the study's state at this ask."""
        seed = int(np.random.SeedSequence([self.seed, complete, running]).generate_state(1)[0])
        return optuna.samplers.TPESampler(seed=seed)

    def grid_points(self) -> list[dict]:
        """Every point of the grid, the first axis slowest."""
        return [dict(zip([a.name for a in self.grid], values)) for values in itertools.product(
            *(a.values for a in self.grid))]

    def distributions(self) -> dict:
        return {d.name: d.distribution() for d in self.dimensions}

    def specs(self, split: str, params: tuple):
        return self.scenarios.specs(split, self.controller, params, self.seed)


@dataclass
class Evaluated:
    """What one run of ``run_tuning`` ends with: the trial rows of the defaults (tuning scenarios)
    and of the best and default parameters on the held-out scenarios, the best evaluation, the
    study, and how many trials this process ran in how long (s)."""

    default_rows: list[dict]
    heldout_best: list[dict]
    heldout_default: list[dict]
    best: object  # the best evaluation (an Optuna FrozenTrial)
    study: object
    trials_run: int
    elapsed_s: float


def hold(path: Path, block: bool = True):
    """An open file holding an exclusive lock on ``path``, or None if ``block`` is False and it is
    taken. The lock goes with the process (a killed process frees it)."""
    fh = open(path, "a")
    try:
        import fcntl
    except ImportError:  # no advisory locks on this platform
        return fh
    try:
        fcntl.flock(fh, fcntl.LOCK_EX | (0 if block else fcntl.LOCK_NB))
    except BlockingIOError:
        fh.close()
        return None
    return fh


def claim_folder(tuning: Tuning, path: Path) -> None:
    """Write ``study.json`` in a new folder, or check that the folder's study is this one."""
    mine = tuning.identity()
    if not path.exists():
        atomic_write(path, json.dumps({"study": mine}, indent=2, sort_keys=True) + "\n")
        return
    try:
        theirs = json.loads(path.read_text())["study"]
    except (OSError, ValueError, KeyError, TypeError):
        raise InputError("not a study description; remove the folder or choose another --study",
                         source=str(path)) from None
    if theirs != mine:
        keys = [k for k in sorted(set(theirs) | set(mine)) if theirs.get(k) != mine.get(k)]
        raise InputError(f"this folder holds a study with other arguments (they differ in {', '.join(keys)}); "
                         "rerun with the same arguments to resume it, or choose another --study", source=str(path))


def params_name(params: tuple) -> str:
    return hashlib.sha256(json.dumps(list(params), default=str).encode()).hexdigest()[:12]


class Evaluator:
    """Runs sets of trials on one worker pool (started on first use) into ``evals/NAME.jsonl``."""

    def __init__(self, folder: Path, settings: TrialSettings, workers: int, backend: str):
        check_backend(backend)
        if workers < 1:
            raise InputError(f"expected at least 1 worker, got {workers}", key="--workers")
        self.folder, self.settings, self.workers, self.backend = folder, settings, workers, backend
        self.pool = None
        self.trials_run = 0

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        if self.pool is not None:
            self.pool.__exit__(*exc)

    def lock(self, name: str, block: bool = True):
        return hold(self.folder / f"{name}.lock", block)

    def rows(self, name: str, specs) -> tuple[list[dict], int]:
        """The rows of ``specs`` in order, running those not yet on disk (the caller holds the
        evaluation's lock); and how many were already there."""
        store = TrialStore(self.folder / f"{name}.jsonl")
        try:
            todo = [s for s in specs if s.key not in store.rows]
            if todo:
                if self.pool is None:
                    self.pool = BACKENDS[self.backend](self.workers, self.settings, run_one).__enter__()
                schedule(todo, self.pool, store.append)
                self.trials_run += len(todo)
        finally:
            store.close()
        return [store.rows[s.key] for s in specs], len(specs) - len(todo)

    def locked_rows(self, name: str, specs) -> list[dict]:
        lock = self.lock(name)
        try:
            return self.rows(name, specs)[0]
        finally:
            lock.close()


def run_tuning(tuning: Tuning, folder: str | Path, trials: int, *, workers: int = 1, backend: str = "local",
               progress: bool = True) -> Evaluated:
    """Run (or resume, or join) the study in ``folder`` until it has ``trials`` evaluations,
    then evaluate the best and the default parameters on the held-out scenarios."""
    optuna = require_optuna()
    if trials < 1:
        raise InputError(f"expected at least 1 evaluation, got {trials}", key="--trials")
    if tuning.grid and trials != len(tuning.grid_points()):
        raise InputError(f"a grid of {len(tuning.grid_points())} points runs that many evaluations, not {trials}",
                         key="--trials")
    folder = Path(folder)
    (folder / "evals").mkdir(parents=True, exist_ok=True)
    claim_folder(tuning, folder / "study.json")
    start = time.perf_counter()
    say = _say if progress else (lambda *a: None)
    objective = tuning.scenarios.objective
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", optuna.exceptions.ExperimentalWarning)
        lock = hold(folder / "claim.lock")
        try:
            study = optuna.create_study(storage=f"sqlite:///{(folder / 'study.db').resolve()}", study_name=STUDY_NAME,
                                        direction="minimize", load_if_exists=True)
        finally:
            lock.close()
        with Evaluator(folder / "evals", tuning.settings, workers, backend) as ev:
            default_rows = ev.locked_rows("default", tuning.specs("tuning", ()))
            say(f"defaults: objective {objective.value(default_rows):.3f} on {len(default_rows)} tuning trials")
            while True:
                job = _next(optuna, study, tuning, ev, trials)
                if job == "wait":
                    time.sleep(POLL_S)
                    continue
                if job is None:
                    break
                _evaluate(study, tuning, ev, *job, trials, say)
            best = best_trial(study.get_trials(deepcopy=False, states=(optuna.trial.TrialState.COMPLETE,)))
            best_params = tuning.space.params(best.params)
            held = {}
            for label, params in (("best", best_params), ("default", ())):
                held[label] = ev.locked_rows(f"heldout-{params_name(params)}", tuning.specs("heldout", params))
                if held[label]:
                    say(f"held-out, {label} parameters: objective {objective.value(held[label]):.3f}")
    return Evaluated(default_rows=default_rows, heldout_best=held["best"], heldout_default=held["default"],
                     best=best, study=study, trials_run=ev.trials_run,
                     elapsed_s=time.perf_counter() - start)


def _next(optuna, study, tuning: Tuning, ev: Evaluator, requested: int):
    """Under the study's claim lock: an abandoned evaluation to finish, else a new one to ask,
    as (evaluation, trial number, params, lock); "wait" while other processes finish the last
    ones; else None."""
    state = optuna.trial.TrialState
    lock = hold(ev.folder.parent / "claim.lock")
    try:
        for t in study.get_trials(deepcopy=False, states=(state.RUNNING,)):
            if set(t.params) != set(tuning.distributions()):  # its process died inside ask() (we hold the lock)
                study.tell(t.number, state=state.FAIL)
        trials = study.get_trials(deepcopy=False)
        index = evaluation_numbers(trials)
        running = [t for t in trials if t.state == state.RUNNING]
        for t in running:
            mine = ev.lock(f"t{index[t.number]:04d}", block=False)
            if mine is not None:
                return index[t.number], t.number, t.params, mine
        complete = [t for t in trials if t.state == state.COMPLETE]
        if len(complete) + len(running) >= requested:
            return "wait" if running else None
        if not tuning.grid:
            study.sampler = tuning.sampler(optuna, len(complete), len(running))
        elif not any(t.state == state.WAITING for t in trials):  # else a kill left one queued: take it
            taken = [t.params for t in complete + running]
            study.enqueue_trial(next(p for p in tuning.grid_points() if p not in taken))
        trial = study.ask(tuning.distributions())
        evaluation = len(complete) + len(running)  # = evaluation_numbers(...)[trial.number]: failed asks are gone
        return evaluation, trial.number, trial.params, ev.lock(f"t{evaluation:04d}")
    finally:
        lock.close()


def _evaluate(study, tuning: Tuning, ev: Evaluator, evaluation: int, number: int, values: dict, lock,
              requested: int, say) -> None:
    """Run evaluation ``evaluation`` (Optuna trial ``number``) with ``values`` and tell the
    study; then free its lock."""
    try:
        t0 = time.perf_counter()
        rows, had = ev.rows(f"t{evaluation:04d}", tuning.specs("tuning", tuning.space.params(values)))
        value = tuning.scenarios.objective.value(rows)
        study.tell(number, value)
    finally:
        lock.close()
    ok = sum(1 for r in rows if r.get("success"))
    errors = sum(1 for r in rows if r.get("status") == "error")
    trials = study.get_trials(deepcopy=False)
    index = evaluation_numbers(trials)
    complete = [t for t in trials if t.state.name == "COMPLETE"]
    best = best_trial(complete)
    notes = [f"{errors} raised or crashed twice"] * bool(errors) + [f"{had} trials resumed"] * bool(had)
    say(f"evaluation #{evaluation} ({len(complete)}/{requested}): objective {value:.3f}, {ok}/{len(rows)} succeeded"
        + "".join(f", {n}" for n in notes) + f"; best {best.value:.3f} (#{index[best.number]}); "
        f"{time.perf_counter() - t0:.1f} s")


def evaluation_numbers(trials) -> dict[int, int]:
    """Optuna trial number -> evaluation number: the trials in order, without those marked
    failed (asks a kill interrupted) and those still queued."""
    kept = sorted(t.number for t in trials if t.state.name not in ("FAIL", "WAITING"))
    return {number: i for i, number in enumerate(kept)}


def best_trial(complete: list):
    """The complete trial with the lowest objective (the first of equals)."""
    return min(complete, key=lambda t: (t.value, t.number))


def _say(message: str) -> None:
    print(f"tune: {message}", file=sys.stderr, flush=True)
