"""Replay FFS decisions offline: time each one in CPU time and check that they are unchanged.

``capture`` runs closed-loop FFS trials and stores every observation its controller was given,
with the trial's task and generator state, and the decisions it took; ``replay`` feeds the same
observations to a fresh controller of the code as it is now, times each decision (CPU time,
this process) and compares the decisions with the stored ones (heading, step, target, mode and
info, to 1e-9). A change that leaves FFS's decisions the same replays with 0 differences.

    python scripts/ffs_decisions.py capture FILE [--world steinman6] [--sources A,B,C] [--seeds 1,2,3]
                                                 [--controller ffs]
    python scripts/ffs_decisions.py replay FILE [--repeat 3] [--parts | --profile]

``--parts`` adds the CPU time of each part of a decision (ms per decision and share, nested
parts indented); ``--profile`` prints cProfile's cumulative listing.
"""

from __future__ import annotations

import argparse
import copy
import hashlib
import pickle
import statistics
import time

import numpy as np
import shapely

from ffs_bullet.controllers import controller_class
from ffs_bullet.experiments.trial import TrialSpec, run_trial


def map_digest(controller) -> dict:
    """Digests of the controller's map (L_k, S_k's vertices, B_k, the cells of S_k and of B_k)
    and of FFS's D: equal digests mean the map was built bit for bit alike. Any controller with
    a :class:`~ffs_bullet.mapping.LineMap` as ``map`` (FFS, bayes) can be captured."""
    m, size = controller.map, getattr(controller.params, "cell_size", 0.2)
    parts = {"lines": m.lines, "detected": shapely.get_coordinates(m.detected), "compensation": m.compensation,
             "cells": m.detected_cells(size)[1], "bcells": m.compensation_cells(size)[0]}
    if hasattr(controller, "discarded"):
        parts["discarded"] = controller.discarded
    return {k: hashlib.sha1(np.ascontiguousarray(v).tobytes()).hexdigest() for k, v in parts.items()}


def capture(path: str, world: str, sources, seeds, controller: str) -> None:
    record(path, [TrialSpec(world=world, source=source, controller=controller, seed=seed)
                  for source in sources for seed in seeds], map_digest)


def record(path: str, specs, digest) -> None:
    """Run the trials ``specs`` (one controller) and store, for each, its task, generator state,
    observations, decisions and ``digest`` of the controller after each decision."""
    controller = specs[0].controller
    cls = controller_class(controller)
    reset, decide = cls.reset, cls.decide
    trials: list[dict] = []

    def recording_reset(self, task, rng):
        trials.append({"params": self.params, "task": task, "rng": copy.deepcopy(rng.bit_generator.state),
                       "observations": [], "decisions": [], "maps": []})
        return reset(self, task, rng)

    def recording_decide(self, obs):
        trials[-1]["observations"].append(pickle.dumps(obs))
        decision = decide(self, obs)
        trials[-1]["decisions"].append(decision)
        trials[-1]["maps"].append(digest(self))
        return decision

    cls.reset, cls.decide = recording_reset, recording_decide
    for spec in specs:
        run_trial(spec)
    cls.reset, cls.decide = reset, decide
    with open(path, "wb") as f:
        pickle.dump({"controller": controller, "trials": trials}, f)
    print(f"{sum(len(t['decisions']) for t in trials)} decisions of {len(trials)} trials stored in {path}")


FFS = "ffs_bullet.controllers.ffs.controller:FFSController"
#: (label, owner, attributes, depth): the parts of a decision that ``--parts`` times.
PARTS = (
    ("line map update (`LineMap.update`)", "ffs_bullet.mapping.linemap:LineMap", "update", 0),
    ("segment extraction (`extract_segments`)", "ffs_bullet.mapping.linemap", "extract_segments", 1),
    ("line fusion (`LineStore.add`)", "ffs_bullet.mapping.fusion:LineStore", "add", 1),
    ("S_k polygon union (`DetectedArea.add`, shapely)", "ffs_bullet.mapping.area:DetectedArea", "add", 1),
    ("free polygon (`build_view`)", "ffs_bullet.mapping.linemap", "build_view", 1),
    ("beam cleaning (`clean_beams`, `fill_dropouts`)", "ffs_bullet.mapping.linemap", "clean_beams fill_dropouts", 1),
    ("beams meeting lines (`crossings`, `seen_through`)", "ffs_bullet.mapping.linemap", "crossings seen_through", 1),
    ("detected cells (`LineMap.detected_cells`)", "ffs_bullet.mapping.linemap:LineMap", "detected_cells", 0),
    ("discarded area (`_discard`)", FFS, "_discard", 0),
    ("readings in sight (`_places_around`)", FFS, "_places_around", 0),
    ("force step (`_force_step`)", FFS, "_force_step", 0),
    ("B_k and its pieces (`compensation_cells`)", "ffs_bullet.mapping.linemap:LineMap", "compensation_cells", 1),
    ("motion target (`_choose_target`)", FFS, "_choose_target", 1),
    ("heading: line of sight, planned path (`_heading_to`)", FFS, "_heading_to", 1),
)


