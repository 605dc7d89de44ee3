"""The ``ffs-bullet`` command: argument parsing only; each subcommand lives in its own module.

A subcommand module defines ``HELP`` (one line), ``add_arguments(parser)`` and ``run(args) -> int``,
and may define ``EPILOG`` (text after its options in ``--help``). ``--version`` answers before any
command module is imported.
Bad input anywhere below raises :class:`ffs_bullet.errors.InputError`; it is printed here as one
line on stderr and the exit status is 2, and an output folder the command created and left empty
is removed again. With ``--json`` a command prints one JSON object as the
last line of stdout.
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys

from ..errors import InputError
from .common import HelpFormatter

#: Where the documentation lives (the project's docs/ folder).
DOCS_URL = "https://github.com/ffs-bullet/ffs_bullet/tree/main/docs"
#: Subcommand name -> module (relative to this package). The registry of commands.
COMMANDS = {
    "run": "run",
    "batch": "batch",
    "rss-map": "rss_map",
    "gradient-field": "gradient_field",
    "record": "record",
    "replay": "replay",
    "tune": "tune",
    "bench": "bench",
    "worlds": "worlds",
    "generate-world": "generate_world",
    "controllers": "controllers",
    "plot": "plot",
    "show-world": "show_world",
}


class _Parser(argparse.ArgumentParser):
    """An argument parser whose errors are one line (no usage dump) with exit status 2."""

    def error(self, message: str) -> None:  # noqa: D401 - argparse API
        command = self.prog.removeprefix("ffs-bullet").strip()  # main() prints the "ffs-bullet: " prefix
        raise InputError(message, source=command or None)


def _available_commands() -> dict[str, object]:
    modules = {}
    for name, module in COMMANDS.items():
        try:
            modules[name] = importlib.import_module(f".{module}", __name__)
        except ModuleNotFoundError as exc:
            if exc.name != f"{__name__}.{module}":
                raise
    return modules


def _version() -> str:
    from .. import __version__

    return f"ffs-bullet {__version__}"


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="ffs-bullet", description="PyBullet testbed for indoor radio-source search.",
                     epilog=f"Documentation: {DOCS_URL} (also in the docs/ folder of the source distribution). "
                            "Each command has --help.")
    parser.add_argument("--version", action="version", version=_version())
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    for name, module in _available_commands().items():
        p = sub.add_parser(name, help=module.HELP, description=module.HELP, epilog=getattr(module, "EPILOG", None),
                           formatter_class=HelpFormatter)
        module.add_arguments(p)
        p.set_defaults(_run=module.run)
    return parser


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if argv[:1] == ["--version"]:  # as argparse would, without importing every command
        print(_version())
        return 0
    try:
        parser = build_parser()
        args = parser.parse_args(argv)
        if not getattr(args, "_run", None):
            parser.print_help()
            return 2
        from ..experiments.files import removed_if_empty_on_failure

        with removed_if_empty_on_failure(getattr(args, "out", None)):
            return int(args._run(args) or 0)
    except InputError as exc:
        print(f"ffs-bullet: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("ffs-bullet: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # the reader of stdout went away (e.g. `| head`): stop quietly
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 1


if __name__ == "__main__":
    sys.exit(main())
