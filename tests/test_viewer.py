"""The interactive 3D viewer (`t2a.view`): its data, its HTML, and what a person sees in
a real browser (headless Chromium driven by Playwright; skipped without either)."""

from __future__ import annotations

import base64
import io
import shutil
import time
import types

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

import t2a
from t2a.errors import PlanError
from t2a.models import Assignment, VoxelGrid
from t2a.view import viewer_data, viewer_html, viewer_page
from t2a.view.data import ROBOT_FAILS, ROBOT_OK, encode_array

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
# SwiftShader: WebGL on the CPU, as on a CI runner without a GPU
CHROMIUM_ARGS = ["--enable-unsafe-swiftshader", "--use-angle=swiftshader", "--no-sandbox"]


def _decode(arr):
    kinds = {"f4": "<f4", "i4": "<i4", "i2": "<i2", "u1": "u1"}
    flat = np.frombuffer(base64.b64decode(arr["b64"]), dtype=kinds[arr["dtype"]])
    return flat.reshape(arr["shape"])


@pytest.fixture(scope="module")
def chair():
    """The built-in chair, with the robot check (so the viewer has robot results)."""
    return t2a.Design.from_prompt("a chair", check_robot=True)


def shelf_plan(nx: int, ny: int, nz: int, tiers: int, panel_regions: int):
    """A large shelf straight from a voxel grid (2 cm cubes): sides, back and tiers two
    cubes thick, panels on its ``panel_regions`` largest reachable regions."""
    occ = np.zeros((nx, ny, nz), dtype=bool)
    occ[:2] = occ[-2:] = True
    occ[:, -2:] = True
    for z in np.linspace(0, nz - 2, tiers).astype(int):
        occ[:, :, z : z + 2] = True
    pitch = 0.02
    origin = np.array([-(nx - 1) * pitch / 2, -(ny - 1) * pitch / 2, pitch / 2])
    grid = VoxelGrid(occupancy=occ, origin=origin, pitch=pitch)
    faces = t2a.label_faces(grid)
    regions = sorted(
        (r for r in faces.regions if r.label and r.reachable), key=lambda r: -len(r.faces)
    )
    labels = tuple(sorted(r.label for r in regions[:panel_regions]))
    assignment = Assignment(prompt="a shelf", labels=labels, method="rule")
    plan = t2a.plan_assembly(grid, faces, assignment)
    return types.SimpleNamespace(prompt="a large shelf", plan=plan, grid=grid, faces=faces)


@pytest.fixture(scope="module")
def big_shelf():
    """10,072 components: a shelf of 7,168 cubes, panels on its five largest regions."""
    return shelf_plan(32, 14, 34, 5, 5)


# --- the data ----------------------------------------------------------------------------


@given(
    st.sampled_from(["f4", "i4", "i2", "u1"]).flatmap(
        lambda code: st.tuples(
            st.just(code),
            hnp.arrays(
                {"f4": np.float32, "i4": np.int32, "i2": np.int16, "u1": np.uint8}[code],
                hnp.array_shapes(min_dims=1, max_dims=3, max_side=6),
            ),
        )
    )
)
def test_arrays_reach_the_viewer_unchanged(case):
    code, values = case
    back = _decode(encode_array(values, code))
    assert back.shape == values.shape
    assert np.array_equal(back, values, equal_nan=True)


def test_components_faces_and_colours_match_the_plan_and_the_pictures(chair):
    from t2a.assembly.components import component_boxes
    from t2a.render.scene import face_scene
    from t2a.render.shading import label_color

    data = viewer_data(chair)
    comps = data["components"]
    mins, maxs, is_panel = component_boxes(chair.plan)
    assert comps["count"] == len(chair.plan.components) == 138
    assert np.allclose(_decode(comps["center"]), (mins + maxs) / 2, atol=1e-6)
    assert np.allclose(_decode(comps["size"]), maxs - mins, atol=1e-6)
    assert np.array_equal(_decode(comps["panel"]).astype(bool), is_panel)
    labels = _decode(comps["label"])
    assert set(labels[is_panel].tolist()) == set(chair.assignment.labels)
    scene = face_scene(chair.faces)
    colours = _decode(data["faces"]["colors"])
    assert np.array_equal(colours, np.rint(label_color(scene.labels)).astype(np.uint8))
    assert data["faces"]["center"]["shape"] == [len(scene.region), 3]
    # the chair stands on z = 0 and its faces lie on its cubes' surfaces
    centres = _decode(data["faces"]["center"])
    assert centres[:, 2].min() == pytest.approx(0.0, abs=1e-6)
    # every component of the checked chair is buildable; the parts come from the grid
    assert (_decode(data["robot"]["status"]) == ROBOT_OK).all()
    names = comps["part_names"]
    assert {names[p] for p in _decode(comps["part"]) if p >= 0} == {"seat", "leg", "backrest"}


