"""The interactive 3D viewer: three.js in one self-contained HTML fragment.

`viewer_html` shows a planned design (mesh, cubes, panels, labeled faces, the
cell) with orbit and zoom, a build-step slider, layer toggles and a click that
tells what a face or component is. ``report.html``, `t2a.Design._repr_html_`
(notebooks) and ``design.show()`` use it. three.js is vendored in
``t2a/view/vendor/`` (MIT, see ``three-LICENSE``); ``scripts/update_three.sh``
refreshes it from npm.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from t2a._lazy import lazy_exports

if TYPE_CHECKING:
    from t2a.view.data import viewer_data
    from t2a.view.page import open_viewer, three_version, viewer_html, viewer_page

__all__ = ["open_viewer", "three_version", "viewer_data", "viewer_html", "viewer_page"]

__getattr__, __dir__ = lazy_exports(
    __name__,
    {
        "open_viewer": "t2a.view.page",
        "three_version": "t2a.view.page",
        "viewer_data": "t2a.view.data",
        "viewer_html": "t2a.view.page",
        "viewer_page": "t2a.view.page",
    },
)
