"""``report.html``: one self-contained page a person reads (images inlined, no network).

The page is rendered from a `t2a.pipeline.runstate.RunState`, the value the run
folder is written from, never from files read back.
"""

from __future__ import annotations

import base64
import html
import math
from pathlib import Path
from typing import TYPE_CHECKING, Any

from t2a._files import write_atomic

if TYPE_CHECKING:
    from t2a.models.stability import LoadCaseCheck
    from t2a.pipeline.runstate import RunState

__all__ = ["data_uri", "render_report", "write_report"]

_CSS = """
body{font-family:system-ui,-apple-system,'Segoe UI',sans-serif;margin:2rem auto;max-width:72rem;
color:#222;padding:0 1rem}
h1{font-size:1.6rem;margin-bottom:.2rem} h2{font-size:1.2rem;margin-top:2rem;
border-bottom:1px solid #ddd;padding-bottom:.2rem}
.pics{display:flex;flex-wrap:wrap;gap:1rem} figure{margin:0;flex:1 1 20rem}
figure img{width:100%;border:1px solid #eee} figcaption{font-size:.85rem;color:#666}
table{border-collapse:collapse;margin:.5rem 0} td,th{border:1px solid #ddd;padding:.25rem .6rem;
text-align:left;vertical-align:top} th{background:#f6f6f6}
.ok{color:#176d2c;font-weight:600} .bad{color:#b3261e;font-weight:600} .muted{color:#777}
code{background:#f4f4f4;padding:0 .2rem}
"""


def data_uri(png: bytes) -> str:
    """A ``data:`` URI of PNG bytes, for inlining pictures."""
    return "data:image/png;base64," + base64.b64encode(png).decode("ascii")


def _e(value: Any) -> str:
    return html.escape(str(value))


def _table(rows: list[tuple[Any, ...]], header: tuple[str, ...]) -> str:
    head = "".join(f"<th>{_e(h)}</th>" for h in header)
    body = "".join("<tr>" + "".join(f"<td>{_e(c)}</td>" for c in row) + "</tr>" for row in rows)
    return f"<table><tr>{head}</tr>{body}</table>"


def _verdict(flag: bool | None, yes: str, no: str, unknown: str = "not checked") -> str:
    if flag is None:
        return f"<span class='muted'>{_e(unknown)}</span>"
    return f"<span class='ok'>{_e(yes)}</span>" if flag else f"<span class='bad'>{_e(no)}</span>"


def _pictures(state: RunState) -> str:
    figs = []
    if state.images is not None:
        figs.append((state.images.view, "shaded view (VLM task 1 input)"))
        for png, name in zip(state.images.labels, state.label_names):
            figs.append((png, f"labeled faces, {name} (VLM tasks 2 and 3 input)"))
    figs.append((state.assembly_png, "the assembly: cubes and panels"))
    return (
        "<div class='pics'>"
        + "".join(
            f"<figure><img src='{data_uri(png)}' alt='{_e(cap)}'><figcaption>{_e(cap)}"
            "</figcaption></figure>"
            for png, cap in figs
        )
        + "</div>"
    )


def _viewer(state: RunState) -> str:
    """The interactive 3D view (`t2a.view`), above the pictures the VLM saw."""
    from t2a.view import viewer_html

    if not state.plan.components:
        return ""
    return "<h2>3D view</h2>" + viewer_html(state)


def _assignment_section(state: RunState) -> str:
    a = state.assignment
    by = a.method + (f" ({a.provider}, {a.model})" if a.provider else "")
    out = [
        f"<p>Panels on labels <b>{_e(', '.join(map(str, a.labels)) or 'none')}</b>"
        f" for parts <b>{_e(', '.join(a.parts) or '-')}</b>, chosen by <code>{_e(by)}</code>"
        f" (revision {a.revision}).</p>"
    ]
    if a.notes:
        out.append("<ul>" + "".join(f"<li>{_e(n)}</li>" for n in a.notes) + "</ul>")
    rows = [
        (
            r.revision,
            r.feedback or "(first assignment)",
            r.method,
            ", ".join(map(str, r.labels)) or "none",
            ", ".join(r.parts) or "-",
        )
        for r in state.history.revisions
    ]
    out.append("<h3>History</h3>" + _table(rows, ("rev", "request", "by", "labels", "parts")))
    if a.exchanges:
        ex = [(x.task, x.reply) for x in a.exchanges]
        out.append("<h3>Model replies</h3>" + _table(ex, ("task", "raw reply")))
    return "".join(out)


