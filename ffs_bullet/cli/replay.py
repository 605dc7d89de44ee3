"""``ffs-bullet replay``: re-run recordings and report, for each, equal or the first quantity and
index that diverged; exit status 1 if any diverged (a regression test for any CI)."""

from __future__ import annotations

from ..config import check_number
from ..experiments.replay import TOLERANCE, check
from .common import add_json, emit_json

HELP = "re-run recordings (ffs-bullet record) and report equal or where each first diverged (exit 1 on any)"


def add_arguments(p) -> None:
    p.add_argument("files", nargs="+", metavar="FILE", help="recordings (.npz) written by ffs-bullet record")
    p.add_argument("--tolerance", type=float, default=TOLERANCE,
                   help="largest difference that counts as equal (m, rad, m/s, rad/s)")
    add_json(p)


def run(args) -> int:
    tolerance = check_number(args.tolerance, None, "--tolerance", low=0.0)
    reports = []
    for path in args.files:
        divergence = check(path, tolerance)
        if divergence is None:
            reports.append({"file": path, "equal": True})
            print(f"{path}: equal")
        else:
            reports.append({"file": path, "equal": False, "quantity": divergence.quantity, "index": divergence.index,
                            "time_s": divergence.time, "recorded": divergence.recorded,
                            "replayed": divergence.replayed, "divergence": str(divergence)})
            print(f"{path}: {divergence}")
    diverged = [r for r in reports if not r["equal"]]
    n = len(reports)
    print(f"{n} recording{'s' if n != 1 else ''}: "
          + (f"{len(diverged)} diverged, first {diverged[0]['divergence']}" if diverged else "all equal"))
    if args.json:
        emit_json({"recordings": reports, "equal": not diverged})
    return 1 if diverged else 0
