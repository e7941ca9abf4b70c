"""The issue-15 objects at the defaults, robot check included: feasible and functional.

A square 1 m table, a 1 m tall bin, a bookcase with a middle divider and a sofa,
made here as polygon soups at real sizes, go through `t2a.Design.from_mesh` with
no scale option: the build size is chosen to fit the cell, the robot check runs,
and the geometric judge (`t2a.evaluation.judge`, no part names) finds the
function the object is for.
"""

from __future__ import annotations

import warnings

import pytest
import trimesh

import t2a
from real_shapes import bookcase, box, sofa, soup
from t2a.evaluation.judge import judge_design

pytestmark = pytest.mark.slow


def square_table():
    """1 m x 1 m, 0.75 m tall: a 5 cm top on four 6 cm legs."""
    w, h, t = 1.0, 0.75, 0.05
    legs = [
        box(x - 0.03, x + 0.03, y - 0.03, y + 0.03, 0, h - t)
        for x in (-w / 2 + 0.05, w / 2 - 0.05)
        for y in (-w / 2 + 0.05, w / 2 - 0.05)
    ]
    return soup([box(-w / 2, w / 2, -w / 2, w / 2, h - t, h), *legs])


def tall_bin():
    """An open 0.8 x 0.8 x 1.0 m bin with 5 cm walls and floor."""
    outer = box(-0.4, 0.4, -0.4, 0.4, 0, 1.0)
    inner = box(-0.35, 0.35, -0.35, 0.35, 0.05, 1.1)
    return outer.difference(inner)


@pytest.mark.parametrize(
    ("make", "prompt", "category"),
    [
        (square_table, "a square table", "table"),
        (tall_bin, "a trash can", "bin"),
        (bookcase, "a bookcase", "bookcase"),
        (sofa, "a sofa", "sofa"),
    ],
    ids=["square table", "tall bin", "bookcase with divider", "sofa"],
)
def test_the_object_is_feasible_and_functional_at_the_defaults(tmp_path, make, prompt, category):
    mesh: trimesh.Trimesh = make()
    path = tmp_path / f"{category}.stl"
    mesh.export(path)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        design = t2a.Design.from_mesh(path, prompt)
    assert design.scale is not None and design.scale.cubes <= 10
    assert design.feasible, design.feasibility.summary()
    verdict = judge_design(design, category)
    assert verdict.functional, verdict