def _faces_section(state: RunState) -> str:
    chosen = set(state.assignment.labels)
    rows = []
    for r in sorted(state.faces.regions, key=lambda r: (r.label is None, r.label or 0)):
        rows.append(
            (
                r.label if r.label is not None else "-",
                r.direction,
                len(r.faces),
                f"{r.centroid[2]:.2f}",
                "panel" if r.label in chosen else "",
                "" if r.reachable else r.reason,
            )
        )
    header = ("label", "direction", "voxel faces", "height (m)", "assigned", "unreachable")
    return _table(rows, header)


def _stability_section(state: RunState) -> str:
    s = state.stability
    if s is None:
        return "<p class='muted'>not checked</p>"
    lines = [f"<p>{_verdict(s.stable, 'stands', 'does not stand')}: {_e(s.message)}</p>"]
    if s.overhangs:
        lines.append(
            "<p>Overhangs held only by magnets: "
            + _e("; ".join(str(o.model_dump(mode="json")) for o in s.overhangs[:10]))
            + "</p>"
        )
    if s.load_cases:
        rows = [
            (
                case.name,
                "; ".join(load.describe() for load in case.loads) or "-",
                _margin_text(case.margin, case.exact),
                "holds" if case.stable else "does not hold",
            )
            for case in s.load_cases
        ]
        lines.append("<h3>Load cases</h3>")
        lines.append(_table(rows, ("case", "loads", "margin (× loads and gravity)", "")))
        lines.extend(_load_case(state, case) for case in s.load_cases)
    if s.load_notes:
        lines.append("<ul>" + "".join(f"<li>{_e(n)}</li>" for n in s.load_notes) + "</ul>")
    return "".join(lines)


def _margin_text(margin: float, exact: bool) -> str:
    """A load case's margin as the page shows it (inf and 0 spelled out)."""
    if math.isinf(margin):
        return "unbounded (compression and friction alone)"
    if margin == 0:
        return "0 (no equilibrium)"
    return ("at least " if not exact else "") + f"{margin:.2f}"


def _load_case(state: RunState, case: LoadCaseCheck) -> str:
    """One load case: its verdict and message, and its most used connections as a picture."""
    from t2a.assembly.utilization_picture import render_utilization

    out = [
        f"<h4>{_e(case.name)}</h4>"
        f"<p>{_verdict(case.stable, 'holds', 'does not hold')}: {_e(case.message)}</p>"
    ]
    if case.utilization:
        caption = (
            f"{case.name}: its {len(case.utilization)} most used magnet connections, "
            "coloured by the share of their capacity in use"
        )
        png = render_utilization(
            state.plan,
            case.utilization,
            size=640,
            title=f"{case.name}: margin {_margin_text(case.margin, case.exact)}",
        )
        out.append(
            f"<div class='pics'><figure><img src='{data_uri(png)}' alt='{_e(caption)}'>"
            f"<figcaption>{_e(caption)}</figcaption></figure></div>"
        )
    return "".join(out)


def _robot_section(state: RunState) -> str:
    f = state.feasibility
    if f is None:
        return "<p class='muted'>The robot check was not run.</p>"
    text = f.summary()
    verdict = _verdict(f.ok, "the UR20 can build it", "the UR20 cannot build it as planned")
    out = f"<p>{verdict}</p><pre>{_e(text)}</pre>"
    cell = state.options.cell
    if cell.turntable is not None and any(s.kind == "turn" for s in f.segments()):
        t = cell.turntable
        out += (
            "<p>The program turns the turntable: a PLC or the table's controller must answer "
            f"its handshake (target on output integer register {t.angle_register}, request on "
            f"output boolean register {t.request_register}, in position on input boolean "
            f"register {t.done_register}).</p>"
        )
    if cell.s1_refill_input is not None and any(c.refill for c in f.components):
        out += (
            "<p>The S1 panel stack runs empty: the program waits for the operator to refill it "
            f"and press the button on digital input {cell.s1_refill_input}.</p>"
        )
    return out


