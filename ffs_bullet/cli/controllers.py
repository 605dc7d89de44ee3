"""``ffs-bullet controllers [NAME]``: the controllers there are, or one controller's parameters."""

from __future__ import annotations

from ..errors import InputError
from .common import add_json, emit_json

HELP = "list the controllers (privileged or not, one line each), or one controller's parameters"


def add_arguments(p) -> None:
    p.add_argument("name", nargs="?", metavar="NAME",
                   help="a controller (a shipped name, an installed plugin's or package.module:Class): list its "
                        "parameters with their defaults, ranges and meaning (default: list every controller)")
    add_json(p)


def run(args) -> int:
    from ..controllers.params import rows
    from ..controllers.registry import catalog, controller_class, summary

    if args.name is None:
        entries = catalog()
        if args.json:
            emit_json({"controllers": entries})
        else:
            _table(["controller", "privileged", "summary"],
                   [[e["name"], _yes_no(e["privileged"]), e["summary"]] for e in entries])
            print("parameters of one: ffs-bullet controllers NAME")
        return 0
    try:
        cls = controller_class(args.name)
    except InputError as exc:
        raise InputError(exc.message) from None
    params = rows(cls.Params)
    info = {"name": args.name, "privileged": bool(cls.privileged), "summary": summary(cls), "params": params}
    if args.json:
        emit_json(info)
        return 0
    print(f"{args.name}{' (privileged: handed the floor plan and the source)' if cls.privileged else ''}: "
          f"{info['summary']}")
    if not params:
        print("no parameters")
        return 0
    _table(["parameter", "default", "range", "help"],
           [[r["name"], _value(r["default"]), _range(r), r["help"]] for r in params])
    print(f"set with --param {args.name}.NAME=VALUE (or NAME=VALUE) or --params FILE (a YAML mapping NAME: VALUE)")
    return 0


def _yes_no(flag) -> str:
    return "?" if flag is None else "yes" if flag else "no"


def _value(v) -> str:
    return f"{v:g}" if isinstance(v, float) else str(v).lower() if isinstance(v, bool) else str(v)


def _range(row: dict) -> str:
    if row["choices"] is not None:
        return "|".join(map(str, row["choices"]))
    low, high = row["low"], row["high"]
    if low is None and high is None:
        return ""
    return f"[{'' if low is None else _value(low)}, {'' if high is None else _value(high)}]"


def _table(header: list[str], body: list[list[str]]) -> None:
    """Print left-aligned columns; the last column is not padded."""
    widths = [max(len(r[i]) for r in [header, *body]) for i in range(len(header) - 1)]
    for r in [header, *body]:
        print("  ".join([c.ljust(w) for c, w in zip(r, widths)] + [r[-1]]).rstrip())
