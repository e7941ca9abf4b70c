"""What a `Design` says about itself: its headline numbers and its notebook view."""

from __future__ import annotations

import html
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from t2a.pipeline.design import Design

__all__ = ["design_summary", "notebook_html"]


def design_summary(design: Design) -> dict[str, Any]:
    """The headline numbers of the run, JSON-ready (`Design.summary`)."""
    out: dict[str, Any] = {"prompt": design.prompt}
    if design.grid is not None:
        out["cubes"] = design.grid.count
    out["scale"] = None if design.scale is None else design.scale.model_dump(mode="json")
    if design.faces is not None:
        out["labels"] = len(design.faces.labels)
    if design.history is not None:
        a = design.assignment
        out.update(
            revision=a.revision,
            method=a.method,
            panel_labels=list(a.labels),
            parts=list(a.parts),
        )
    if design.plan is not None:
        out["components"] = len(design.plan.components)
        out["panels"] = int((design.plan.types == 1).sum())
    if design.stability is not None:
        out["stable"] = bool(design.stability.stable)
        out["holds_loads"] = bool(design.stability.holds_loads)
        out["load_cases"] = {c.name: bool(c.stable) for c in design.stability.load_cases}
    out["feasible"] = design.feasible
    if design.repair_log:
        out["repairs"] = [r.model_dump(mode="json") for r in design.repair_log]
    if design.built is not None:
        from t2a.pipeline.edits import edit_summary

        out["edit"] = edit_summary(design)
    if design.placement != (0.0, 0.0, 0.0):
        out["placement"] = list(design.placement)
    out["timings"] = {k: round(v, 4) for k, v in design.timings.items()}
    return out


def notebook_html(design: Design) -> str:
    """`Design._repr_html_`: the 3D viewer (once planned), the pictures and the summary."""
    from t2a.pipeline.html_report import data_uri
    from t2a.view import viewer_html

    rows = "".join(
        f"<tr><th style='text-align:left'>{html.escape(str(k))}</th>"
        f"<td>{html.escape(str(v))}</td></tr>"
        for k, v in design_summary(design).items()
        if k != "timings"
    )
    pics = ""
    if design.images is not None:
        pics = "".join(
            f"<img src='{data_uri(png)}' style='width:32%;margin:0.5%' alt='view'>"
            for png in (design.images.view, *design.images.labels)
        )
    planned = design.plan is not None and bool(design.plan.components)
    view = viewer_html(design, height=480) if planned else ""
    return f"<div>{view}<div>{pics}</div><table>{rows}</table></div>"
