"""Embedding t2a in another program: design an object, revise it, hand the plan on.

Run it as ``python examples/embed.py "make me a stool" out/stool``. It needs no
network and no model: the parametric generator and the heuristic assigner run
offline. Another fabrication tool would take ``plan.coordinates`` (the paper's
C) and ``plan.types`` (T) from here, or read the run folder's ``plan.json``.
"""

from __future__ import annotations

import sys
from pathlib import Path

import t2a


def main(prompt: str, folder: Path) -> int:
    try:
        design = t2a.Design.from_prompt(prompt, check_robot=False)
    except t2a.T2AError as exc:  # every deliberate t2a failure is a T2AError
        print(f"could not design {prompt!r}: {exc}", file=sys.stderr)
        return 2
    print(design)
    print("panels on", design.assignment.parts, "labels", design.assignment.labels)

    plan = design.plan
    assert plan is not None
    print(f"{len(plan.components)} components; first three poses (x, y, z, rx, ry, rz):")
    for pose, kind in zip(plan.coordinates[:3], plan.types[:3]):
        print(f"  type {kind}: {pose.round(3).tolist()}")

    design.save(folder)
    print(f"run folder written to {folder}")
    return 0


if __name__ == "__main__":
    args = sys.argv[1:]
    sys.exit(
        main(
            args[0] if args else "make me a stool", Path(args[1] if len(args) > 1 else "runs/embed")
        )
    )
