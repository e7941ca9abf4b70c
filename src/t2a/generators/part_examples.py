"""Example part programs: a chair, a dog house and a mug, as JSON-ready data.

Each is a `t2a.generators.part_program.PartProgram` in its JSON form (metres,
z up, x width, y depth with the front at -y, standing on z = 0). Write one to
a file with ``json.dump(EXAMPLES["chair"], f, indent=2)``, edit it, and build it
with ``--generator file-parts --generator-option program=FILE``.
"""

from __future__ import annotations

from typing import Any

__all__ = ["EXAMPLES"]

CHAIR: dict[str, Any] = {
    "object": "chair",
    "parts": [
        {"name": "seat", "shape": {"kind": "box", "size": [0.45, 0.45, 0.04]}, "at": [0, 0, 0.45]},
        {
            "name": "leg",
            "shape": {"kind": "box", "size": [0.04, 0.04, 0.43]},
            "at": [0, 0, 0.215],
            "repeat": {"grid": [2, 2], "spacing": [0.41, 0.41]},
        },
        {
            "name": "backrest",
            "shape": {"kind": "box", "size": [0.45, 0.04, 0.45]},
            "at": [0, 0.205, 0.695],
        },
    ],
}

DOG_HOUSE: dict[str, Any] = {
    "object": "dog house",
    "parts": [
        {"name": "walls", "shape": {"kind": "box", "size": [0.8, 1.0, 0.6]}, "at": [0, 0, 0.3]},
        {
            "name": "roof",
            "shape": {"kind": "prism", "size": [0.9, 1.1, 0.35]},
            "at": [0, 0, 0.775],
        },
        {"name": "door", "shape": {"kind": "box", "size": [0.3, 0.02, 0.4]}, "at": [0, -0.5, 0.2]},
    ],
}

MUG: dict[str, Any] = {
    "object": "mug",
    "parts": [
        {
            "name": "wall",
            "shape": {"kind": "cylinder", "radius": 0.046, "height": 0.1, "inner_radius": 0.04},
            "at": [0, 0, 0.05],
        },
        {
            "name": "bottom",
            "shape": {"kind": "cylinder", "radius": 0.041, "height": 0.006},
            "at": [0, 0, 0.003],
        },
        {
            "name": "handle",
            "shape": {
                "kind": "torus",
                "radius": 0.03,
                "tube_radius": 0.006,
                "start": -90,
                "angle": 180,
            },
            "at": [0.046, 0, 0.05],
            "rotate": [90, 0, 0],
        },
    ],
}

#: Example programs by name.
EXAMPLES: dict[str, dict[str, Any]] = {"chair": CHAIR, "dog house": DOG_HOUSE, "mug": MUG}
