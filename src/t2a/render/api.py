"""The three pictures: a shaded mesh, labeled voxel faces, and coloured boxes.

All three are orthographic (axonometric) views on a white background,
rasterized in numpy with an exact z-buffer, and returned as PNG bytes that
depend only on the input (no GPU, no display, no timestamps).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from t2a.errors import RenderError
from t2a.models import LabeledFaces, Mesh
from t2a.models.directions import NORMALS
from t2a.render.camera import Camera, ViewSpec, fit_camera, view_direction, view_name
from t2a.render.glyphs import font_sizes
from t2a.render.label_draw import draw_placements
from t2a.render.label_layout import Anchors, LabelBox, place_labels, region_anchors
from t2a.render.raster import rasterize
from t2a.render.scene import FaceScene, box_quads, face_scene, shared_faces
from t2a.render.shading import (
    boundaries,
    composite8,
    downsample,
    encode_png,
    label_color,
    shade,
    thicken,
    to_image,
)
from t2a.render.views import LabelPlacement, LabelViews

__all__ = [
    "DEFAULT_VIEW",
    "EXTRA_VIEWS",
    "LABEL_VIEWS",
    "label_buffer",
    "render_boxes",
    "render_labels",
    "render_mesh",
]

#: View of `render_mesh` and `render_boxes` unless told otherwise.
DEFAULT_VIEW = "isometric"
#: The two opposite views of `render_labels`: together they see both sides.
LABEL_VIEWS: tuple[str, ...] = ("front-left-above", "back-right-above")
#: Views tried, in this order, for a third picture of labels the others miss.
EXTRA_VIEWS: tuple[str, ...] = (
    "front-right-above",
    "back-left-above",
    "front-left-below",
    "back-right-below",
    "front-right-below",
    "back-left-below",
    "top",
    "front-steep",
    "back-steep",
    "left-steep",
    "right-steep",
    "front",
    "back",
    "left",
    "right",
    "bottom",
)

MESH_RGB = (178.0, 190.0, 206.0)
LINE_RGB = (45.0, 45.0, 52.0)
_FACING = 1e-9


# --------------------------------------------------------------------------- labels
@dataclass(frozen=True)
class _View:
    png: bytes
    anchors: Anchors
    placements: dict[int, LabelBox]


def _front_faces(scene: FaceScene, camera: Camera) -> np.ndarray:
    return np.flatnonzero(NORMALS[scene.direction] @ camera.direction > _FACING)


def _region_buffer(scene: FaceScene, camera: Camera) -> tuple[np.ndarray, np.ndarray]:
    """(face index buffer, region index buffer), -1 for background."""
    front = _front_faces(scene, camera)
    xy, depth = camera.project(scene.corners[front])
    ids = rasterize(xy, depth, camera.width, camera.height).ids
    if len(front) == 0:  # every face points away from this view
        return ids.astype(np.int64), ids.astype(np.int64)
    face = np.where(ids >= 0, front[np.maximum(ids, 0)], -1)
    region = np.where(face >= 0, scene.region[np.maximum(face, 0)], -1)
    return face, region


def _label_view(scene: FaceScene, camera: Camera, texts: dict[int, str], sizes: list[int]) -> _View:
    face, region = _region_buffer(scene, camera)
    shades = shade(NORMALS[scene.direction], camera)
    # Unreachable faces stay light whichever way they face: muted, not dark.
    muted = scene.labels[scene.region] <= 0
    shades[muted] = 0.88 + 0.12 * shades[muted]
    colors = label_color(scene.labels)[scene.region] * shades[:, None]
    lines = []
    side = float(np.linalg.norm(scene.corners[0, 1] - scene.corners[0, 0]))
    if side * camera.scale >= 6.0:  # faint cube edges only where faces are big enough
        lines.append((boundaries(face), (0.0, 0.0, 0.0), 0.16))
    width = max(1, round(camera.width / 512))
    lines.append((thicken(boundaries(region), width), LINE_RGB, 0.92))
    image = to_image(composite8(face, colors, lines))
    anchors = region_anchors(region, len(scene.labels))
    placements = place_labels(region, anchors, texts, sizes=sizes)
    draw_placements(image, placements)
    return _View(encode_png(image), anchors, {p.region: p for p in placements})


def _view_records(view: _View, regions: list[int], labels: list[int]) -> tuple[LabelPlacement, ...]:
    out = []
    for r, lab in zip(regions, labels):
        area = int(view.anchors.area[r])
        p = view.placements.get(r)
        out.append(
            LabelPlacement(
                label=lab,
                visible=area > 0,
                area=area,
                anchor=p.anchor if p is not None else None,
                text_box=p.box if p is not None else None,
                font_size=p.font_size if p is not None else None,
                placement=p.kind if p is not None else None,
            )
        )
    return tuple(out)


def _best_extra_view(
    scene: FaceScene, points: np.ndarray, hidden: list[int], taken: list[np.ndarray], size: int
) -> str | None:
    """The candidate view showing most of the hidden regions (None if none shows any)."""
    probe = min(size, 256)
    best, best_score = None, (0, 0)
    for name in EXTRA_VIEWS:
        d = view_direction(name)
        if any(float(d @ t) > 1.0 - 1e-6 for t in taken):
            continue
        _, region = _region_buffer(scene, fit_camera(name, points, probe))
        area = np.bincount(region[region >= 0], minlength=len(scene.labels))
        shown = area[hidden]
        score = (int((shown > 0).sum()), int(shown.sum()))
        if score > best_score:
            best, best_score = name, score
    return best


def label_buffer(
    faces: LabeledFaces,
    *,
    size: int = 1024,
    view: ViewSpec = LABEL_VIEWS[0],
    margin: float = 0.04,
) -> np.ndarray:
    """The label seen at each pixel of one view of `render_labels`' pictures.

    Same camera as `render_labels` with the same ``size`` and ``margin``, so
    it tells which label a pixel of those images shows (for checks, or a
    click-to-pick interface).

    Returns:
        (size, size) int64: the label, 0 on an unlabeled (unreachable) face,
        -1 on the background; row ``y``, column ``x``.
    """
    scene = face_scene(faces)
    if len(scene.corners) == 0:
        raise RenderError("the labeled faces hold no faces to draw; label a non-empty grid first")
    camera = fit_camera(view, scene.corners.reshape(-1, 3), size, margin=margin)
    _, region = _region_buffer(scene, camera)
    return np.where(region >= 0, scene.labels[np.maximum(region, 0)], -1)


def render_labels(
    faces: LabeledFaces,
    *,
    size: int = 1024,
    views: Sequence[ViewSpec] = LABEL_VIEWS,
    extra_view: bool = True,
    font_size: int | None = None,
    margin: float = 0.04,
) -> LabelViews:
    """Labeled axonometric pictures of the exterior voxel faces, from several sides.

    Every member face of every region is drawn as a square of side
    ``faces.pitch``; faces of labeled regions get a pastel colour per label,
    unreachable regions a muted grey and no number. Region borders are dark
    lines, single voxel faces faint ones. Each visible label's number is drawn
    where its region is actually visible (exact occlusion), legible (scaled
    font, white outline), and never over another number.

    Args:
        faces: the labeled faces (from `t2a.label_faces`).
        size: width and height of each picture, pixels.
        views: view names or directions towards the viewer; by default
            front-left-above and back-right-above, which together show both sides.
        extra_view: when some label shows in none of ``views``, add the view
            (from `EXTRA_VIEWS`) that shows most of them, if any does.
        font_size: largest font size in pixels (default about size / 32).
        margin: blank border on each side, as a fraction of ``size``.

    Returns:
        `LabelViews`: PNG bytes per view and, per view and label, visibility,
        anchor pixel, visible area and where the number went.

    Raises:
        RenderError: no faces to draw, no views, or a bad size or view.
    """
    scene = face_scene(faces)
    if len(scene.corners) == 0:
        raise RenderError("the labeled faces hold no faces to draw; label a non-empty grid first")
    views = list(views)
    if not views:
        raise RenderError("render_labels needs at least one view")
    points = scene.corners.reshape(-1, 3)
    order = sorted((int(lab), r) for r, lab in enumerate(scene.labels) if lab > 0)
    labels = [lab for lab, _ in order]
    regions = [r for _, r in order]
    texts = {r: str(lab) for lab, r in order}
    sizes = font_sizes(size, font_size)

    rendered = [
        _label_view(scene, fit_camera(v, points, size, margin=margin), texts, sizes) for v in views
    ]
    names = [view_name(v) for v in views]
    directions = [view_direction(v) for v in views]
    seen = np.zeros(len(scene.labels), dtype=bool)
    for v in rendered:
        seen |= v.anchors.area > 0
    hidden = [r for r in regions if not seen[r]]
    extra = False
    if extra_view and hidden:
        best = _best_extra_view(scene, points, hidden, directions, size)
        if best is not None:
            view = _label_view(scene, fit_camera(best, points, size, margin=margin), texts, sizes)
            rendered.append(view)
            names.append(best)
            directions.append(view_direction(best))
            seen |= view.anchors.area > 0
            extra = True
    return LabelViews(
        images=tuple(v.png for v in rendered),
        views=tuple(names),
        directions=tuple((float(d[0]), float(d[1]), float(d[2])) for d in directions),
        size=int(size),
        labels=tuple(labels),
        placements=tuple(_view_records(v, regions, labels) for v in rendered),
        invisible_labels=tuple(lab for lab, r in order if not seen[r]),
        extra=extra,
    )


# --------------------------------------------------------------------------- mesh
def _up_rotation(up: str) -> np.ndarray:
    """Rotation taking the mesh's ``up`` axis to +z (rows: new x, y, z)."""
    axis = "xyz".index(up[1])
    z = np.zeros(3)
    z[axis] = 1.0 if up[0] == "+" else -1.0
    if axis == 2:
        return np.diag([1.0, z[2], z[2]])
    x = np.zeros(3)
    x[1 if axis == 0 else 0] = 1.0  # y-up files keep their x (glTF, OBJ convention)
    y = np.cross(z, x)
    return np.stack([x, y, z])


