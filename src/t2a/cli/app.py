"""Argument parsing and error handling of the `t2a` command line.

Errors: a `t2a.T2AError` (or invalid input caught by a model) prints one line
on stderr and exits with code 2; ``--debug`` shows the traceback instead.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable, Sequence

from pydantic import ValidationError

import t2a
from t2a.cli import bench, design, plugins, stats
from t2a.errors import T2AError

__all__ = ["main"]

Command = Callable[[argparse.Namespace], int]

#: Command modules, each with ``add_parser(subparsers)``.
COMMANDS = (design, plugins, stats, bench)


def build_parser() -> argparse.ArgumentParser:
    """The argument parser with every subcommand."""
    parser = argparse.ArgumentParser(
        prog="t2a", description="Text to robotic assembly: a sentence to a UR20 build plan."
    )
    parser.add_argument("--version", action="version", version=f"t2a {t2a.__version__}")
    parser.add_argument("--debug", action="store_true", help="show tracebacks on errors")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")

    for module in COMMANDS:
        module.add_parser(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; return the exit code (0 ok, 2 bad input or failure)."""
    parser = build_parser()
    args = parser.parse_args(argv)
    func: Command | None = getattr(args, "func", None)
    if func is None:
        parser.print_help()
        return 0
    try:
        return func(args)
    except (T2AError, ValidationError) as exc:
        if args.debug:
            raise
        if isinstance(exc, ValidationError):
            text = describe_validation_error(exc)
        else:
            text = " ".join(line.strip() for line in str(exc).splitlines() if line.strip())
        print(f"t2a: error: {text}", file=sys.stderr)
        return 2


def describe_validation_error(exc: ValidationError) -> str:
    """One line per problem of an invalid model: the field (as a flag for run options),
    what is wrong and the value given."""
    problems = []
    for error in exc.errors():
        loc = ".".join(str(part) for part in error["loc"]) or "value"
        if exc.title == "DesignOptions" and len(error["loc"]) == 1:
            loc = "--" + str(error["loc"][0]).replace("_", "-")
        given = error.get("input")
        shown = "" if isinstance(given, (dict, list)) else f" (got {given!r})"
        problems.append(f"{loc}: {error['msg'].lower()}{shown}")
    what = "option" if exc.title == "DesignOptions" else exc.title
    return f"invalid {what}: " + "; ".join(problems)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
