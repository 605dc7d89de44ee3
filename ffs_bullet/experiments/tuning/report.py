"""The outputs of a tuning study, written atomically into its folder.

``best_params.yaml``  the best evaluation's parameters, for ``run``/``batch --params FILE``
``evaluations.csv``   one row per complete evaluation: objective, success rate, median cost
                      indicator, the objective per tuning scenario, the parameters, wall time
``objective.png``     the objective over the evaluations, the best so far and the defaults
``importance.png``    parameter importance (Optuna's PED-ANOVA: no extra packages)
``heldout.png``, ``heldout.csv``  best and default parameters per held-out scenario
``grid.png``          a grid sweep's objective (line or heatmap)
``summary.json``      what ``--json`` prints

Every figure but the wall times is a function of the study's trial rows, so a resumed study
writes the same files as an uninterrupted one.
"""

from __future__ import annotations

import json
import warnings
from pathlib import Path

import yaml

from ..batch import TrialStore, finite
from ..files import atomic_write, csv_text
from ..metrics import figures
from . import figures as fig
from .runner import Evaluated, Tuning, evaluation_numbers, require_optuna

FILES = ("best_params.yaml", "evaluations.csv", "objective.png", "importance.png", "heldout.png", "heldout.csv",
         "grid.png", "summary.json", "study.db", "study.json")


def scenario_figures(scenarios, starts: int, rows: list[dict], objective) -> dict:
    """Scenario label -> objective and batch figures of its rows (rows in plan order)."""
    out = {}
    for i, s in enumerate(scenarios):
        mine = rows[i * starts:(i + 1) * starts]
        f = figures(mine)
        out[s.label] = {"objective": objective.value(mine), "trials": f["trials"], "success_rate": f["success_rate"],
                        "cost_indicator_median": f["cost_indicator_median"], "share_1_5": f["share_1_5"],
                        "failures": f["failures"]}
    return out


def evaluation_rows(folder: Path, tuning: Tuning, number: int) -> list[dict]:
    """The trial rows of complete evaluation ``number``, in plan order."""
    store = TrialStore(folder / "evals" / f"t{number:04d}.jsonl")
    store.close()
    return [store.rows[s.key] for s in tuning.specs("tuning", ())]


def importance(optuna, study, names: tuple[str, ...]) -> tuple[dict[str, float], str]:
    """Parameter -> share of importance (PED-ANOVA), and Optuna's caveat if it had one."""
    if len(names) == 1:
        return {names[0]: 1.0}, ""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("ignore", optuna.exceptions.ExperimentalWarning)
        warnings.simplefilter("always", UserWarning)
        values = optuna.importance.get_param_importances(
            study, evaluator=optuna.importance.PedAnovaImportanceEvaluator(), params=list(names))
    notes = [str(w.message) for w in caught if issubclass(w.category, UserWarning)
             and not issubclass(w.category, optuna.exceptions.ExperimentalWarning)]
    return {k: float(v) for k, v in values.items()}, " ".join(notes)