def with_failures(chair, failing, reason="beyond the UR20's reach"):
    """The chair as if the robot check had failed ``failing`` (component indices)."""
    report = chair.feasibility
    comps = list(report.components)
    for i in failing:
        step = comps[i].steps[0].model_copy(update={"reachable": False, "reason": reason})
        comps[i] = comps[i].model_copy(update={"steps": (step, *comps[i].steps[1:])})
    failed = report.model_copy(update={"components": tuple(comps), "ok": False})
    return types.SimpleNamespace(
        prompt=chair.prompt, plan=chair.plan, grid=chair.grid, faces=chair.faces, feasibility=failed
    )


def test_a_failing_component_carries_its_reason(chair):
    robot = viewer_data(with_failures(chair, [5]))["robot"]
    status, reason = _decode(robot["status"]), _decode(robot["reason"])
    assert status[5] == ROBOT_FAILS and (status[np.arange(len(status)) != 5] == ROBOT_OK).all()
    assert robot["reasons"][reason[5]] == "beyond the UR20's reach"


def test_stability_utilization_is_the_most_used_connection_of_each_component(chair):
    stability = viewer_data(chair)["stability"]
    util, case = _decode(stability["utilization"]), _decode(stability["case"])
    for where, check in enumerate(chair.stability.load_cases):
        w = check.weakest
        assert stability["cases"][where] == check.name
        for step in (w.first, w.second):  # the weakest connection is each end's most used
            assert util[step] == pytest.approx(w.utilization, rel=1e-6)
            assert case[step] == where
    used = np.flatnonzero(~np.isnan(util))
    named = [(c.weakest, *c.utilization) for c in chair.stability.load_cases]
    ends = {s for conns in named for u in conns for s in (u.first, u.second)}
    weakest = chair.stability.weakest
    assert set(used.tolist()) <= ends | {weakest.first, weakest.second}


def test_a_design_without_a_plan_is_refused_with_what_to_do():
    with pytest.raises(PlanError, match="has no plan"):
        viewer_html(types.SimpleNamespace(prompt="x"))


def test_fragments_are_self_contained_and_unique(chair):
    a, b = viewer_html(chair), viewer_html(chair)
    ids = {s.split("'")[1] for s in (a, b)}
    assert len(ids) == 2
    assert "<script src" not in a and "<link" not in a  # nothing to fetch
    assert viewer_html(chair, element_id="my-view").startswith("<div id='my-view'")
    with pytest.raises(ValueError, match="element_id"):
        viewer_html(chair, element_id="x' onload='alert(1)")
    with pytest.raises(ValueError, match="height"):
        viewer_html(chair, height=10)


def test_show_writes_a_page_and_opens_it_in_the_browser(chair, monkeypatch):
    opened = []
    monkeypatch.setattr("webbrowser.open", opened.append)
    page = chair.show()
    try:
        assert opened == [page.as_uri()]
        text = page.read_text(encoding="utf-8")
        assert text.startswith("<!doctype html>") and "class='t2a-viewer'" in text
        assert "<title>t2a: a chair</title>" in text
    finally:
        page.unlink()


def test_a_prompt_cannot_end_the_data_script(chair):
    source = types.SimpleNamespace(plan=chair.plan, prompt="</script><script>alert(1)</script>")
    fragment = viewer_html(source)
    assert "<script>alert(1)" not in fragment


# --- in a browser ------------------------------------------------------------------------


@pytest.fixture(scope="module")
def browser():
    if CHROMIUM is None:
        pytest.skip("chromium is not installed (Debian: apt-get install chromium)")
    sync_api = pytest.importorskip("playwright.sync_api", reason="pip install 't2a[test]'")
    with sync_api.sync_playwright() as p:
        b = p.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)
        yield b
        b.close()


def _open(browser, path, *, width=1000, height=800):
    """A page showing ``path`` (file://) that may load only file:, data: and blob: URLs."""
    page = browser.new_page(viewport={"width": width, "height": height})
    page.requested = []
    page.errors = []
    page.on("request", lambda r: page.requested.append(r.url))
    page.on("pageerror", lambda e: page.errors.append(str(e)))
    page.route(
        "**/*",
        lambda route: (
            route.continue_()
            if route.request.url.startswith(("file:", "data:", "blob:"))
            else route.abort()
        ),
    )
    page.goto(path.as_uri())
    page.wait_for_function("window.t2aViewer !== undefined")
    page.evaluate("window.t2aViewer.ready.then(() => true)")
    return page


