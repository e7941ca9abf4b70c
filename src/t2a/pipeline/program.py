"""``program.script``: the run's URScript, written through the `urscript` executor."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

from t2a.errors import FeasibilityError

if TYPE_CHECKING:
    from t2a.pipeline.design import Design

__all__ = ["write_program"]


def write_program(design: Design, path: Path, *, force: bool = False) -> Path:
    """Write the URScript of ``design``'s checked motion to ``path``.

    The prompt and the feedback requests go into the program's header as
    sanitized comments only.

    Raises:
        FeasibilityError: the design was not checked, or failed the check and
            ``force`` is False.
    """
    from t2a.plugins import get_executor

    if design.feasibility is None:
        raise FeasibilityError(
            "this design skipped the robot check, so it has no checked motion to program; "
            "run it with the check (no --no-check)"
        )
    comments = [f"prompt: {design.prompt}"] + [
        f"revision {a.revision}: {a.feedback}" for a in design.history.revisions if a.feedback
    ]
    get_executor("urscript").execute(
        design.plan,
        design.options.cell,
        design.feasibility,
        path=str(path),
        force=force,
        comments=tuple(comments),
    )
    return path