def _check_supersample(supersample: int) -> int:
    if int(supersample) != supersample or not 1 <= supersample <= 4:
        raise RenderError(f"supersample must be 1, 2, 3 or 4, got {supersample!r}")
    return int(supersample)


def render_mesh(
    mesh: Mesh,
    *,
    size: int = 1024,
    view: ViewSpec = DEFAULT_VIEW,
    color: Sequence[float] = MESH_RGB,
    supersample: int = 2,
    margin: float = 0.04,
) -> bytes:
    """A shaded axonometric picture of a mesh, white background, soft outlines.

    The mesh is turned so that its ``up`` axis points up on screen; it is
    drawn two-sided (open and inconsistently wound meshes shade correctly),
    lit from over the viewer's shoulder, with outlines along the silhouette,
    at creases sharper than 40 degrees and where one surface passes in front
    of another.

    Args:
        mesh: the mesh (any units; the picture is scaled to fit).
        size: width and height, pixels.
        view: a view name (`t2a.render.camera.VIEWS`) or a direction towards
            the viewer in the z-up frame; isometric (front-right-above) by default.
        color: RGB 0-255 of the surface.
        supersample: render at this many times the size and average down
            (antialiasing), 1 to 4.
        margin: blank border on each side, as a fraction of ``size``.

    Returns:
        PNG bytes.

    Raises:
        RenderError: an empty mesh or bad options.
    """
    ss = _check_supersample(supersample)
    if len(mesh.faces) == 0:
        raise RenderError("the mesh has no faces to draw; load or generate a non-empty mesh")
    verts = mesh.vertices @ _up_rotation(mesh.up).T
    tris = verts[mesh.faces]
    normals = np.cross(tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0])
    length = np.linalg.norm(normals, axis=1)
    keep = length > 0
    if not keep.any():
        raise RenderError("every triangle of the mesh is degenerate (zero area); nothing to draw")
    tris, normals = tris[keep], normals[keep] / length[keep, None]
    camera = fit_camera(view, tris.reshape(-1, 3), size, margin=margin).scaled(ss)
    normals = np.where((normals @ camera.direction < 0)[:, None], -normals, normals)
    xy, depth = camera.project(tris)
    buffers = rasterize(xy, depth, camera.width, camera.height)
    ids = buffers.ids
    colors = np.asarray(color, dtype=float)[None, :] * shade(normals, camera)[:, None]

    # Outlines: silhouette, creases, and depth jumps between neighbouring pixels.
    cos_crease = np.cos(np.radians(40.0))
    jump = 3.0 / camera.scale * ss
    flat_ids = ids.reshape(-1)
    edge = np.zeros(ids.size, dtype=bool)
    silhouette = np.zeros(ids.size, dtype=bool)
    w = ids.shape[1]
    for a, b in (
        (ids[:, 1:], ids[:, :-1]),
        (ids[1:, :], ids[:-1, :]),
    ):
        rows, cols = np.nonzero(a != b)
        # Flat index of the pixel on the lower / left side of each change.
        pix = rows * w + cols
        other = pix + (1 if a.shape[1] != w else w)
        ia, ib = flat_ids[pix], flat_ids[other]
        bg = (ia < 0) | (ib < 0)
        silhouette[pix[bg]] = True
        pix, other, ia, ib = pix[~bg], other[~bg], ia[~bg], ib[~bg]
        crease = (normals[ia] * normals[ib]).sum(axis=1) < cos_crease
        gap = np.abs(buffers.depth_at(pix) - buffers.depth_at(other)) > jump
        edge[pix[crease | gap]] = True
    lines = [
        (thicken(edge.reshape(ids.shape), ss), LINE_RGB, 0.55),
        (thicken(silhouette.reshape(ids.shape), ss), LINE_RGB, 0.85),
    ]
    return encode_png(to_image(downsample(composite8(ids, colors, lines), ss)))