def _time_parts(totals: dict, parts=PARTS) -> None:
    """Wrap every part of ``parts`` with a timer adding its CPU time to ``totals[label]``."""
    import importlib

    from profile_trial import timed  # the sibling script's timer (scripts/ is on sys.path when run)

    for label, where, names, _ in parts:
        module, _, cls = where.partition(":")
        owner = importlib.import_module(module)
        owner = getattr(owner, cls) if cls else owner
        totals[label] = 0.0
        for name in names.split():
            timed(owner, name, label, totals)


def _differences(a, b, tol: float = 1e-9) -> list[str]:
    out = []
    for name in ("heading", "step_length", "target", "mode", "done", "reason"):
        x, y = getattr(a, name), getattr(b, name)
        if isinstance(x, float) and isinstance(y, float):
            if not (x == y or abs(x - y) <= tol):
                out.append(f"{name} {x!r} != {y!r}")
        elif isinstance(x, tuple) and isinstance(y, tuple) and len(x) == len(y):
            if any(abs(u - v) > tol for u, v in zip(x, y)):
                out.append(f"{name} {x!r} != {y!r}")
        elif x != y:
            out.append(f"{name} {x!r} != {y!r}")
    for key in set(a.info) | set(b.info):
        x, y = a.info.get(key), b.info.get(key)
        if not np.allclose(np.asarray(x, dtype=float), np.asarray(y, dtype=float), rtol=0, atol=tol):
            out.append(f"info[{key}] {x!r} != {y!r}")
    return out


def _alike(x, y, tol: float = 1e-9) -> bool:
    """Digests (strings) equal; arrays of the same shape equal to ``tol``."""
    if isinstance(x, str) or isinstance(y, str):
        return x == y
    return x.shape == y.shape and np.allclose(x, y, rtol=0, atol=tol)


def replay(path: str, repeat: int, profile: bool, parts: bool = False, digest=map_digest, table=PARTS) -> None:
    """Replay the stored trials ``repeat`` times; ``digest`` is the one they were captured with
    and ``table`` the parts ``parts`` times."""
    with open(path, "rb") as f:
        stored = pickle.load(f)
    cls = controller_class(stored["controller"])
    times: list[float] = []  # per decision, the least over the repeats
    spent = 0.0  # over all repeats
    differ = maps_differ = 0
    runs = []
    for trial in stored["trials"]:
        runs.append((trial, [pickle.loads(o) for o in trial["observations"]]))
    totals: dict = {}
    if parts:
        _time_parts(totals, table)
    profiler = None
    if profile:
        import cProfile
        profiler = cProfile.Profile()
    for r in range(max(1, repeat)):
        at = 0
        for trial, observations in runs:
            ctl = cls(trial["params"])
            rng = np.random.default_rng()
            rng.bit_generator.state = copy.deepcopy(trial["rng"])
            ctl.reset(trial["task"], rng)
            for k, (obs, want) in enumerate(zip(observations, trial["decisions"])):
                if profiler is not None:
                    profiler.enable()
                t0 = time.process_time()
                got = ctl.decide(obs)
                dt = time.process_time() - t0
                spent += dt
                if profiler is not None:
                    profiler.disable()
                if r == 0:
                    times.append(dt)
                    diff = _differences(got, want)
                    if "maps" in trial:
                        got_map, want_map = digest(ctl), trial["maps"][k]
                        bad = [name for name in want_map if not _alike(got_map[name], want_map[name])]
                        if bad:
                            maps_differ += 1
                            if maps_differ <= 5:
                                print(f"decision {k} of a trial: the state differs ({', '.join(bad)})")
                    if diff:
                        differ += 1
                        if differ <= 5:
                            print(f"decision {k} of a trial differs: {'; '.join(diff)}")
                else:
                    times[at] = min(times[at], dt)
                at += 1
    n = len(times)
    print(f"{n} decisions, {differ} differ, {maps_differ} with the state not alike; CPU ms per decision: "
          f"median {1000 * statistics.median(times):.3f}, mean {1000 * statistics.fmean(times):.3f}, "
          f"total {sum(times):.2f} s")
    if parts:
        decisions = max(1, repeat) * n
        print("| part | CPU ms per decision (mean) | share |\n|---|---:|---:|")
        for label, _, _, depth in table:
            print(f"| {'- ' * depth}{label} | {1000 * totals[label] / decisions:.2f} | "
                  f"{100 * totals[label] / spent:.0f} % |")
        print(f"| **a decision** | {1000 * spent / decisions:.2f} | |")
    if profiler is not None:
        import pstats
        pstats.Stats(profiler).sort_stats("cumulative").print_stats(45)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    c = sub.add_parser("capture")
    c.add_argument("file")
    c.add_argument("--world", default="steinman6")
    c.add_argument("--sources", default="A,B,C")
    c.add_argument("--seeds", default="1,2,3")
    c.add_argument("--controller", default="ffs")
    r = sub.add_parser("replay")
    r.add_argument("file")
    r.add_argument("--repeat", type=int, default=1)
    r.add_argument("--parts", action="store_true")
    r.add_argument("--profile", action="store_true")
    args = parser.parse_args()
    if args.command == "capture":
        capture(args.file, args.world, args.sources.split(","), [int(s) for s in args.seeds.split(",")],
                args.controller)
    else:
        replay(args.file, args.repeat, args.profile, args.parts)


if __name__ == "__main__":
    main()
