"""Small helpers shared by the subcommands: the options every command spells the same way,
JSON output and common argument types."""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
from typing import Any

from ..errors import InputError

DEFAULT_WORLD = "steinman6"


#: The epilog of the commands that take controller parameters (``--param``, ``--params``).
PARAMS_EPILOG = """\
Controller parameters (names, defaults and ranges: ffs-bullet controllers NAME):
  --param tau_G=0.2          every controller of the command that has tau_G
  --param ffs.tau_G=0.2      one controller's ([CONTROLLER.]NAME=VALUE; repeatable)
  --params FILE              a YAML mapping of NAME: VALUE, or a section per controller:
                               ffs:
                                 tau_G: 0.2
                               gacrw:
                                 eta2: 1.5
                             (the best_params.yaml that tune writes is one too)"""


class HelpFormatter(argparse.HelpFormatter):
    """Help that shows every default: an option whose help does not state its default gets
    ``(default: X)``; an option without one (None) says in its help what happens instead.
    In descriptions and epilogs, lines that start with a space are kept as written (examples,
    file formats); the lines between them are filled as one paragraph."""

    def _fill_text(self, text, width, indent):
        out, prose = [], []
        for line in [*text.splitlines(), " "]:
            if not line.startswith(" "):
                prose.append(line)
                continue
            if prose:
                out.append(argparse.HelpFormatter._fill_text(self, " ".join(prose), width, indent))
                prose = []
            out.append(indent + line if line.strip() else "")
        return "\n".join(out).rstrip()

    def _get_help_string(self, action):
        text = action.help or ""
        if "default" in text or not action.option_strings or action.default is None or action.default is False \
                or action.default == argparse.SUPPRESS:
            return text
        return f"{text} (default: %(default)s)"


def add_world(p, default: str = DEFAULT_WORLD) -> None:
    from ..world import world_names

    p.add_argument("--world", default=default, metavar="NAME|YAML",
                   help=f"a shipped world ({', '.join(world_names())}; see `ffs-bullet worlds`) or a world YAML file")


def controller_choices() -> str:
    from ..controllers import controller_names

    return f"{', '.join(controller_names())}, or package.module:Class (see docs/controllers.md)"


def add_controller(p, *, several: bool = False) -> None:
    from ..experiments.options import default_controller

    if several:
        p.add_argument("--controllers", "--controller", dest="controllers", metavar="NAMES",
                       default="ffs,gacrw,tgs,chemotaxis,oracle",
                       help=f"comma-separated controllers: {controller_choices()}")
    else:
        p.add_argument("--controller", metavar="NAME", default=default_controller(),
                       help=f"controller: {controller_choices()}")


def add_source(p, default: str | None = None) -> None:
    help_text = "source name, or comma-separated names, or 'all'"
    if default is None:
        help_text += " (default: the world's first source)"
    p.add_argument("--source", "--sources", dest="source", metavar="NAMES", default=default, help=help_text)


def sources_of(plan, text: str | None) -> list[str]:
    """The source names ``--source`` selects in ``plan`` (checked): a name, a comma-separated
    list or ``all``; None means the world's first source."""
    if text is None:
        return [plan.source_names[0]]
    if text.strip() == "all" and "all" not in plan.source_names:
        return list(plan.source_names)
    names = parse_names(text, "--source")
    if len(set(names)) != len(names):
        raise InputError(f"expected distinct names, got {text}", key="--source")
    for name in names:
        plan.source(name)
    return names


def add_out(p, default: str | None, what: str = "output folder") -> None:
    p.add_argument("--out", metavar="DIR", default=default, help=what)


def add_workers(p, what: str = "parallel worker processes") -> None:
    p.add_argument("--workers", type=int, default=os.cpu_count() or 1, help=f"{what} (default: the CPU count, "
                                                                             f"{os.cpu_count() or 1} here)")


def add_json(p) -> None:
    p.add_argument("--json", action="store_true", help="print one JSON object as the last line of stdout")


def _clean(value: Any) -> Any:
    """Make a value JSON-safe: numpy scalars to Python, non-finite floats to None."""
    if hasattr(value, "item") and not isinstance(value, (list, tuple, dict)):
        try:
            value = value.item()
        except (TypeError, ValueError):
            pass
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {str(k): _clean(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_clean(v) for v in value]
    if hasattr(value, "tolist"):
        return _clean(value.tolist())
    return value


def emit_json(obj: dict) -> None:
    """Print one JSON object as a single line on stdout (the last line of a ``--json`` run)."""
    sys.stdout.write(json.dumps(_clean(obj), sort_keys=False) + "\n")
    sys.stdout.flush()


def parse_xy(text: str, option: str = "--start") -> tuple[float, float]:
    """Parse ``"X,Y"`` (metres) into a pair of finite floats."""
    try:
        x, y = (float(v) for v in text.split(","))
    except ValueError:
        raise InputError(f"expected X,Y in metres, got '{text}'", key=option) from None
    if not (math.isfinite(x) and math.isfinite(y)):
        raise InputError(f"expected finite X,Y in metres, got '{text}'", key=option)
    return x, y


def parse_names(text: str, option: str) -> list[str]:
    """Parse a comma-separated list of names (``"A,B,C"``); an empty name (``"A,"``, ``"A,,B"``)
    is an error, not a name left out."""
    names = [n.strip() for n in text.split(",")]
    if not all(names):
        raise InputError(f"expected a comma-separated list of names without empty ones, got '{text}'", key=option)
    return names


def parse_values(text: str, option: str) -> list[float]:
    """Parse a comma-separated list of numbers (``"2,3,4"``)."""
    try:
        values = [float(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise InputError(f"expected a comma-separated list of numbers, got '{text}'", key=option) from None
    if not values or not all(math.isfinite(v) for v in values):
        raise InputError(f"expected a comma-separated list of finite numbers, got '{text}'", key=option)
    return values
