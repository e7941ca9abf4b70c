"""The `t2a` command line: a thin layer over the library, one module per command group."""

from t2a.cli.app import build_parser, main

__all__ = ["build_parser", "main"]
