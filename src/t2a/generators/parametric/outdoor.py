"""Fences, footbridges, signs and wells: garden things built of posts, boards and blocks.

Parts: post, rail, board (fences; a railing has no boards); deck, pier, arch,
post, rail (bridges); base, post, board (signs); bottom, wall, post, roof,
roller, rope, bucket (wells). Metres in the object frame: z up, x along the
fence, the bridge's span and the sign's board, y the depth with the front at
-y, centred on the z axis. Every part touches or overlaps its neighbours, so
each object is one body.
"""

from __future__ import annotations

import itertools

import numpy as np

from t2a.errors import PromptError
from t2a.generators.parametric.parts import PartsBuilder
from t2a.generators.parametric.sizing import Dims, count, resolve, uniform
from t2a.generators.prompt import ObjectRequest

__all__ = ["bridge", "fence", "sign", "well"]

POST_SPACING = 0.9  # m between fence posts when the prompt gives no number


def _fence_posts(request: ObjectRequest) -> int | None:
    """The number of posts asked for: "6 posts", or "4 sections" (5 posts)."""
    if "posts" in request.counts:
        return count(request, "posts", 2, 2, 40)
    if "sections" in request.counts:
        return count(request, "sections", 1, 1, 39) + 1
    return None


def fence(request: ObjectRequest, rng: np.random.Generator, b: PartsBuilder) -> Dims:
    """A straight fence along x: square posts, rails between them, pointed boards in front.

    A picket fence (the default) has two rails and a row of pointed boards on
    the front (-y) of them; a railing or post-and-rail fence has two or three
    rails and no boards. Posts are the prompt's ("6 posts", "4 sections"),
    else one about every 0.9 m; they stand at both ends.
    """
    posts = _fence_posts(request)
    spacing = uniform(rng, 0.8, 1.0)
    length = (spacing * (posts - 1),) * 2 if posts else (1.8, 2.2)
    dims = resolve(request, rng, length, (0.08, 0.1), (0.9, 1.1))
    w, d, h = dims.width, dims.depth, dims.height
    if posts is None:
        posts = max(2, round(w / POST_SPACING) + 1)
    rail_only = request.variant == "rail"
    board_t = 0.0 if rail_only else min(0.025, d * 0.3)
    post = min(d - board_t, w / (posts - 1) * 0.5)
    if post < 0.02:
        raise PromptError(
            f"{request.text!r}: a fence {w:.2f} m long has no room for {posts} posts; "
            f"ask for fewer posts or a longer fence"
        )
    y_post = (-d / 2 + board_t, d / 2)  # behind the boards, flush with the back
    for x in np.linspace(-w / 2 + post / 2, w / 2 - post / 2, posts):
        b.box("post", (x - post / 2, y_post[0], 0.0), (x + post / 2, y_post[1], h))
    rail_h, rail_t = min(0.08, h * 0.09), min(0.035, d * 0.4)
    if rail_only:  # rails through the posts' middle, the top one along their tops
        levels = [0.3, 0.6, 1.0] if h > 0.6 else [0.4, 1.0]
        y_rail = (-rail_t / 2, rail_t / 2)
    else:  # rails on the posts' front, the boards on the rails' front
        levels = [0.3, 0.75]
        y_rail = (-d / 2 + board_t * 0.5, -d / 2 + board_t + rail_t)
    for k in levels:
        z = min(h * k - rail_h / 2, h - rail_h)
        b.box("rail", (-w / 2, y_rail[0], z), (w / 2, y_rail[1], z + rail_h))
    if rail_only:
        return dims
    board_w, gap = uniform(rng, 0.07, 0.09), uniform(rng, 0.03, 0.05)
    boards = max(2, int((w + gap) // (board_w + gap)))
    board_w = min(board_w, w / boards)
    z0, top = h * 0.05, h * 0.96
    shoulder = top - board_w * 0.6
    for x0 in np.linspace(-w / 2, w / 2 - board_w, boards):
        x1 = x0 + board_w
        tip = [(x0, z0), (x1, z0), (x1, shoulder), ((x0 + x1) / 2, top), (x0, shoulder)]
        b.prism("board", tip, -d / 2, -d / 2 + board_t, axis="y")
    return dims


def bridge(request: ObjectRequest, rng: np.random.Generator, b: PartsBuilder) -> Dims:
    """A footbridge spanning x: a deck on piers with a railing of posts along both sides.

    A bridge has one span (two end piers) unless the prompt says ("3 spans");
    an arch bridge (stone, humpback, a viaduct) fills each span's top with
    blocks over a half-elliptic opening, so that a cube grid shows the arch.
    """
    spans = count(request, "spans", 1, 1, 12)
    arch = request.variant == "arch"
    dims = resolve(request, rng, (1.9, 2.4), (0.7, 0.9), (1.0, 1.2), primary="width", across=True)
    w, d, h = dims.width, dims.depth, dims.height
    deck_z = h * (uniform(rng, 0.5, 0.55) if arch else uniform(rng, 0.38, 0.45))  # its top
    deck_t = min(0.06, deck_z * 0.2)
    under = deck_z - deck_t
    pier = min(w / spans * 0.1, 0.4)
    b.box("deck", (-w / 2, -d / 2, under), (w / 2, d / 2, deck_z))
    xs = np.linspace(-w / 2 + pier / 2, w / 2 - pier / 2, spans + 1)
    for x in xs:
        b.box("pier", (x - pier / 2, -d / 2, 0.0), (x + pier / 2, d / 2, under))
    if arch:
        crown = max(deck_t, under * 0.15)  # the ring's thickness over the opening's top
        for x_a, x_b in itertools.pairwise(xs):
            a, c = x_a + pier / 2, x_b - pier / 2
            half, mid = (c - a) / 2, (c + a) / 2
            rise = min(half * 1.2, (under - crown) * 0.9)
            spring = under - crown - rise
            edges = np.linspace(a, c, 11)
            for e0, e1 in itertools.pairwise(edges):
                near = min(abs(e0 - mid), abs(e1 - mid)) / half  # the slice's highest point
                bottom = spring + rise * np.sqrt(max(1.0 - near**2, 0.0))
                if under - bottom > 1e-6:
                    b.box("arch", (e0, -d / 2, max(bottom, 0.0)), (e1, d / 2, under))
    rail = min(0.05, d * 0.08)
    n_posts = max(2, round(w / 0.5) + 1)
    for y in (-d / 2, d / 2 - rail):
        for x in np.linspace(-w / 2 + rail / 2, w / 2 - rail / 2, n_posts):
            b.box("post", (x - rail / 2, y, under + deck_t / 2), (x + rail / 2, y + rail, h))
        for z in (h - rail, (deck_z + h) / 2 - rail / 2):
            b.box("rail", (-w / 2, y, z), (w / 2, y + rail, z + rail))
    return dims


def sign(request: ObjectRequest, rng: np.random.Generator, b: PartsBuilder) -> Dims:
    """A sign: a board on one post (a signpost, a road sign) or between two or more posts.

    Posts are the prompt's ("a sign with 2 posts"), else the name's (one for a
    signpost or a road sign, two for a sign board); each stands on a foot
    block ("base") as deep as the sign.
    """
    posts = count(request, "posts", 2, 1, 6)
    width = (0.45, 0.6) if posts == 1 else (0.7, 0.9)
    dims = resolve(request, rng, width, (0.3, 0.4), (1.4, 1.8))
    w, d, h = dims.width, dims.depth, dims.height
    post = min(uniform(rng, 0.05, 0.07), w / (2 * posts), d * 0.5)
    board_h = min(h * 0.45, max(w * 0.6, h * 0.25))
    board_t = min(0.03, d * 0.15)
    base_t = min(0.05, h * 0.05)
    xs = [0.0] if posts == 1 else np.linspace(-w / 2 + post / 2, w / 2 - post / 2, posts)
    foot = min(d, w) if posts == 1 else min(post * 3, w / posts)
    for x in xs:
        x_foot = float(np.clip(x, -w / 2 + foot / 2, w / 2 - foot / 2))
        b.box("base", (x_foot - foot / 2, -d / 2, 0.0), (x_foot + foot / 2, d / 2, base_t))
        b.box("post", (x - post / 2, -post / 2, base_t * 0.5), (x + post / 2, post / 2, h))
    y0 = -post / 2 - board_t * 0.5  # on the posts' front (-y), sunk into them a little
    b.box("board", (-w / 2, y0, h - board_h), (w / 2, y0 + board_t, h))
    return dims


def well(request: ObjectRequest, rng: np.random.Generator, b: PartsBuilder) -> Dims:
    """A wishing well: a round wall on a bottom disc, two posts carrying a gable roof,
    and a roller across them with a rope and a bucket hanging over the opening."""
    dims = resolve(request, rng, (0.9, 1.1), (0.9, 1.1), (1.6, 1.9), round_=True)
    r, h = dims.width / 2, dims.height
    wall_t = max(0.05, r * 0.18)
    wall_h = min(uniform(rng, 0.5, 0.6), h * 0.4)
    eave = h * uniform(rng, 0.72, 0.78)
    b.cylinder("bottom", r - wall_t / 2, 0.0, min(0.05, wall_h * 0.2))
    b.tube("wall", r, r, 0.0, wall_h, wall_t)
    post = min(0.08, wall_t)
    for x in (-r + wall_t / 2, r - wall_t / 2):
        b.box(
            "post", (x - post / 2, -post / 2, wall_h * 0.8), (x + post / 2, post / 2, eave + 0.01)
        )
    b.prism("roof", [(-r, eave), (r, eave), (0.0, h)], -r, r, axis="x")
    roller_z, roller_r = wall_h + (eave - wall_h) * 0.45, min(0.03, r * 0.06)
    x_in = r - wall_t / 2
    b.rod("roller", (-x_in, 0.0, roller_z), (x_in, 0.0, roller_z), roller_r)
    bucket_r, bucket_h = r * 0.18, r * 0.3
    bucket_z = wall_h + (roller_z - wall_h) * 0.15
    b.rod("rope", (0.0, 0.0, bucket_z + bucket_h * 0.9), (0.0, 0.0, roller_z), roller_r * 0.3)
    b.frustum("bucket", bucket_r * 0.8, bucket_r, bucket_z, bucket_z + bucket_h)
    return dims
