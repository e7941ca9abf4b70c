"""`t2a.assign` and `t2a.feedback`: run an assigner on one context.

Both build a `t2a.reason.context.AssignContext` and hand it to the assigner
registered under ``method`` (`t2a.get_assigner`). The result is checked: every
label must exist on the faces, and a revision must follow its predecessor.
"""

from __future__ import annotations

from typing import Any

from t2a._text import clean_prompt, clean_request
from t2a.errors import AssignmentError
from t2a.models import Assignment, LabeledFaces, Mesh, VoxelGrid
from t2a.models.images import Images
from t2a.plugins import get_assigner
from t2a.reason.context import AssignContext

__all__ = ["assign", "feedback"]

#: The assigner that revises assignments made by methods that cannot revise.
FALLBACK_REVISER = "heuristic"


def _check_faces(faces: Any) -> None:
    if not isinstance(faces, LabeledFaces):
        raise AssignmentError(
            f"assigners need t2a.LabeledFaces (from t2a.label_faces), got {type(faces).__name__}"
        )


def _check(result: Any, faces: LabeledFaces, method: str) -> Assignment:
    if not isinstance(result, Assignment):
        raise AssignmentError(
            f"the assigner {method!r} returned {type(result).__name__}, not a t2a.Assignment"
        )
    bad = sorted(set(result.labels) - set(faces.labels))
    if bad:
        raise AssignmentError(
            f"the assigner {method!r} chose label(s) {bad} that these faces do not have; "
            f"the labels are {faces.labels}"
        )
    return result


def assign(
    prompt: str,
    faces: LabeledFaces,
    *,
    method: str = "heuristic",
    component: str = "panel",
    images: Images | None = None,
    grid: VoxelGrid | None = None,
    mesh: Mesh | None = None,
    renderer: str = "default",
    **options: Any,
) -> Assignment:
    """Decide which labeled faces get ``component``.

    Args:
        prompt: the user's description of the object ("make me a chair").
        faces: the labeled faces (`t2a.label_faces`).
        method: a registered assigner: ``heuristic`` (offline default), ``vlm``,
            ``rule``, ``random``, or a plugin's.
        component: the component type; the paper's is ``"panel"``.
        images: pictures made elsewhere; otherwise rendered with ``renderer``
            only if the method looks at them.
        grid: the voxel grid behind ``faces`` (sharpens geometric descriptors).
        mesh: the normalized mesh (for the shaded view).
        renderer: renderer name used when images are needed.
        **options: the assigner's own options (e.g. ``seed`` for ``random``).

    Returns:
        revision 0 of the assignment, with its method and reasons in ``notes``.

    Raises:
        PromptError: the prompt is not a string, is not valid text or is empty
            (`t2a._text.clean_prompt`; it is kept cleaned).
        AssignmentError: the assigner failed or chose labels that do not exist.
        UnknownBackendError: no assigner is called ``method``.
    """
    prompt = clean_prompt(prompt)
    _check_faces(faces)
    backend = get_assigner(method)
    context = AssignContext(
        prompt=prompt,
        faces=faces,
        grid=grid,
        mesh=mesh,
        component=component,
        options=dict(options),
        renderer=renderer,
    )
    if images is not None:
        context.with_images(images)
    return _check(backend.assign(context), faces, method)


def feedback(
    previous: Assignment,
    text: str,
    faces: LabeledFaces,
    *,
    images: Images | None = None,
    method: str | None = None,
    grid: VoxelGrid | None = None,
    mesh: Mesh | None = None,
    renderer: str = "default",
    **options: Any,
) -> Assignment:
    """Revise an assignment after a person's request (the paper's task 3).

    Args:
        previous: the assignment to revise.
        text: the request ("panels only on the seat", "also the base").
        faces: the labeled faces ``previous`` refers to.
        images: labeled pictures made elsewhere (used by ``vlm``).
        method: the assigner that revises; default ``previous.method``. Methods
            that cannot revise (the ``rule`` and ``random`` baselines) hand the
            request to ``heuristic`` (without their options), and the result
            says so in its notes.
        grid: the voxel grid behind ``faces``.
        mesh: the normalized mesh.
        renderer: renderer name used when images are needed.
        **options: the assigner's own options.

    Returns:
        the next revision: ``revision = previous.revision + 1``, ``feedback = text``.

    Raises:
        AssignmentError: the request is not a string or cannot be understood (the
            message suggests phrasings), or names parts or labels the object does not
            have, or parts the robot cannot reach.
    """
    text = clean_request(text)
    _check_faces(faces)
    if not isinstance(previous, Assignment):
        raise AssignmentError(
            f"feedback revises a t2a.Assignment (from t2a.assign), got {type(previous).__name__}"
        )
    stale = sorted(set(previous.labels) - set(faces.labels))
    if stale:
        raise AssignmentError(
            f"the assignment to revise has label(s) {stale} that these faces do not have; "
            "pass the labeled faces it was made on"
        )
    name = method or previous.method
    backend = get_assigner(name)
    handed = None
    if not backend.revises:
        handed = f"{name} does not revise assignments; the {FALLBACK_REVISER} read the request"
        if options:
            handed += f" (the options for {name}, {', '.join(sorted(options))}, do not apply)"
            options = {}
        name = FALLBACK_REVISER
        backend = get_assigner(name)
    context = AssignContext(
        prompt=previous.prompt,
        faces=faces,
        grid=grid,
        mesh=mesh,
        component=previous.component,
        previous=previous,
        request=text,
        options=dict(options),
        renderer=renderer,
    )
    if images is not None:
        context.with_images(images)
    result = _check(backend.assign(context), faces, name)
    update: dict[str, Any] = {}
    if result.revision != previous.revision + 1:
        update["revision"] = previous.revision + 1
    if result.feedback != text:
        update["feedback"] = text
    if handed:
        update["notes"] = (handed, *result.notes)
    return result.model_copy(update=update) if update else result
