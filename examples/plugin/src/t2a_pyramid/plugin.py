"""The plugin module named by the `t2a` entry point."""

from __future__ import annotations

import re
from typing import Any

import numpy as np

import t2a
from t2a.plugins import Generator

# The eight corners and twelve triangles of a unit box centred on the origin.
_CORNERS = np.array(
    [[x, y, z] for x in (-0.5, 0.5) for y in (-0.5, 0.5) for z in (-0.5, 0.5)], dtype=float
)
_TRIANGLES = np.array(
    [
        [0, 1, 3],
        [0, 3, 2],
        [4, 6, 7],
        [4, 7, 5],  # -x, +x
        [0, 4, 5],
        [0, 5, 1],
        [2, 3, 7],
        [2, 7, 6],  # -y, +y
        [0, 2, 6],
        [0, 6, 4],
        [1, 5, 7],
        [1, 7, 3],  # -z, +z
    ]
)


class PyramidGenerator(Generator):
    """A stepped pyramid: square slabs shrinking upward, one part name per step."""

    name = "pyramid"
    description = "stepped pyramid; 'a pyramid with 4 steps' (example plugin)"

    class Options(Generator.Options):
        step_height: float = 0.1
        base_width: float = 0.8

    def generate(self, prompt: str, *, seed: int = 0, **options: Any) -> t2a.Mesh:
        if not prompt.strip():
            raise t2a.PromptError("the prompt is empty; try 'a pyramid with 4 steps'")
        opts = self.parse_options(options)
        match = re.search(r"(\d+)\s*(?:steps|tiers|levels)", prompt)
        steps = int(match.group(1)) if match else 3
        vertices, faces, face_part = [], [], []
        for i in range(steps):
            width = opts.base_width * (steps - i) / steps
            size = np.array([width, width, opts.step_height])
            centre = np.array([0.0, 0.0, (i + 0.5) * opts.step_height])
            faces.append(_TRIANGLES + 8 * i)
            vertices.append(_CORNERS * size + centre)
            face_part.append(np.full(len(_TRIANGLES), i))
        return t2a.Mesh(
            vertices=np.concatenate(vertices),
            faces=np.concatenate(faces),
            part_names=tuple(f"step{i + 1}" for i in range(steps)),
            face_part=np.concatenate(face_part),
            source="pyramid",
        )


@t2a.hookimpl
def register_generators(register):
    register(PyramidGenerator())
