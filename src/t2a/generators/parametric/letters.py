"""Block letters and digits: a square 5 x 7 font, standing upright like a sign.

Each glyph is drawn on a grid of 5 columns by 7 rows in which every filled
cell shares a side with another (no corner-only joins), so the letter is one
body that a cube grid can follow. The letter faces the front (-y): x is its
width, z its height, y its thickness. Parts: stem (vertical strokes) and bar
(horizontal strokes), boxes merged from the grid's runs of filled cells.
"""

from __future__ import annotations

import numpy as np

from t2a.generators.parametric.parts import PartsBuilder
from t2a.generators.parametric.sizing import Dims, resolve, uniform
from t2a.generators.prompt import ObjectRequest

__all__ = ["GLYPHS", "letter"]

COLUMNS, ROWS = 5, 7

# Rows top to bottom, "#" filled.
_FONT = """
A #####/#...#/#...#/#####/#...#/#...#/#...#
B ####./#...#/#...#/#####/#...#/#...#/#####
C #####/#..../#..../#..../#..../#..../#####
D ####./#..##/#...#/#...#/#...#/#..##/####.
E #####/#..../#..../####./#..../#..../#####
F #####/#..../#..../####./#..../#..../#....
G #####/#..../#..../#.###/#...#/#...#/#####
H #...#/#...#/#...#/#####/#...#/#...#/#...#
I #####/..#../..#../..#../..#../..#../#####
J #####/...#./...#./...#./...#./#..#./####.
K #...#/#..##/#.##./###../#.##./#..##/#...#
L #..../#..../#..../#..../#..../#..../#####
M #...#/##.##/#####/#.#.#/#...#/#...#/#...#
N #...#/##..#/###.#/#.###/#..##/#...#/#...#
O #####/#...#/#...#/#...#/#...#/#...#/#####
P #####/#...#/#...#/#####/#..../#..../#....
Q #####/#...#/#...#/#...#/#.###/#..##/#####
R #####/#...#/#...#/#####/#.##./#..##/#...#
S #####/#..../#..../#####/....#/....#/#####
T #####/..#../..#../..#../..#../..#../..#..
U #...#/#...#/#...#/#...#/#...#/#...#/#####
V #...#/#...#/#...#/##.##/.#.#./.###./..#..
W #...#/#...#/#.#.#/#.#.#/#.#.#/#.#.#/#####
X #...#/##.##/.###./..#../.###./##.##/#...#
Y #...#/##.##/.###./..#../..#../..#../..#..
Z #####/...##/..##./.##../##.../#..../#####
0 #####/#...#/#..##/#.###/##..#/#...#/#####
1 ..#../.##../..#../..#../..#../..#../#####
2 #####/....#/....#/#####/#..../#..../#####
3 #####/....#/....#/.####/....#/....#/#####
4 #...#/#...#/#...#/#####/....#/....#/....#
5 #####/#..../#..../#####/....#/....#/#####
6 #####/#..../#..../#####/#...#/#...#/#####
7 #####/....#/...##/..##./..#../..#../..#..
8 #####/#...#/#...#/#####/#...#/#...#/#####
9 #####/#...#/#...#/#####/....#/....#/#####
"""

#: Glyph ("A".."Z", "0".."9") -> filled cells, a (7, 5) bool array, row 0 at the top.
GLYPHS: dict[str, np.ndarray] = {
    line[0]: np.array([[c == "#" for c in row] for row in line[2:].split("/")])
    for line in _FONT.strip().splitlines()
}


def _strokes(cells: np.ndarray) -> list[tuple[int, int, int, int]]:
    """Boxes (col0, col1, row0, row1), end-exclusive, covering the filled cells.

    Each row's runs of filled cells are merged with the same run in the rows below.
    """
    runs: list[tuple[int, int, int, int]] = []
    open_runs: dict[tuple[int, int], int] = {}  # (col0, col1) -> first row
    for r in range(ROWS + 1):
        row_runs: set[tuple[int, int]] = set()
        if r < ROWS:
            c = 0
            while c < COLUMNS:
                if cells[r, c]:
                    start = c
                    while c < COLUMNS and cells[r, c]:
                        c += 1
                    row_runs.add((start, c))
                else:
                    c += 1
        for run in list(open_runs):
            if run not in row_runs:
                runs.append((run[0], run[1], open_runs.pop(run), r))
        for run in row_runs:
            open_runs.setdefault(run, r)
    return runs


def letter(request: ObjectRequest, rng: np.random.Generator, b: PartsBuilder) -> Dims:
    """A block letter or digit (the request's variant; "A" when none is named).

    About 0.7 m tall, 5/7 of that wide and 0.15-0.2 m thick, so that it stands
    and a 0.1 m cube grid keeps its strokes apart.
    """
    glyph = request.variant if request.variant in GLYPHS else "A"
    height = uniform(rng, 0.6, 0.8)
    width = height * COLUMNS / ROWS
    dims = resolve(request, rng, (width, width), (0.15, 0.2), (height, height), primary="height")
    w, d, h = dims.width, dims.depth, dims.height
    px, pz = w / COLUMNS, h / ROWS
    for c0, c1, r0, r1 in _strokes(GLYPHS[glyph]):
        part = "stem" if (r1 - r0) * pz > (c1 - c0) * px else "bar"
        lo = (-w / 2 + c0 * px, -d / 2, h - r1 * pz)
        hi = (-w / 2 + c1 * px, d / 2, h - r0 * pz)
        b.box(part, lo, hi)
    return dims
