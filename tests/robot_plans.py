"""Hand-built assembly plans for the robot and executor tests."""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

from t2a.models import AssemblyPlan, Cell, Component, ComponentLibrary


def block_plan(
    nx: int = 3,
    ny: int = 3,
    nz: int = 2,
    edge: float = 0.1,
    *,
    top_panels: bool = True,
    side_panel: bool = False,
    cell: Cell | None = None,
    at: tuple[float, float] = (0.0, 0.0),
) -> AssemblyPlan:
    """A block of cubes (bottom to top, row by row) with panels on its top face.

    ``side_panel`` adds a panel on the +y face of the lowest layer (the side away
    from the default robot base).
    """
    lib = ComponentLibrary(cube_edge=edge, panel_size=(edge, edge))
    comps = []
    for k in range(nz):
        for j in range(ny):
            for i in range(nx):
                c = [at[0] + (i - (nx - 1) / 2) * edge, at[1] + (j - (ny - 1) / 2) * edge]
                comps.append(
                    Component(
                        kind="structural",
                        t=0,
                        s=0,
                        pose=[*c, (k + 0.5) * edge, 0, 0, 0],
                        approach=[0, 0, -1],
                        voxel=(i, j, k),
                    )
                )
    t = lib.panel_thickness
    if side_panel:
        rot = np.column_stack([np.cross([0, 0, 1], [0, 1, 0]), [0, 0, 1], [0, 1, 0]])
        rv = Rotation.from_matrix(rot).as_rotvec()
        y = at[1] + (ny / 2) * edge + t / 2
        x = at[0] + (nx // 2 - (nx - 1) / 2) * edge
        comps.append(
            Component(
                kind="panel",
                t=1,
                s=1,
                pose=[x, y, (nz - 0.5) * edge, *rv],
                approach=[0, -1, 0],
                voxel=(nx // 2, ny - 1, nz - 1),
                face="+y",
            )
        )
    if top_panels:
        for i in range(nx):
            x = at[0] + (i - (nx - 1) / 2) * edge
            y = at[1] + (ny // 2 - (ny - 1) / 2) * edge
            comps.append(
                Component(
                    kind="panel",
                    t=1,
                    s=1,
                    pose=[x, y, nz * edge + t / 2, 0, 0, 0],
                    approach=[0, 0, -1],
                    voxel=(i, ny // 2, nz - 1),
                    face="+z",
                )
            )
    return AssemblyPlan(components=tuple(comps), library=lib, cell=cell or Cell())
