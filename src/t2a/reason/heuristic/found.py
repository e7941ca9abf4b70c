"""What a finder returns: `Located` regions with their reason, and `tiers` of them.

Shared by the finders of `t2a.reason.heuristic.locate` and
`t2a.reason.heuristic.seating` and by `t2a.reason.heuristic.revise`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from t2a.reason.heuristic.descriptors import Descriptors

__all__ = ["Located", "found", "tiers"]


@dataclass(frozen=True)
class Located:
    """Regions found for one part.

    Attributes:
        regions: indices into ``faces.regions`` (labeled regions only), ascending.
        reason: why these regions, in a sentence; or why none was found.
        unreachable: regions of the part that have no label (`t2a.label_faces` found
            them out of the robot's reach), so no panel can go there; ascending.
    """

    regions: tuple[int, ...]
    reason: str
    unreachable: tuple[int, ...] = ()

    def __bool__(self) -> bool:
        return bool(self.regions)


def _labels_text(d: Descriptors, idx: np.ndarray) -> str:
    labels = ", ".join(str(int(d.label[i])) for i in sorted(idx, key=lambda i: d.label[i]))
    return f"label{'s' if len(idx) > 1 else ''} {labels}"


def found(d: Descriptors, idx: np.ndarray | list[int], why: str) -> Located:
    """`Located` for regions ``idx`` (any order, repeats allowed), its reason
    starting with their labels; with no region, ``why`` alone."""
    idx = np.asarray(sorted(set(int(i) for i in idx)), dtype=int)
    if len(idx) == 0:
        return Located((), why)
    return Located(tuple(int(i) for i in idx), f"{_labels_text(d, idx)}: {why}")


def tiers(d: Descriptors, regions: tuple[int, ...]) -> list[tuple[int, ...]]:
    """Group regions into height levels (one cube apart or more), lowest first."""
    order = sorted(regions, key=lambda i: d.z_mid[i])
    groups: list[list[int]] = []
    for i in order:
        if groups and d.z_mid[i] - d.z_mid[groups[-1][0]] < 0.75 * d.pitch:
            groups[-1].append(i)
        else:
            groups.append([i])
    return [tuple(g) for g in groups]
