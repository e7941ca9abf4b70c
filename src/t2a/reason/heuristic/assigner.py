"""The `heuristic` assigner: the paper's two reasoning steps without a model.

Step 1 (function-aware part selection): recognise the object in the prompt
(`t2a.reason.heuristic.recognize`) and look up, in the table of
`t2a.reason.heuristic.objects`, which of its parts need a panel.
Step 2 (geometry-aware label mapping): find those parts on the labeled faces
with the geometric finders of `t2a.reason.heuristic.locate`. Feedback (task 3)
is read by `t2a.reason.heuristic.reader` and applied by
`t2a.reason.heuristic.revise`, which finds its part words the same way.

It decides from geometry alone: region directions, planes, areas and the
voxel occupancy. It never reads the part names on regions or grids; those are
the ground truth that tests and benchmarks judge it by.
"""

from __future__ import annotations

from pydantic import BaseModel, ConfigDict

from t2a.errors import AssignmentError
from t2a.models import Assignment
from t2a.plugins.backends import Assigner
from t2a.reason.context import AssignContext
from t2a.reason.heuristic.descriptors import describe
from t2a.reason.heuristic.locate import Locator
from t2a.reason.heuristic.recognize import object_for
from t2a.reason.heuristic.revise import revise

__all__ = ["HeuristicAssigner"]


class HeuristicAssigner(Assigner):
    """Offline default: a table of object functions plus geometric descriptors."""

    name = "heuristic"
    description = "offline, no model: object-function table + geometry of the labeled faces"
    revises = True

    class Options(BaseModel):
        """Options of the heuristic.

        Attributes:
            object: an object name from the table to use instead of reading the prompt.
        """

        model_config = ConfigDict(extra="forbid")
        object: str | None = None

    def assign(self, context: AssignContext) -> Assignment:
        """First assignment, or the next revision when ``context.is_feedback``."""
        opts = self.parse_options(context.options)
        if context.component != "panel":
            raise AssignmentError(
                f"the heuristic only knows where panels go, not {context.component!r} "
                "components; use component='panel' or method='vlm'"
            )
        obj, how = object_for(context.prompt, opts.object)
        d = describe(context.faces, context.grid)
        loc = Locator(d)
        if context.is_feedback:
            return revise(context, obj, d, loc, method=self.name)
        notes = [how]
        labels: set[int] = set()
        parts: list[str] = []
        for part in obj.panel_parts:
            got = loc.find(part.finder)
            if got:
                labels |= {int(d.label[i]) for i in got.regions}
                parts.append(part.name)
                notes.append(f"{part.name} ({part.why}): {got.reason}")
            else:
                notes.append(f"{part.name} not found ({part.why}): {got.reason}")
        skipped = [p.name for p in obj.parts if not p.panel]
        if skipped:
            notes.append("no panels on " + ", ".join(skipped) + " (structure, not surfaces)")
        return Assignment(
            prompt=context.prompt,
            component=context.component,
            labels=tuple(sorted(labels)),
            parts=tuple(parts),
            method=self.name,
            notes=tuple(notes),
        )
