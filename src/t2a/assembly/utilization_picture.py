"""A picture of how hard the magnet connections work: the plan greyed, joints coloured.

`render_utilization` draws a plan's components as `t2a.render_boxes` does
(orthographic, numpy z-buffer, PNG), in light grey, and marks each given
`t2a.models.stability.ConnectionLoad` by its utilization (the fraction of the
connection's capacity in use, `UTILIZATION_BANDS`): a cube-cube face as a
coloured collar around the contact square, a cube-panel connection as the
panel itself, the components it joins tinted. The most used connection
(the first given, as `LoadCaseCheck.utilization` and `StabilityReport.weakest`
order them) gets its percentage written beside it. A legend strip below the
structure explains the colours.
"""

from __future__ import annotations

import io
from collections.abc import Sequence
from typing import Any

import numpy as np
from PIL import Image, ImageDraw

from t2a.assembly.components import component_boxes
from t2a.errors import PlanError
from t2a.models import AssemblyPlan
from t2a.models.stability import ConnectionLoad

__all__ = ["GREY_CUBE", "GREY_PANEL", "UTILIZATION_BANDS", "band_color", "render_utilization"]

#: (upper bound of utilization, RGB, legend text), lowest first; the last has no bound.
UTILIZATION_BANDS: tuple[tuple[float, tuple[int, int, int], str], ...] = (
    (0.5, (40, 160, 60), "under 50%"),
    (1.0 + 1e-9, (245, 150, 20), "50-100%"),
    (float("inf"), (215, 35, 35), "over 100%: fails"),
)
#: RGB of the components no listed connection touches.
GREY_CUBE = (214, 216, 220)
GREY_PANEL = (228, 226, 222)
#: How far the collar of a cube-cube connection stands out of the cubes, and its
#: width along the face normal, as fractions of the cube edge.
_COLLAR_OUT = 0.09
_COLLAR_HALF_WIDTH = 0.1
#: Share of the band colour in a joined component's tint.
_TINT = 0.45
_MARGIN = 0.04
_TEXT_RGB = (20, 20, 20)


def band_color(utilization: float) -> tuple[int, int, int]:
    """RGB of the `UTILIZATION_BANDS` band a utilization (fraction of capacity) falls in."""
    for bound, rgb, _ in UTILIZATION_BANDS:
        if utilization < bound:
            return rgb
    return UTILIZATION_BANDS[-1][1]


