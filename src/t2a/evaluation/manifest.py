"""Benchmark manifests: which objects to run and what counts as a functional assignment.

A manifest is a JSON file::

    {"objects": [
      {"name": "chair", "prompt": "Make me a chair",
       "acceptable": [["seat", "backrest"], ["seat"]], "forbidden": ["leg"]},
      {"name": "real coffee table", "prompt": "a coffee table",
       "mesh": "oval_coffee_table.obj",
       "parts": {"top": {"direction": "+z", "min_height": 0.5}},
       "acceptable": [["top"]], "forbidden": ["other"]}
    ]}

Each labeled region an assignment covers is named by a part: by the mesh's
part names when it has them (the region's dominant part), otherwise by the
first geometric predicate in ``parts`` it meets (``direction``: one of
``+z -z +x -x +y -y``, ``vertical`` or ``any``; ``min_height`` /
``max_height``: the region centroid's height as a fraction of the object's
height), or ``"other"``. The assignment *agrees* when the set of parts it
covers is one of ``acceptable`` and none is ``forbidden``. ``min_levels``
optionally asks a part to be covered at several distinct heights (a
bookcase's boards). ``mesh`` paths are relative to the manifest file;
``options`` are `t2a.DesignOptions` fields for that object alone (for example
``{"cubes": 16}`` for a tall bookcase whose tiers need more cubes).
"""

from __future__ import annotations

import json
from importlib import resources
from pathlib import Path
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from t2a.errors import T2AError
from t2a.models import FaceRegion, LabeledFaces

__all__ = ["BenchObject", "Manifest", "Predicate", "agreement", "covered_parts", "load_manifest"]

OTHER = "other"


class Predicate(BaseModel):
    """A geometric stand-in for a part name, for meshes that have none."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    direction: Literal["+z", "-z", "+x", "-x", "+y", "-y", "vertical", "any"] = "any"
    min_height: float = Field(default=0.0, ge=0, le=1)
    max_height: float = Field(default=1.0, ge=0, le=1)

    def matches(self, region: FaceRegion, top: float) -> bool:
        """True when ``region`` meets the predicate in an object ``top`` metres tall."""
        if self.direction == "vertical":
            ok = region.direction[1] in "xy"
        else:
            ok = self.direction in ("any", region.direction)
        h = float(region.centroid[2]) / top if top > 0 else 0.0
        return ok and self.min_height <= h <= self.max_height


class BenchObject(BaseModel):
    """One object of a manifest."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    name: str
    prompt: str
    mesh: str | None = None
    up: str | None = None
    acceptable: tuple[tuple[str, ...], ...]
    forbidden: tuple[str, ...] = ()
    parts: dict[str, Predicate] = Field(default_factory=dict)
    min_levels: dict[str, int] = Field(default_factory=dict)
    options: dict[str, Any] = Field(
        default_factory=dict, description="`t2a.DesignOptions` fields for this object"
    )


class Manifest(BaseModel):
    """A list of benchmark objects; ``root`` resolves relative mesh paths."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    objects: tuple[BenchObject, ...]
    root: Path | None = None

    def mesh_path(self, obj: BenchObject) -> Path | None:
        """The absolute mesh path of ``obj``, or None when it is generated."""
        if obj.mesh is None:
            return None
        path = Path(obj.mesh)
        return path if path.is_absolute() or self.root is None else self.root / path


def load_manifest(path: str | Path | None = None) -> Manifest:
    """Read a manifest file; None gives the built-in one (the paper's objects and more)."""
    if path is None:
        text = resources.files("t2a.evaluation").joinpath("objects.json").read_text("utf-8")
        root = None
    else:
        path = Path(path)
        try:
            text = path.read_text(encoding="utf-8")
        except OSError as exc:
            raise T2AError(f"cannot read the manifest {path}: {exc.strerror}") from None
        root = path.resolve().parent
    try:
        data = json.loads(text)
        return Manifest.model_validate({**data, "root": root})
    except (json.JSONDecodeError, ValidationError) as exc:
        raise T2AError(f"the manifest is not valid: {exc}") from None


def covered_parts(
    labels: tuple[int, ...], faces: LabeledFaces, obj: BenchObject
) -> dict[str, list[float]]:
    """Part name -> centroid heights (m) of the assigned regions named by it."""
    regions = {r.label: r for r in faces.regions if r.label is not None}
    top = max((float(r.centroid[2]) for r in faces.regions), default=0.0)
    top += faces.pitch / 2 if top else 0.0
    covered: dict[str, list[float]] = {}
    for label in labels:
        region = regions[label]
        if obj.parts:
            name = next((n for n, p in obj.parts.items() if p.matches(region, top)), OTHER)
        else:
            name = region.parts[0] if region.parts else OTHER
        covered.setdefault(name, []).append(float(region.centroid[2]))
    return covered


def agreement(labels: tuple[int, ...], faces: LabeledFaces, obj: BenchObject) -> bool:
    """True when the assignment covers an acceptable set of parts and no forbidden one."""
    covered = covered_parts(labels, faces, obj)
    names = set(covered)
    if names & set(obj.forbidden):
        return False
    if not any(names == set(ok) for ok in obj.acceptable):
        return False
    for part, levels in obj.min_levels.items():
        heights = covered.get(part, [])
        if len({round(h / faces.pitch) for h in heights}) < levels:
            return False
    return True
