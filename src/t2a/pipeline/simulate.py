"""`simulate_design`: build a run's checked plan in the pybullet reference executor."""

from __future__ import annotations

import json
from pathlib import Path
from typing import TYPE_CHECKING, Any

from t2a._files import write_atomic
from t2a.errors import FeasibilityError
from t2a.pipeline.runlock import lock_run

if TYPE_CHECKING:
    from t2a.pipeline.design import Design

__all__ = ["simulate_design"]


def simulate_design(design: Design, folder: Path, *, gif: Path | None = None) -> dict[str, Any]:
    """Simulate ``design`` and record the result in ``folder/simulation.json`` and the report.

    Returns:
        The measurements: ``ok``, ``message`` and the executor's ``stats``
        (placement errors, settling, real-time factor).
    """
    from t2a.pipeline.report import write_report
    from t2a.plugins import get_executor

    if design.feasibility is None:
        raise FeasibilityError(
            "this design skipped the robot check; simulate needs the checked motion "
            "(run it without --no-check)"
        )
    options: dict[str, Any] = {}
    if gif is not None:
        options["gif"] = str(gif)
    report = get_executor("pybullet").execute(
        design.plan, design.options.cell, design.feasibility, **options
    )
    result = {"ok": report.ok, "message": report.message, **report.stats}
    with lock_run(folder):
        write_atomic(folder / "simulation.json", json.dumps(result, indent=2))
        write_report(design, folder)
    return result
