"""The pipeline: `Design` chains the stages and keeps what each produced.

- `Design` (`t2a.pipeline.design`): a run from a sentence or a mesh, its
  conversation (feedback, undo) and `Design.execute` for any executor;
  `STAGES` are its stages in order; `DesignOptions` its choices.
- `RunState` (`t2a.pipeline.runstate`): everything a run folder holds, as one
  value; `save_design` / `load_design` (`t2a.pipeline.runfolder`) write and
  read the folder, `render_report` draws ``report.html`` from the state.
- `fit_cell` (`t2a.pipeline.scale`): the build size that fits the cell, recorded
  as a `ScaleChoice` (``design.scale``).
- `write_program` and `simulate_design`: ``program.script`` and ``simulation.json``.
- `UseLoads` and ``t2a.use_loads`` (module `t2a.pipeline.use_loads`): the loads of
  the object in use, by the function of its parts; ``DesignOptions.loads`` chooses.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from t2a._lazy import lazy_exports

if TYPE_CHECKING:
    from t2a.pipeline.design import STAGES, Design
    from t2a.pipeline.html_report import render_report
    from t2a.pipeline.options import DesignOptions
    from t2a.pipeline.program import write_program
    from t2a.pipeline.runfolder import load_design, save_design
    from t2a.pipeline.runstate import RunState, run_state
    from t2a.pipeline.scale import ScaleChoice, fit_cell
    from t2a.pipeline.simulate import simulate_design
    from t2a.pipeline.use_loads import UseLoads

__all__ = [
    "STAGES",
    "Design",
    "DesignOptions",
    "RunState",
    "ScaleChoice",
    "UseLoads",
    "fit_cell",
    "load_design",
    "render_report",
    "run_state",
    "save_design",
    "simulate_design",
    "write_program",
]

__getattr__, __dir__ = lazy_exports(
    __name__,
    {
        "STAGES": "t2a.pipeline.design",
        "Design": "t2a.pipeline.design",
        "DesignOptions": "t2a.pipeline.options",
        "RunState": "t2a.pipeline.runstate",
        "ScaleChoice": "t2a.pipeline.scale",
        "fit_cell": "t2a.pipeline.scale",
        "load_design": "t2a.pipeline.runfolder",
        "render_report": "t2a.pipeline.html_report",
        "run_state": "t2a.pipeline.runstate",
        "save_design": "t2a.pipeline.runfolder",
        "simulate_design": "t2a.pipeline.simulate",
        "UseLoads": "t2a.pipeline.use_loads",
        "write_program": "t2a.pipeline.program",
    },
)
