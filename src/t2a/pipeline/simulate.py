"""`simulate_design`: build a run's checked plan in the pybullet reference executor."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

from t2a._files import write_atomic
from t2a.pipeline.runlock import lock_run

if TYPE_CHECKING:
    from t2a.pipeline.design import Design

__all__ = ["simulate_design"]


def simulate_design(design: Design, folder: Path, *, gif: Path | None = None) -> dict[str, Any]:
    """Simulate ``design`` (`Design.execute` with ``pybullet``) and record the result in
    ``design.simulation``, ``folder/simulation.json`` and the report.

    Returns:
        The measurements: ``ok``, ``message`` and the executor's ``stats``
        (placement errors, settling, real-time factor).

    Raises:
        FeasibilityError: the design skipped the robot check.
    """
    from t2a.pipeline.html_report import write_report
    from t2a.pipeline.runstate import run_state

    options: dict[str, Any] = {}
    if gif is not None:
        options["gif"] = str(gif)
    report = design.execute("pybullet", **options)
    design.simulation = {"ok": report.ok, "message": report.message, **report.stats}
    state = run_state(design)
    with lock_run(folder):
        write_atomic(folder / "simulation.json", state.simulation_json())
        write_report(state, folder)
    return design.simulation
