"""Regenerate the screenshot of `t2a serve` in the docs:
``python docs/images/make_serve_screenshot.py`` (needs ``t2a[serve]``, Playwright
for Python and a system Chromium; it never downloads a browser)."""

from __future__ import annotations

import shutil
import socket
import tempfile
import threading
import time
from pathlib import Path

import uvicorn
from playwright.sync_api import sync_playwright

from t2a.serve import create_app

HERE = Path(__file__).resolve().parent


def main() -> None:
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    if chromium is None:
        raise SystemExit("no chromium on PATH: install it (apt-get install chromium)")
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    with tempfile.TemporaryDirectory() as runs:
        config = uvicorn.Config(create_app(runs), host="127.0.0.1", port=port, log_level="error")
        server = uvicorn.Server(config)
        thread = threading.Thread(target=server.run, daemon=True)
        thread.start()
        while not server.started:
            time.sleep(0.05)
        try:
            with sync_playwright() as p:
                browser = p.chromium.launch(executable_path=chromium, args=["--no-sandbox"])
                page = browser.new_page(viewport={"width": 1400, "height": 820})
                page.goto(f"http://127.0.0.1:{port}/")
                page.fill("#prompt", "make me a chair")
                page.fill("#cubes", "6")
                page.uncheck("#check_robot")
                page.click("#build")
                page.wait_for_url("**/runs/make-me-a-chair", timeout=120_000)
                page.fill("#feedback", "no panels on the backrest")
                page.click("#send")
                page.wait_for_selector("#panel-labels:has-text('revision 1')", timeout=120_000)
                page.fill("#feedback", "panels on the legs too")
                page.wait_for_timeout(1500)  # the viewer's first frames
                page.screenshot(path=str(HERE / "serve_run.png"))
                browser.close()
        finally:
            server.should_exit = True
            thread.join(10)


if __name__ == "__main__":
    main()
