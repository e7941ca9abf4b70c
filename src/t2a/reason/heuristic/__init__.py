"""The `heuristic` assigner and what it knows, one concept a module.

- `assigner`: `HeuristicAssigner`, the offline default (steps 1 and 2 of the paper).
- `objects`: the table of object functions (which parts of an object need panels);
  `objects_built` its built things (beds, cabinets, stairs, houses...); `parts`
  the shape of its entries.
- `recognize`: which object of the table a prompt asks for.
- `descriptors`: geometric descriptors of labeled regions (what it sees).
- `locate`: the finders that locate a part on the labeled faces (`seating`: seats,
  backrests and armrests; `locate_more`: treads, rungs, roofs, fronts, mattresses...;
  `found`: what a finder returns).
- `request`, `cues`, `reader`: a feedback request, the words it is read by, its reading.
- `revise`: a request applied to the object's parts (task 3).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from t2a._lazy import lazy_exports

if TYPE_CHECKING:
    from t2a.reason.heuristic.assigner import HeuristicAssigner
    from t2a.reason.heuristic.recognize import object_for

__all__ = ["HeuristicAssigner", "object_for"]

__getattr__, __dir__ = lazy_exports(
    __name__,
    {
        "HeuristicAssigner": "t2a.reason.heuristic.assigner",
        "object_for": "t2a.reason.heuristic.recognize",
    },
)
