"""Regenerate the screenshots of the 3D viewer in docs/viewer.md:
``python docs/images/make_viewer_screenshots.py`` (needs Playwright for Python and a
system Chromium; it never downloads a browser)."""

from __future__ import annotations

import shutil
import sys
import tempfile
from pathlib import Path

from playwright.sync_api import sync_playwright

import t2a
from t2a.view import viewer_page

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parents[1] / "tests"))
from test_viewer import CHROMIUM_ARGS, shelf_plan  # noqa: E402  (the browser test's shelf)


def _shoot(browser, source, out: Path, script: str = "", click: bool = False) -> None:
    with tempfile.TemporaryDirectory() as tmp:
        page_file = Path(tmp) / "view.html"
        page_file.write_text(viewer_page(source), encoding="utf-8")
        page = browser.new_page(viewport={"width": 1000, "height": 820})
        page.goto(page_file.as_uri())
        page.wait_for_function("window.t2aViewer !== undefined")
        page.evaluate("window.t2aViewer.ready.then(() => true)")
        if script:
            page.evaluate(script)
        if click:
            box = page.locator(".t2a-viewer canvas").bounding_box()
            page.mouse.click(box["x"] + box["width"] * 0.5, box["y"] + box["height"] * 0.5)
        page.evaluate("new Promise(r => requestAnimationFrame(() => r(true)))")
        page.locator(".t2a-viewer").screenshot(path=str(out))
        page.close()
        print("wrote", out.relative_to(HERE.parents[1]))


def main() -> None:
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    if chromium is None:
        raise SystemExit("no chromium on PATH: install it (apt-get install chromium)")
    chair = t2a.Design.from_prompt("a chair", check_robot=True)
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=chromium, args=CHROMIUM_ARGS)
        labels_off = "window.t2aViewer.setLayer('labels', false)"
        labels_on = "window.t2aViewer.setLayer('labels', true)"
        _shoot(browser, chair, HERE / "viewer_chair.png", labels_off, click=True)
        _shoot(browser, chair, HERE / "viewer_chair_labels.png", labels_on)
        build = "window.t2aViewer.setLayer('mesh', true); window.t2aViewer.setStep(60)"
        _shoot(browser, chair, HERE / "viewer_chair_step.png", build)
        _shoot(browser, shelf_plan(32, 14, 34, 5, 5), HERE / "viewer_shelf.png")
        browser.close()


if __name__ == "__main__":
    main()