def _canvas_pixels(page, out):
    from PIL import Image

    canvas = page.locator(".t2a-viewer canvas").first
    canvas.screenshot(path=str(out))
    return np.asarray(Image.open(io.BytesIO(out.read_bytes())).convert("RGB")).astype(int)


def _drawn(pixels):
    """The fraction of pixels that are not the white background."""
    return float((np.abs(pixels - 255).sum(axis=2) > 30).mean())


@pytest.fixture(scope="module")
def chair_page(chair, browser, tmp_path_factory):
    path = tmp_path_factory.mktemp("viewer") / "chair.html"
    path.write_text(viewer_page(chair), encoding="utf-8")
    page = _open(browser, path)
    yield page
    page.close()


def test_the_canvas_draws_the_chair(chair_page, tmp_path):
    pixels = _canvas_pixels(chair_page, tmp_path / "chair.png")
    h, w, _ = pixels.shape
    assert _drawn(pixels) > 0.08
    assert _drawn(pixels[h // 3 : 2 * h // 3, w // 3 : 2 * w // 3]) > 0.3  # the object is central
    assert _drawn(pixels[:, :20]) < 0.01  # and the edge is background
    assert chair_page.errors == []


def test_the_slider_shows_the_build_in_plan_order(chair_page, chair):
    n = len(chair.plan.components)
    v = "window.t2aViewer"
    assert chair_page.evaluate(f"{v}.visibleCount()") == n
    for k in (0, 1, 40, n):
        assert chair_page.evaluate(f"{v}.setStep({k}) && {v}.visibleCount()") == k
    slider = chair_page.locator(".t2a-viewer input[type=range]")
    slider.focus()
    chair_page.keyboard.press("Home")
    for _ in range(5):
        chair_page.keyboard.press("ArrowRight")
    assert chair_page.evaluate(f"{v}.visibleCount()") == 5
    assert "step 5 / 138: cube" in chair_page.locator(".t2a-steptext").inner_text()
    chair_page.keyboard.press("End")
    assert chair_page.evaluate(f"{v}.visibleCount()") == n


def test_before_the_first_step_nothing_is_drawn(chair_page, tmp_path):
    chair_page.evaluate("window.t2aViewer.setStep(0)")
    try:
        chair_page.evaluate("new Promise(r => requestAnimationFrame(() => r(true)))")
        empty = _drawn(_canvas_pixels(chair_page, tmp_path / "step0.png"))
    finally:
        chair_page.evaluate("window.t2aViewer.setStep(window.t2aViewer.count)")
    assert empty < 0.01  # no cube, no panel, no labeled face: only the hint text


def test_toggles_hide_cubes_and_panels(chair_page, chair):
    panels = sum(c.kind == "panel" for c in chair.plan.components)
    cubes = chair_page.locator(".t2a-viewer input[data-layer=cubes]")
    cubes.uncheck()
    assert chair_page.evaluate("window.t2aViewer.visibleCount()") == panels
    cubes.check()
    assert chair_page.evaluate("window.t2aViewer.visibleCount()") == len(chair.plan.components)


def test_clicking_a_labeled_face_shows_its_label(chair_page, chair):
    points = chair_page.evaluate("window.t2aViewer.labelPoints()")
    seen = [p for p in points if p["visible"] and p["label"] not in chair.assignment.labels]
    assert seen, "some unassigned label should be in view"
    box = chair_page.locator(".t2a-viewer canvas").bounding_box()
    target = seen[0]
    chair_page.mouse.click(box["x"] + target["x"], box["y"] + target["y"])
    info = chair_page.locator(".t2a-info").inner_text()
    region = chair.faces.region(target["label"])
    assert f"label {target['label']}" in info
    assert f"direction {region.direction}" in info
    assert "part " + ", ".join(region.parts) in info


def test_clicking_a_component_shows_its_step_and_checks(chair_page):
    box = chair_page.locator(".t2a-viewer canvas").bounding_box()
    chair_page.evaluate("window.t2aViewer.setLayer('labels', false)")
    try:
        chair_page.mouse.click(box["x"] + box["width"] / 2, box["y"] + box["height"] / 2)
        info = chair_page.locator(".t2a-info").inner_text()
    finally:
        chair_page.evaluate("window.t2aViewer.setLayer('labels', true)")
    assert "build step" in info and "robot: can build it" in info
    assert "stability:" in info and "not checked" not in info


def test_components_the_robot_cannot_build_are_red(chair, browser, tmp_path):
    cubes = [i for i, c in enumerate(chair.plan.components) if c.kind == "structural"]
    path = tmp_path / "failing.html"
    failing = cubes[::2]
    path.write_text(viewer_page(with_failures(chair, failing)), encoding="utf-8")
    page = _open(browser, path)
    try:
        page.evaluate("window.t2aViewer.setLayer('labels', false)")
        # a failing and a buildable cube whose front (-y) side is the first thing seen there
        seen = page.evaluate(
            """([cubes, failing]) => { const v = window.t2aViewer, out = {};
            for (const i of cubes) {
                const p = v.componentPoint(i, "-y"), hit = v.pick(p.x, p.y);
                const key = failing.includes(i) ? "fails" : "ok";
                if (hit && hit.index === i && !(key in out)) out[key] = [i, p.x, p.y, hit.text];
            } return out; }""",
            [cubes, failing],
        )
        pixels = _canvas_pixels(page, tmp_path / "failing.png")
    finally:
        page.close()
    assert "fails" in seen and "ok" in seen

    def red_share(x, y):  # of a 7 x 7 patch around the side's centre
        patch = pixels[int(y) - 3 : int(y) + 4, int(x) - 3 : int(x) + 4]
        r, g, b = patch[..., 0], patch[..., 1], patch[..., 2]
        return float(((r > g + 60) & (r > b + 60)).mean())

    assert red_share(*seen["fails"][1:3]) > 0.8
    assert red_share(*seen["ok"][1:3]) == 0
    assert "robot: cannot build (beyond the UR20's reach)" in seen["fails"][3]
    assert "robot: can build it" in seen["ok"][3]


@pytest.mark.slow
def test_the_report_works_offline_from_a_file(chair, browser, tmp_path):
    folder = chair.save(tmp_path / "chair")
    page = _open(browser, folder / "report.html", height=1400)
    try:
        assert page.evaluate("window.t2aViewer.count") == len(chair.plan.components)
        assert _drawn(_canvas_pixels(page, tmp_path / "report.png")) > 0.08
        assert page.locator("figure img").count() >= 3  # the pictures stay below the viewer
        assert all(u.startswith(("file:", "data:", "blob:")) for u in page.requested)
        assert page.errors == []
    finally:
        page.close()


@pytest.mark.slow
def test_notebook_outputs_show_one_viewer_each(browser, tmp_path):
    """A notebook runs two cells that show a design; the outputs, put in one page as a
    notebook front end does, are two working viewers."""
    nbformat = pytest.importorskip("nbformat")
    nbclient = pytest.importorskip("nbclient")
    make = "import t2a\nd = t2a.Design.from_prompt('a stool', cubes=6, check_robot=False)\nd"
    nb = nbformat.v4.new_notebook(
        cells=[nbformat.v4.new_code_cell(make), nbformat.v4.new_code_cell("d")]
    )
    nbclient.NotebookClient(nb, timeout=300, kernel_name="python3").execute()
    cells = [o["data"]["text/html"] for c in nb.cells for o in c.outputs if "data" in o]
    assert len(cells) == 2
    path = tmp_path / "notebook.html"
    body = "".join(f"<div class='output'>{c}</div>" for c in cells)
    path.write_text(f"<!doctype html><meta charset='utf-8'><body>{body}</body>", encoding="utf-8")
    page = _open(browser, path, height=1600)
    try:
        counts = page.evaluate(
            "Promise.all(Object.values(window.t2aView.viewers).map(v => v.ready))"
            ".then(vs => vs.map(v => [v.count, v.visibleCount()]))"
        )
        assert len(counts) == 2 and all(n == shown and n > 0 for n, shown in counts)
        assert _drawn(_canvas_pixels(page, tmp_path / "notebook.png")) > 0.05
        assert page.errors == []
    finally:
        page.close()


@pytest.mark.slow
def test_ten_thousand_components_load_and_step(big_shelf, browser, tmp_path):
    n = len(big_shelf.plan.components)
    assert n >= 10_000
    path = tmp_path / "shelf.html"
    path.write_text(viewer_page(big_shelf), encoding="utf-8")
    start = time.perf_counter()
    page = _open(browser, path)
    seconds = time.perf_counter() - start
    try:
        assert seconds < 20
        assert page.evaluate("window.t2aViewer.visibleCount()") == n
        assert _drawn(_canvas_pixels(page, tmp_path / "shelf.png")) > 0.08
        assert page.evaluate(f"window.t2aViewer.setStep({n // 2})") == n // 2
        assert page.evaluate("window.t2aViewer.visibleCount()") == n // 2
        assert page.errors == []
    finally:
        page.close()
