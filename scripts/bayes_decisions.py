"""Replay the belief searcher's decisions offline: time each one in CPU time and check that they,
the map and the belief are unchanged.

The same capture and replay as ``scripts/ffs_decisions.py`` (whose functions it uses), for the
``bayes`` controller: after each decision it stores digests of the line map, the belief's
window, the evidence (scores, live cells) and the belief, and the belief itself. A replay
reports the decisions that differ (heading, step, target, mode, info to 1e-9) and those after
which the state is not alike (a digest that differs: not bit for bit; ``belief_values``: beyond
1e-9).

    python scripts/bayes_decisions.py capture FILE [--trials steinman6:A:1,office:B:2,...]
    python scripts/bayes_decisions.py replay FILE [--repeat 3] [--parts | --profile]

By default the capture runs steinman6 sources A, B, C with seeds 1 and 2 and office A seed 1 and
C seed 2.
"""

from __future__ import annotations

import argparse
import hashlib

import numpy as np

from ffs_bullet.experiments.trial import TrialSpec
from ffs_decisions import record, replay  # the sibling script (scripts/ is on sys.path when run)

TRIALS = "steinman6:A:1,steinman6:A:2,steinman6:B:1,steinman6:B:2,steinman6:C:1,steinman6:C:2,office:A:1,office:C:2"
BAYES = "ffs_bullet.controllers.bayes.controller:BayesController"
CONTROLLER = "ffs_bullet.controllers.bayes.controller"
LIKELIHOOD = "ffs_bullet.controllers.bayes.likelihood"
EVIDENCE = "ffs_bullet.controllers.bayes.likelihood:Evidence"
PLANNER = "ffs_bullet.controllers.bayes.planner"
#: (label, owner, attributes, depth): the parts of a decision that ``--parts`` times.
PARTS = (
    ("line map update (`LineMap.update`)", "ffs_bullet.mapping.linemap:LineMap", "update", 0),
    ("map layers (`map_layers`)", CONTROLLER, "map_layers", 0),
    ("prior (`log_prior`)", CONTROLLER, "log_prior", 0),
    ("frontier distance (`frontier_distance`)", "ffs_bullet.controllers.bayes.belief", "frontier_distance", 1),
    ("evidence (`Evidence.add`)", EVIDENCE, "add", 0),
    ("an observation's term (`Evidence._term`)", EVIDENCE, "_term", 1),
    ("walls crossed (`crossing_counts`)", LIKELIHOOD, "crossing_counts", 2),
    ("unseen length (`unknown_lengths`)", LIKELIHOOD, "unknown_lengths", 2),
    ("full evaluations and growth (`evaluate`, `_grow`)", EVIDENCE, "evaluate _grow", 1),
    ("posterior (`posterior`)", CONTROLLER, "posterior", 0),
    ("move (`_move`)", BAYES, "_move", 0),
    ("capture mass (`capture_mass`)", CONTROLLER, "capture_mass", 1),
    ("geodesic distances (`distance_field`)", CONTROLLER, "distance_field", 1),
    ("candidates (`_explore`)", BAYES, "_explore", 1),
    ("information (`information`)", CONTROLLER, "information", 2),
    ("walls on the way (`segment_crossings`)", PLANNER, "segment_crossings", 3),
    ("unseen on the way (`unknown_along`)", PLANNER, "unknown_along", 3),
    ("heading (`heading_along`)", CONTROLLER, "heading_along", 1),
)


def _sha(value) -> str:
    return hashlib.sha1(np.ascontiguousarray(value).tobytes()).hexdigest()


def belief_digest(controller) -> dict:
    """Digests of the map (lines, detected cells), the window, the evidence and the belief, and
    the belief's values: equal digests mean they were computed bit for bit alike."""
    m, w, e = controller.map, controller.window, controller.evidence
    out = {"lines": _sha(m.lines), "cells": _sha(m.detected_cells(controller.params.cell_size)[1]),
           "window": repr(w), "scores": _sha(e.scores), "live": _sha(e.live), "belief": _sha(controller.belief)}
    out["belief_values"] = np.array(controller.belief, dtype=float)
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    c = sub.add_parser("capture")
    c.add_argument("file")
    c.add_argument("--trials", default=TRIALS, help="world:source:seed, comma separated")
    r = sub.add_parser("replay")
    r.add_argument("file")
    r.add_argument("--repeat", type=int, default=1)
    r.add_argument("--parts", action="store_true")
    r.add_argument("--profile", action="store_true")
    args = parser.parse_args()
    if args.command == "capture":
        specs = []
        for item in args.trials.split(","):
            world, source, seed = item.split(":")
            specs.append(TrialSpec(world=world, source=source, controller="bayes", seed=int(seed)))
        record(args.file, specs, belief_digest)
    else:
        replay(args.file, args.repeat, args.profile, args.parts, belief_digest, PARTS)


if __name__ == "__main__":
    main()
