"""`AssignContext`: everything an assigner may look at, in one object.

An assigner plugin receives one context and returns a `t2a.Assignment`. For a
first assignment ``previous`` and ``request`` are None; for feedback (the
paper's task 3) they hold the assignment being revised and the person's words.
Images are rendered on first use, so assigners that do not need pictures
never pay for them. `Images` (in `t2a.models.images`) is re-exported here.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from t2a.models import Assignment, LabeledFaces, Mesh, VoxelGrid
from t2a.models.images import Images

__all__ = ["AssignContext", "Images"]


@dataclass
class AssignContext:
    """Input of an assigner.

    Attributes:
        prompt: the user's description of the object ("make me a chair").
        faces: the labeled faces the labels refer to.
        grid: the voxel grid the faces were made from (None when not at hand).
        mesh: the normalized mesh (None for a run loaded without it).
        component: component type to place; the paper uses ``"panel"``.
        previous: for feedback, the assignment being revised.
        request: for feedback, the person's words.
        options: assigner-specific keyword options.
        renderer: name of the renderer used when images are needed.
    """

    prompt: str
    faces: LabeledFaces
    grid: VoxelGrid | None = None
    mesh: Mesh | None = None
    component: str = "panel"
    previous: Assignment | None = None
    request: str | None = None
    options: dict[str, Any] = field(default_factory=dict)
    renderer: str = "default"
    _images: Images | None = field(default=None, repr=False)

    @property
    def is_feedback(self) -> bool:
        """True when this context asks to revise ``previous`` after ``request``."""
        return self.request is not None

    @property
    def images(self) -> Images:
        """The pictures, rendered with ``renderer`` on first use."""
        if self._images is None:
            from t2a.plugins import get_renderer

            renderer = get_renderer(self.renderer)
            view = renderer.render_mesh(self.mesh) if self.mesh is not None else b""
            label_views = renderer.render_labels(self.faces)
            self._images = Images(
                view=view, labels=tuple(label_views.images), label_views=label_views
            )
        return self._images

    def with_images(self, images: Images) -> AssignContext:
        """Use pictures made elsewhere (for example, loaded from a run folder)."""
        self._images = images
        return self
