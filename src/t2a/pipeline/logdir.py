"""The private temporary folder a `Design` logs its model exchanges to until it is saved.

Each is ``t2a-vlm-PID-XXXX`` in the system temp folder and is removed when its
design is garbage-collected. A process killed before that leaves its folder
behind; making a new one removes those of processes that no longer run.
"""

from __future__ import annotations

import os
import shutil
import tempfile
from pathlib import Path

__all__ = ["new_log_dir"]

_PREFIX = "t2a-vlm-"


def new_log_dir() -> Path:
    """A new empty log folder, after removing those left by dead processes."""
    root = Path(tempfile.gettempdir())
    for stale in root.glob(f"{_PREFIX}*"):
        pid = _pid_of(stale.name)
        if pid is not None and pid != os.getpid() and not _alive(pid):
            shutil.rmtree(stale, ignore_errors=True)
    return Path(tempfile.mkdtemp(prefix=f"{_PREFIX}{os.getpid()}-", dir=root))


def _pid_of(name: str) -> int | None:
    head = name[len(_PREFIX) :].split("-", 1)[0]
    return int(head) if head.isdigit() else None


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # another user's process: alive, and not ours to clean
        return True
    return True