def render_utilization(
    plan: AssemblyPlan,
    connections: Sequence[ConnectionLoad],
    *,
    size: int = 768,
    view: Any = "isometric",
    title: str = "",
) -> bytes:
    """The plan in grey with ``connections`` coloured by utilization, and a legend.

    Args:
        plan: the plan the connections were found in (their build steps index
            ``plan.components``).
        connections: the connections to colour, most used first, e.g. a
            `LoadCaseCheck.utilization` or ``(report.weakest,)``; empty draws
            the plan in grey.
        size: width in pixels; the structure fills the top ``size`` x ``size``
            square, the legend a strip of about ``size / 10`` below it.
        view: a view name or a direction towards the viewer (see `t2a.render_boxes`).
        title: a line written in the legend strip (e.g. the load case and its margin).

    Returns:
        PNG bytes, RGB.

    Raises:
        PlanError: an empty plan, or a connection whose build steps are not in it.
    """
    from t2a.render.api import render_boxes
    from t2a.render.camera import fit_camera
    from t2a.render.glyphs import load_font, stroke_width
    from t2a.render.scene import box_quads
    from t2a.render.shading import encode_png

    if not plan.components:
        raise PlanError("the plan has no component to draw")
    n = len(plan.components)
    for c in connections:
        if not (0 <= c.first < n and 0 <= c.second < n):
            raise PlanError(
                f"the connection between build steps {c.first} and {c.second} is not in this "
                f"plan of {n} components; draw a check with the plan it was made from"
            )
    lo, hi, is_panel = component_boxes(plan)
    colors = np.where(is_panel[:, None], GREY_PANEL, GREY_CUBE).astype(float)
    worst = np.full(n, -np.inf)
    extra_lo, extra_hi, extra_rgb = [], [], []
    e = plan.library.cube_edge
    for c in connections:
        for step in (c.first, c.second):
            worst[step] = max(worst[step], c.utilization)
        if c.kind == "cube-cube":
            box_lo, box_hi = _collar(plan, c, e)
            extra_lo.append(box_lo)
            extra_hi.append(box_hi)
            extra_rgb.append(band_color(c.utilization))
    touched = np.isfinite(worst)
    for step in map(int, np.flatnonzero(touched)):
        rgb = np.asarray(band_color(float(worst[step])), float)
        full = is_panel[step] and any(
            c.kind == "cube-panel" and c.second == step for c in connections
        )
        colors[step] = rgb if full else _TINT * rgb + (1 - _TINT) * colors[step]
    if extra_lo:
        lo = np.vstack([lo, extra_lo])
        hi = np.vstack([hi, extra_hi])
        colors = np.vstack([colors, extra_rgb])
    png = render_boxes(lo, hi, np.rint(colors).astype(np.uint8), size=size, view=view)
    picture = Image.open(io.BytesIO(png)).convert("RGB")
    strip = max(40, size // 10)
    canvas = Image.new("RGB", (size, size + strip), (255, 255, 255))
    canvas.paste(picture, (0, 0))
    draw = ImageDraw.Draw(canvas)
    font_size = max(10, strip // 4)
    font = load_font(font_size)
    if connections:
        # the same camera as render_boxes: fitted to every drawn face
        corners, _ = box_quads(lo, hi)
        camera = fit_camera(view, corners.reshape(-1, 3), size, margin=_MARGIN)
        top = connections[0]
        xy, depth = camera.project(_contact_points(plan, top, e))
        x, y = (float(v) for v in xy[int(np.argmax(depth))])  # the one nearest the viewer
        r = max(3.0, size / 160)
        draw.ellipse([x - r, y - r, x + r, y + r], fill=_TEXT_RGB, outline=(255, 255, 255))
        draw.text(
            (x + 2 * r, y - 2 * r),
            f"{top.utilization:.0%}",
            font=font,
            fill=_TEXT_RGB,
            anchor="ls",
            stroke_width=stroke_width(font_size),
            stroke_fill=(255, 255, 255),
        )
    _legend(draw, font, font_size, size, strip, title)
    return encode_png(canvas)


def _collar(plan: AssemblyPlan, c: ConnectionLoad, e: float) -> tuple[np.ndarray, np.ndarray]:
    """(min, max) corners of the collar around the contact square of a cube-cube connection."""
    a = plan.coordinates[c.first, :3]
    b = plan.coordinates[c.second, :3]
    mid = (a + b) / 2
    half = np.full(3, e / 2 + _COLLAR_OUT * e)
    half[int(np.argmax(np.abs(b - a)))] = _COLLAR_HALF_WIDTH * e
    return mid - half, mid + half


def _contact_points(plan: AssemblyPlan, c: ConnectionLoad, e: float) -> np.ndarray:
    """(k, 3) points where a connection's percentage may be pinned: the panel's centre, or
    the corners of the collar (metres, build frame)."""
    if c.kind == "cube-panel":
        return plan.coordinates[c.second : c.second + 1, :3]
    box_lo, box_hi = _collar(plan, c, e)
    pick = np.array([[i, j, k] for i in (0, 1) for j in (0, 1) for k in (0, 1)], bool)
    return np.where(pick, box_hi, box_lo)


def _legend(
    draw: ImageDraw.ImageDraw, font: Any, font_size: int, size: int, strip: int, title: str
) -> None:
    """Swatches and texts of `UTILIZATION_BANDS` (and the title) in the strip below the picture."""
    pad = max(4, strip // 8)
    base = size + strip - pad
    x = pad
    box = font_size
    draw.text((x, base), "magnet use:", font=font, fill=_TEXT_RGB, anchor="ls")
    x += int(draw.textlength("magnet use:", font=font)) + pad
    for _, rgb, text in UTILIZATION_BANDS:
        draw.rectangle([x, base - box, x + box, base], fill=rgb, outline=(60, 60, 60))
        x += box + pad // 2
        draw.text((x, base), text, font=font, fill=_TEXT_RGB, anchor="ls")
        x += int(draw.textlength(text, font=font)) + 2 * pad
    if title:
        draw.text((pad, size + pad + font_size), title, font=font, fill=_TEXT_RGB, anchor="ls")