def write_report(tuning: Tuning, folder: str | Path, ev: Evaluated, requested: int) -> dict:
    """Write the study's outputs into ``folder``; the summary (what ``--json`` prints)."""
    optuna = require_optuna()
    folder = Path(folder)
    sc, obj, best = tuning.scenarios, tuning.scenarios.objective, ev.best
    trials = ev.study.get_trials(deepcopy=False)
    index = evaluation_numbers(trials)
    complete = sorted((t for t in trials if t.state == optuna.trial.TrialState.COMPLETE), key=lambda t: t.number)
    best_number = index[best.number]
    names = tuple(d.name for d in tuning.dimensions)
    best_params = dict(tuning.space.params(best.params))
    default_obj = obj.value(ev.default_rows)
    heldout = {"best": ev.heldout_best, "default": ev.heldout_default}
    held = {k: obj.value(v) if v else None for k, v in heldout.items()}

    atomic_write(folder / "evaluations.csv", csv_text([_evaluation(folder, tuning, t, index[t.number], names)
                                                   for t in complete]))
    atomic_write(folder / "best_params.yaml", (
        f"# Best parameters of {tuning.controller} from ffs-bullet tune: evaluation #{best_number} of "
        f"{len(complete)} on {sc.name},\n# objective {best.value:.4g} ({obj.describe()}); defaults "
        f"{default_obj:.4g}.\n# Use: ffs-bullet run --controller {tuning.controller} --params best_params.yaml\n"
        + yaml.safe_dump({"controller": tuning.controller, "params": best_params}, sort_keys=False)))
    title = f"{tuning.controller} on {sc.name}: {'grid' if tuning.grid else 'TPE'}, seed {tuning.seed}"
    atomic_write(folder / "objective.png", fig.objective_png([index[t.number] for t in complete],
                                                             [t.value for t in complete], default_obj, title))
    imp, caveat = importance(optuna, ev.study, names)
    atomic_write(folder / "importance.png", fig.importance_png(
        imp, f"{title} ({len(complete)} evaluations, PED-ANOVA)" + (f"\n{caveat}" if caveat else "")))
    per_held = _heldout(folder, sc, heldout, held, best_number) if sc.heldout else {}
    if tuning.grid:
        points = {tuple(t.params[n] for n in names): t.value for t in complete}
        axes = [(a.name, list(a.values), a.dimension.log) for a in tuning.grid]
        atomic_write(folder / "grid.png", fig.grid_png(axes, points, title))

    best_rows = evaluation_rows(folder, tuning, best_number)
    summary = finite({
        "best_params": best_params, "best_objective": best.value, "default_objective": default_obj,
        "heldout_best": held["best"], "heldout_default": held["default"], "best_evaluation": best_number,
        "evaluations": len(complete), "requested": requested, "controller": tuning.controller,
        "scenarios": sc.path, "objective": obj.describe(), "sampler": "grid" if tuning.grid else "tpe",
        "seed": tuning.seed, "tuning": {"best": scenario_figures(sc.tuning, sc.starts, best_rows, obj),
                                        "default": scenario_figures(sc.tuning, sc.starts, ev.default_rows, obj)},
        "heldout": per_held, "importance": imp, "importance_caveat": caveat or None,
        "files": [n for n in FILES if (sc.heldout or not n.startswith("heldout")) and (tuning.grid or n != "grid.png")],
        "study": str(folder.resolve()), "trials_run": ev.trials_run, "elapsed_s": ev.elapsed_s,
    })
    atomic_write(folder / "summary.json", json.dumps(summary, indent=2) + "\n")
    return summary


def _evaluation(folder: Path, tuning: Tuning, trial, number: int, names: tuple[str, ...]) -> dict:
    """One row of evaluations.csv: evaluation ``number``, Optuna's ``trial``."""
    rows = evaluation_rows(folder, tuning, number)
    f = figures(rows)
    per = scenario_figures(tuning.scenarios.tuning, tuning.scenarios.starts, rows, tuning.scenarios.objective)
    seconds = (trial.datetime_complete - trial.datetime_start).total_seconds() if trial.datetime_start else None
    return {"number": number, "objective": trial.value, "trials": f["trials"],
            "errors": f["failures"].get("error", 0), "success_rate": f["success_rate"],
            "cost_indicator_median": f["cost_indicator_median"],
            **{f"objective {k}": v["objective"] for k, v in per.items()},
            **{n: trial.params[n] for n in names}, "wall_time_s": seconds}


def _heldout(folder: Path, sc, heldout: dict, held: dict, best_number: int) -> dict:
    """heldout.png and heldout.csv; per parameter set ('best', 'default') the figures by scenario."""
    per = {k: scenario_figures(sc.heldout, sc.heldout_starts, v, sc.objective) for k, v in heldout.items()}
    labels = [s.label for s in sc.heldout]
    bars = {k: [per[k][s] for s in labels] + [{"objective": held[k], "success_rate": figures(v)["success_rate"]}]
            for k, v in heldout.items()}
    atomic_write(folder / "heldout.png", fig.heldout_png(
        labels + ["all held-out"], *[[f["objective"] for f in bars[k]] for k in ("best", "default")],
        *[[f["success_rate"] for f in bars[k]] for k in ("best", "default")],
        f"held-out, {sc.heldout_starts} trials a scenario: tuned (#{best_number}) vs defaults"))
    atomic_write(folder / "heldout.csv", csv_text([{"scenario": s, "parameters": k, **{
        c: v for c, v in per[k][s].items() if c != "failures"}} for s in labels for k in ("best", "default")]))
    return per
