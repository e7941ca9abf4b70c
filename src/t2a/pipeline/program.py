"""``program.script``: the run's URScript, made by the `urscript` executor.

The program runs the design's checked motion; a design that skipped the robot
check has none, and gets one only when the caller asks for the check
(``check=True``), as for every executor (`t2a.Design.execute`).
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from t2a.pipeline.design import Design

__all__ = ["program_text", "write_program"]


def program_text(design: Design, *, force: bool = False, check: bool = False) -> str:
    """The URScript of ``design``'s checked motion.

    The prompt and the feedback requests go into the program's header as
    sanitized comments only.

    Raises:
        FeasibilityError: the design was not checked (and ``check`` is False),
            or failed the check and ``force`` is False.
    """
    comments = [f"prompt: {design.prompt}"] + [
        f"revision {a.revision}: {a.feedback}" for a in design.history.revisions if a.feedback
    ]
    report = design.execute("urscript", check=check, force=force, comments=tuple(comments))
    text: str = report.program
    return text


def write_program(design: Design, path: Path, *, force: bool = False, check: bool = False) -> Path:
    """Write `program_text` to ``path`` atomically and return the path."""
    from t2a._files import write_atomic

    return write_atomic(path, program_text(design, force=force, check=check))
