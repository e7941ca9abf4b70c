"""`t2a serve`: the conversation in a browser (`t2a.serve`)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from t2a.errors import T2AError

#: The largest mesh upload `t2a serve` accepts by default (MB).
DEFAULT_MAX_UPLOAD_MB = 50


def add_parser(sub: Any) -> None:
    """Register `t2a serve`."""
    p = sub.add_parser(
        "serve",
        help="a local web app: prompt, 3D view, feedback and undo in a browser",
        description="Serve the runs of RUNS_DIR in a browser: start runs from a prompt or a "
        "mesh, look at them in 3D, revise their panels in plain words. Each conversation is "
        "a run folder in RUNS_DIR, the same as `t2a run` writes. Needs the serve extra: "
        "pip install 't2a[serve]'.",
    )
    p.add_argument(
        "runs_dir",
        nargs="?",
        type=Path,
        default=Path("runs"),
        metavar="RUNS_DIR",
        help="the folder of run folders (default: runs)",
    )
    p.add_argument("--port", type=int, default=8765, help="the port (default 8765)")
    p.add_argument(
        "--host",
        default="127.0.0.1",
        help="the address to listen on (default 127.0.0.1, this machine only); any other "
        "lets everyone on the network use the app",
    )
    p.add_argument(
        "--max-upload",
        type=float,
        default=DEFAULT_MAX_UPLOAD_MB,
        metavar="MB",
        help=f"the largest mesh upload accepted, in MB (default {DEFAULT_MAX_UPLOAD_MB})",
    )
    p.set_defaults(func=cmd_serve)


def cmd_serve(args: argparse.Namespace) -> int:
    """`t2a serve [RUNS_DIR]`."""
    if not 0 < args.port < 65536:
        raise T2AError(f"--port must be between 1 and 65535, not {args.port}")
    if not args.max_upload > 0:
        raise T2AError(f"--max-upload must be a positive number of MB, not {args.max_upload}")
    if args.runs_dir.exists() and not args.runs_dir.is_dir():
        raise T2AError(f"{args.runs_dir} is a file; give the folder of run folders")
    from t2a.serve import serve

    where = "localhost" if args.host in ("127.0.0.1", "::1") else args.host
    print(
        f"t2a: serving the runs in {args.runs_dir} at http://{where}:{args.port}/ (Ctrl+C stops)",
        file=sys.stderr,
        flush=True,
    )
    serve(
        args.runs_dir,
        host=args.host,
        port=args.port,
        max_upload=int(args.max_upload * 1024 * 1024),
    )
    return 0