def _edit_section(state: RunState) -> str:
    """What the edit from the built object changes, and the disassembly if one was made."""
    from t2a.pipeline.edits import step_lines

    info = state.summary.get("edit") or {}
    b = state.built
    out = []
    if b.built is None:
        out.append("<p class='muted'>Not marked built (<code>t2a built RUN</code>).</p>")
    else:
        out.append(f"<p>Built at revision {_e(info.get('built_revision'))}.</p>")
    if b.edit is None and b.built is not None:
        out.append(f"<p class='muted'>{_e(info.get('changes', 'no edit'))}</p>")
    elif b.edit is not None:
        out.append(
            f"<p>{info['removed']} removed, {info['added']} added, {info['kept']} kept"
            f" ({info['moved']} taken off and put back because they are in the way):"
            f" {info['steps']} steps instead of {info['rebuild_steps']} to rebuild.</p>"
        )
        if "time_saved" in info:
            out.append(
                f"<p>Robot time: {info['edit_time']:.1f} s for the edit, "
                f"{info['rebuild_time']:.1f} s to rebuild: {info['time_saved']:.1f} s saved.</p>"
            )
        check = b.edit_check
        verdict = _verdict(
            None if check is None else check.ok,
            "the UR20 can make it",
            "the UR20 cannot make it as planned",
        )
        script = "edit.script written" if b.edit_program is not None else "no edit.script"
        out.append(f"<p>{verdict} ({script}).</p>")
        out.append(
            "<ol>" + "".join(f"<li>{_e(line)}</li>" for line in step_lines(b.edit)) + "</ol>"
        )
        notes = b.edit.operator_notes
        if notes:
            out.append(
                "<p>Operator:</p><ul>" + "".join(f"<li>{_e(n)}</li>" for n in notes) + "</ul>"
            )
    if b.disassembly is not None and b.disassembly_check is not None:
        out.append(
            f"<p>Disassembly: {len(b.disassembly.steps)} steps, "
            f"{_e(b.disassembly_check.summary().splitlines()[0])}"
            f" ({'disassembly.script written' if b.disassembly_program else 'no script'}).</p>"
        )
    return "".join(out)


def _scale_line(scale: dict[str, Any] | None) -> str:
    """The build size and why (`t2a.pipeline.scale.ScaleChoice`), or nothing when unknown."""
    if scale is None:
        return ""
    from t2a.pipeline.scale import ScaleChoice

    return f"<p>Scale: {_e(ScaleChoice.model_validate(scale).line())}</p>"


def _repairs_section(repairs: list[dict[str, Any]]) -> str:
    """The repairs tried on the plan (`t2a.pipeline.repair.Repair`), the applied one first."""
    from t2a.pipeline.repair import Repair

    tried = [Repair.model_validate(r) for r in repairs]
    applied = [r for r in tried if r.applied]
    out = []
    if applied:
        out.append("<p>Applied: " + "; ".join(_e(r.line()) for r in applied) + "</p>")
    elif any(r.feasible for r in tried):
        out.append(
            "<p>A repair makes the plan feasible; <code>t2a run --repair</code> applies it.</p>"
        )
    else:
        out.append("<p class='bad'>No repair tried makes the plan feasible.</p>")
    rows = [
        (
            r.kind,
            r.description,
            "feasible" if r.feasible else f"{r.failing} of {r.components} fail",
            ", ".join(r.lost) or "-",
            f"{r.seconds:.1f}",
            "applied" if r.applied else "",
        )
        for r in tried
    ]
    header = ("repair", "change", "robot check", "function lost", "seconds", "")
    return "".join(out) + _table(rows, header)


def _rows(data: dict[str, Any]) -> list[tuple[str, Any]]:
    """The scalar entries of ``data``, for a two-column table."""
    return [(k, v) for k, v in data.items() if not isinstance(v, (dict, list))]


def render_report(state: RunState) -> str:
    """The HTML text of the report of a run."""
    summary = state.summary
    parts = [
        "<!doctype html><html lang='en'><head><meta charset='utf-8'>",
        f"<title>t2a: {_e(state.prompt)}</title><style>{_CSS}</style></head><body>",
        f"<h1>{_e(state.prompt)}</h1>",
        f"<p class='muted'>t2a run: {summary.get('cubes', 0)} cubes, "
        f"{summary.get('panels', 0)} panels, {summary.get('labels', 0)} labeled faces.</p>",
        _scale_line(summary.get("scale")),
        _viewer(state),
        _pictures(state),
        "<h2>Assignment</h2>",
        _assignment_section(state),
        "<h2>Labeled faces</h2>",
        _faces_section(state),
        "<h2>Bill of materials</h2>",
        _table(_rows(state.bom.model_dump(mode="json")), ("item", "value")),
        "<h2>Stability</h2>",
        _stability_section(state),
        "<h2>Robot</h2>",
        _robot_section(state),
    ]
    if state.built.built is not None or state.built.disassembly is not None:
        parts += ["<h2>Edit from the built object</h2>", _edit_section(state)]
    if summary.get("repairs"):
        parts += ["<h2>Repairs</h2>", _repairs_section(summary["repairs"])]
    if state.simulation is not None:
        parts += ["<h2>Simulation</h2>", _table(_rows(state.simulation), ("measure", "value"))]
    timing_rows = [(k, f"{v:.3f}") for k, v in state.timings.items()]
    parts += ["<h2>Stage timings</h2>", _table(timing_rows, ("stage", "seconds"))]
    parts.append("</body></html>")
    return "\n".join(parts)


def write_report(state: RunState, folder: Path) -> Path:
    """Write ``folder/report.html`` atomically and return its path."""
    return write_atomic(folder / "report.html", render_report(state))