# --------------------------------------------------------------------------- boxes
def render_boxes(
    boxes_min: np.ndarray,
    boxes_max: np.ndarray,
    colors: np.ndarray,
    *,
    size: int = 1024,
    view: ViewSpec = DEFAULT_VIEW,
    supersample: int = 1,
    margin: float = 0.04,
    outline: bool = True,
) -> bytes:
    """A shaded axonometric picture of axis-aligned boxes (cubes, thin panels).

    Args:
        boxes_min: (n, 3) minimum corners, metres, build frame (z up).
        boxes_max: (n, 3) maximum corners; each at least the minimum.
        colors: (n, 3) RGB or (n, 4) RGBA, 0-255. Alpha 0 hides a box; other
            alphas blend its colour with white (boxes stay opaque).
        size: width and height, pixels.
        view: a view name or a direction towards the viewer.
        supersample: render at this many times the size and average down, 1 to 4
            (1 by default: fast for tens of thousands of boxes; 2 for smoother edges).
        margin: blank border on each side, as a fraction of ``size``.
        outline: draw a dark line around every visible box face.

    Returns:
        PNG bytes.

    Raises:
        RenderError: mismatched or non-finite arrays, a minimum above its
            maximum, or nothing visible to draw.
    """
    ss = _check_supersample(supersample)
    lo = np.asarray(boxes_min, dtype=float)
    hi = np.asarray(boxes_max, dtype=float)
    rgba = np.asarray(colors)
    if lo.ndim != 2 or lo.shape[1] != 3 or hi.shape != lo.shape:
        raise RenderError(
            f"boxes_min and boxes_max must both be (n, 3); got {lo.shape} and {hi.shape}"
        )
    if rgba.ndim != 2 or rgba.shape[0] != len(lo) or rgba.shape[1] not in (3, 4):
        raise RenderError(
            f"colors must be (n, 3) or (n, 4) for n={len(lo)} boxes, got {rgba.shape}"
        )
    if not (np.isfinite(lo).all() and np.isfinite(hi).all()):
        raise RenderError("box corners must be finite (found NaN or infinity)")
    if (hi < lo).any():
        bad = int(np.flatnonzero((hi < lo).any(axis=1))[0])
        raise RenderError(
            f"box {bad} has a minimum corner above its maximum: {lo[bad]} > {hi[bad]}"
        )
    rgb = rgba[:, :3].astype(float)
    if rgba.shape[1] == 4:
        alpha = rgba[:, 3].astype(float) / 255.0
        rgb = rgb * alpha[:, None] + 255.0 * (1.0 - alpha[:, None])
        shown = alpha > 0
        lo, hi, rgb = lo[shown], hi[shown], rgb[shown]
    if len(lo) == 0:
        raise RenderError("no boxes to draw (none given, or all fully transparent)")
    corners, direction = box_quads(lo, hi)
    camera = fit_camera(view, corners.reshape(-1, 3), size, margin=margin).scaled(ss)
    facing = NORMALS[direction] @ camera.direction > _FACING
    front = np.flatnonzero(facing & ~shared_faces(lo, hi))
    xy, depth = camera.project(corners[front])
    ids = rasterize(xy, depth, camera.width, camera.height).ids
    face_rgb = rgb[front // 6] * shade(NORMALS[direction[front]], camera)[:, None]
    lines = []
    if outline:
        lines.append((thicken(boundaries(ids), ss), LINE_RGB, 0.7))
    return encode_png(to_image(downsample(composite8(ids, face_rgb, lines), ss)))
