"""Argument parsing and error handling of the `t2a` command line.

Errors: a `t2a.T2AError` (a `t2a.StageError` included) or invalid input caught
by a model prints one line on stderr and exits with code 2; ``--debug`` shows
the traceback instead. Python warnings print as one line too, ``t2a: warning:
<message>``, without the source line (``--debug`` keeps Python's format).
"""

from __future__ import annotations

import argparse
import sys
import warnings
from collections.abc import Callable, Sequence
from typing import Any, TextIO

from pydantic import ValidationError

import t2a
from t2a.cli import bench, design, edits, plugins, serve, stats
from t2a.errors import StageError, T2AError, T2AWarning, validation_summary

__all__ = ["main"]

Command = Callable[[argparse.Namespace], int]

#: Command modules, each with ``add_parser(subparsers)``.
COMMANDS = (design, edits, plugins, stats, bench, serve)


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
    """Run the command line; return the exit code (0 ok, 2 bad input or failure).

    Warnings print through `show_warning` while the command runs; Python's own
    ``warnings.showwarning`` is back in place when ``main`` returns.
    """
    parser = build_parser()
    args = parser.parse_args(_join_signed_axes(sys.argv[1:] if argv is None else list(argv)))
    func: Command | None = getattr(args, "func", None)
    if func is None:
        parser.print_help()
        return 0
    with warnings.catch_warnings():
        if not args.debug:
            warnings.showwarning = show_warning
        try:
            return func(args)
        except (T2AError, ValidationError) as exc:
            if args.debug:
                raise
            print(f"t2a: error: {describe_error(exc)}", file=sys.stderr)
            return 2


def show_warning(
    message: Warning | str,
    category: type[Warning],
    filename: str,
    lineno: int,
    file: TextIO | None = None,
    line: str | None = None,
) -> None:
    """A ``warnings.showwarning`` that prints ``t2a: warning: <message>`` on one line.

    The category is named only for warnings that are not a `t2a.T2AWarning`
    (``RuntimeWarning: ...`` from a library); the source line is never shown.
    """
    text = " ".join(str(message).split())
    if not issubclass(category, T2AWarning):
        text = f"{category.__name__}: {text}"
    print(f"t2a: warning: {text}", file=file or sys.stderr)


def describe_error(exc: T2AError | ValidationError) -> str:
    """The one line `main` prints for an error.

    A `t2a.StageError` raised by a backend's own code (a plugin's bug) says that
    ``--debug`` shows its traceback.
    """
    if isinstance(exc, ValidationError):
        return describe_validation_error(exc)
    text = " ".join(line.strip() for line in str(exc).splitlines() if line.strip())
    if isinstance(exc, StageError) and exc.backend is not None:
        text += " (`t2a --debug ...` shows the traceback)"
    return text


#: Flags whose value may be a negative axis (``-y``), which argparse would read as a flag.
_AXIS_FLAGS = ("--up",)
_NEGATIVE_AXIS = ("-x", "-y", "-z", "-X", "-Y", "-Z")


def _join_signed_axes(argv: list[str]) -> list[str]:
    """``["--up", "-y"]`` as ``["--up=-y"]``, so that ``t2a run ... --up -y`` works."""
    out: list[str] = []
    i = 0
    while i < len(argv):
        if argv[i] == "--":
            return out + argv[i:]
        if argv[i] in _AXIS_FLAGS and i + 1 < len(argv) and argv[i + 1] in _NEGATIVE_AXIS:
            out.append(f"{argv[i]}={argv[i + 1]}")
            i += 2
        else:
            out.append(argv[i])
            i += 1
    return out


def describe_validation_error(exc: ValidationError) -> str:
    """One line for an invalid model: each field (as a flag for run options), what
    is wrong and the value given, shortened (`t2a.errors.validation_summary`)."""
    if exc.title == "DesignOptions":
        return validation_summary(exc, what="option", field=_flag)
    return validation_summary(exc)


def _flag(loc: tuple[Any, ...]) -> str:
    """A `DesignOptions` field as the `t2a run` flag that sets it (``--max-cubes``)."""
    if len(loc) == 1:
        return "--" + str(loc[0]).replace("_", "-")
    return ".".join(map(str, loc))


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
