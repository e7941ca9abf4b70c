"""The viewer as HTML: a self-contained fragment, a whole page, and a browser window.

The fragment inlines everything it needs (the vendored three.js bundle,
``viewer.js``, its CSS and the design's data), so it works offline from a
``file://`` page, in a notebook output and in a served page, any number of
times in one document: each copy has its own element id, and the scripts
define their globals once.
"""

from __future__ import annotations

import html
import json
import tempfile
import uuid
import webbrowser
from functools import cache
from importlib.resources import files
from pathlib import Path
from typing import Any

from t2a.view.data import viewer_data

__all__ = ["open_viewer", "three_version", "viewer_html", "viewer_page"]

_ID_CHARS = frozenset("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789-_")


@cache
def _asset(name: str) -> str:
    """The text of a file of this package (``viewer.js``, ``vendor/...``), safe in a <script>."""
    text = files("t2a.view").joinpath(name).read_text(encoding="utf-8")
    # "</script" would end the inline element early; "<\/" means "</" in JS strings.
    return text.replace("</script", "<\\/script")


def three_version() -> str:
    """The npm version of the vendored three.js (``vendor/VERSION``)."""
    return files("t2a.view").joinpath("vendor/VERSION").read_text(encoding="utf-8").strip()


def _json_script(data: dict[str, Any]) -> str:
    """``data`` as JSON that cannot end its <script> element or open a comment."""
    text = json.dumps(data, separators=(",", ":"), allow_nan=False)
    return text.replace("<", "\\u003c").replace(">", "\\u003e").replace("&", "\\u0026")


def _element_id(element_id: str | None) -> str:
    if element_id is None:
        return "t2a-view-" + uuid.uuid4().hex[:12]
    if not element_id or not set(element_id) <= _ID_CHARS or not element_id[0].isalpha():
        raise ValueError(
            f"element_id must start with a letter and hold only letters, digits, '-' and '_', "
            f"got {element_id!r}"
        )
    return element_id


def viewer_html(source: Any, *, height: int = 560, element_id: str | None = None) -> str:
    """One self-contained HTML fragment (a <div> and its <script>s) showing ``source`` in 3D.

    The object turns with the mouse (drag: orbit, wheel: zoom, right drag: pan);
    a slider and a play button step through the build; check boxes show or hide
    the mesh, cubes, panels, labels and the cell; a click on a face or a
    component shows its label, direction, part, build step, robot status and
    stability utilization. The page script can reach the viewer as
    ``window.t2aView.viewers[element_id]`` (the last one mounted is also
    ``window.t2aViewer``).

    Args:
        source: a `t2a.Design` that has a plan, or a `t2a.pipeline.runstate.RunState`.
        height: the viewer's height in CSS pixels (its width fills the container).
        element_id: the id of the viewer's <div>; a fresh unique one by default.

    Raises:
        PlanError: ``source`` has no plan.
        ValueError: a height below 120 pixels or an element id that is not a plain name.
    """
    if isinstance(height, bool) or not isinstance(height, int) or height < 120:
        raise ValueError(f"height must be a whole number of pixels, at least 120; got {height!r}")
    vid = _element_id(element_id)
    data = _json_script(viewer_data(source))
    label = html.escape(f"3D view of {getattr(source, 'prompt', '') or 'the design'}")
    return (
        f"<div id='{vid}' class='t2a-viewer' style='height:{height}px' role='figure' "
        f"aria-label='{label}'><noscript>The 3D view needs JavaScript.</noscript></div>\n"
        f"<style>{_asset('viewer.css')}</style>\n"
        f"<script type='application/json' id='{vid}-data'>{data}</script>\n"
        f"<script>if(!window.T2A_THREE){{\n{_asset('vendor/three.bundle.min.js')}\n}}</script>\n"
        f"<script>{_asset('viewer.js')}\n{_asset('viewer_pick.js')}</script>\n"
        f"<script>window.t2aView.mount('{vid}');</script>\n"
    )


def viewer_page(source: Any, *, title: str | None = None) -> str:
    """A whole HTML document holding only the viewer of ``source`` (see `viewer_html`)."""
    prompt = getattr(source, "prompt", None) or "design"
    heading = html.escape(title if title is not None else f"t2a: {prompt}")
    return (
        "<!doctype html><html lang='en'><head><meta charset='utf-8'>"
        "<meta name='viewport' content='width=device-width,initial-scale=1'>"
        f"<title>{heading}</title>"
        "<style>body{font-family:system-ui,sans-serif;margin:1rem}</style></head><body>"
        f"<h1 style='font-size:1.3rem'>{heading}</h1>"
        f"{viewer_html(source, height=720)}</body></html>"
    )


def open_viewer(source: Any, *, browser: bool = True) -> Path:
    """Write `viewer_page` of ``source`` to a temporary HTML file and open it in a browser.

    Args:
        source: a planned `t2a.Design` or a `RunState`.
        browser: open the page with `webbrowser` (False: only write it).

    Returns:
        The path of the page (in the system's temporary folder; it is not removed).
    """
    with tempfile.NamedTemporaryFile(
        "w", suffix=".html", prefix="t2a-view-", delete=False, encoding="utf-8"
    ) as fh:
        fh.write(viewer_page(source))
        path = Path(fh.name)
    if browser:
        webbrowser.open(path.as_uri())
    return path
