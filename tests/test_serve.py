"""`t2a serve`: the conversation in a browser, through its routes and in a real browser.

The routes are driven with Starlette's TestClient; one test drives the app in
headless Chromium (the system's, through Playwright) against a real uvicorn
server. Runs are kept small (6 cubes across, no robot check, no use loads).
"""

from __future__ import annotations

import html
import io
import re
import shutil
import socket
import threading
import time
import warnings
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

pytest.importorskip("starlette")
pytest.importorskip("httpx")

from starlette.testclient import TestClient

import t2a.serve.app as serve_app
import t2a.serve.runs as serve_runs
from t2a.errors import T2AError, T2AWarning
from t2a.pipeline.design import STAGES, Design
from t2a.pipeline.runlock import lock_run
from t2a.serve import create_app
from t2a.serve.jobs import Job, Jobs
from t2a.serve.pages import home_page, job_page
from t2a.serve.runs import RunInfo

FAST = {"cubes": "6", "loads": "none", "generator": "parametric", "assigner": "heuristic"}
NO_FILE = {"mesh": ("", b"", "application/octet-stream")}  # what a browser sends: no file


@pytest.fixture(scope="module")
def chair_template(tmp_path_factory) -> Path:
    """A saved chair run (6 cubes across, no robot check), copied by the tests that need one."""
    folder = tmp_path_factory.mktemp("template") / "chair"
    design = Design.from_prompt("make me a chair", cubes=6, check_robot=False, loads="none")
    design.save(folder)
    return folder


@pytest.fixture
def runs(tmp_path, chair_template) -> Path:
    """A runs folder holding one chair run, ``chair``."""
    shutil.copytree(chair_template, tmp_path / "runs" / "chair")
    return tmp_path / "runs"


@pytest.fixture
def client(runs) -> TestClient:
    return TestClient(create_app(runs))


def _labels(page: str) -> str:
    found = re.search(r"<p id='panel-labels'>(.*?)</p>", page, re.S)
    assert found, "the run page shows no panel labels"
    return re.sub(r"<[^>]+>", "", found.group(1))


def _seen(page: str) -> str:
    found = re.search(r"name='seen' value='([0-9a-f]+)'", page)
    assert found
    return found.group(1)


def _error(page: str) -> str:
    found = re.search(r"id='error'>(.*?)</p>", page, re.S)
    assert found, "the page shows no error"
    return html.unescape(found.group(1))


def test_a_prompt_becomes_a_run_folder_listed_on_the_home_page(tmp_path):
    client = TestClient(create_app(tmp_path / "runs"))
    assert "No runs yet" in client.get("/").text
    reply = client.post("/runs", data={"prompt": "make me a chair", **FAST}, files=NO_FILE)
    assert reply.status_code == 200
    assert str(reply.url).endswith("/runs/make-me-a-chair") or "/jobs/" in str(reply.url)
    folder = tmp_path / "runs" / "make-me-a-chair"
    for _ in range(200):  # a slow machine shows the job's page first
        if (folder / "design.json").exists():
            break
        time.sleep(0.1)
    saved = Design.load(folder)
    assert saved.options.cubes == 6 and saved.feasibility is None
    assert saved.options.loads == "none"
    page = client.get("/runs/make-me-a-chair").text
    assert "Panels on labels" in _labels(page) and "seat" in _labels(page)
    assert "class='t2a-viewer'" in page  # the 3D viewer
    home = client.get("/").text
    assert "/runs/make-me-a-chair" in home and "make me a chair" in home
    again = client.post("/runs", data={"prompt": "make me a chair", **FAST}, files=NO_FILE)
    assert again.status_code == 200
    assert (tmp_path / "runs" / "make-me-a-chair-2").is_dir()  # a second run, not a clash


def test_a_slow_job_shows_its_progress_as_server_sent_events(tmp_path, monkeypatch):
    monkeypatch.setattr(serve_app, "QUICK", 0.0)
    client = TestClient(create_app(tmp_path / "runs"))
    reply = client.post(
        "/runs", data={"prompt": "a table", **FAST}, files=NO_FILE, follow_redirects=False
    )
    assert reply.status_code == 303 and reply.headers["location"].startswith("/jobs/")
    job = reply.headers["location"]
    stream = client.get(f"{job}/events").text  # streams until the job ends
    assert stream.rstrip().endswith('"url": "/runs/a-table"}')
    progress = re.findall(r'event: progress\ndata: \{"stage": "(\w+)", "event": "([^"]+)"', stream)
    started = [stage for stage, event in progress if event == "start"]
    assert started == [s for s in STAGES if s != "check"]  # in order; no robot check asked
    assert ("stability", "done") in progress
    # a page opened later still shows what happened, then goes on to the run
    assert client.get(job, follow_redirects=False).headers["location"] == "/runs/a-table"
    late = client.get(f"{job}/events", headers={"Last-Event-ID": "3"}).text
    assert late.count("event: progress") == len(progress) - 4


def test_feedback_changes_the_panels_is_saved_and_undo_steps_back(client, runs):
    page = client.get("/runs/chair").text
    assert "seat" in _labels(page) and "backrest" in _labels(page)
    revised = client.post(
        "/runs/chair/feedback", data={"text": "no panels on the backrest", "seen": _seen(page)}
    )
    assert revised.status_code == 200
    assert "backrest" not in _labels(revised.text) and "revision 1" in _labels(revised.text)
    saved = Design.load(runs / "chair")
    assert saved.assignment.parts == ("seat",)
    assert saved.assignment.feedback == "no panels on the backrest"
    assert "no panels on the backrest" in client.get("/runs/chair").text  # the history
    undone = client.post("/runs/chair/undo", data={"seen": _seen(revised.text)})
    assert "backrest" in _labels(undone.text) and "revision 0" in _labels(undone.text)
    assert Design.load(runs / "chair").assignment.revision == 0
    assert "id='undo' disabled" in undone.text  # nothing left to undo


def test_an_empty_feedback_is_refused_and_changes_nothing(client, runs):
    page = client.get("/runs/chair").text
    before = (runs / "chair" / "design.json").read_bytes()
    empty = client.post("/runs/chair/feedback", data={"text": "  ", "seen": _seen(page)})
    assert empty.status_code == 400 and "say what to change" in _error(empty.text)
    assert (runs / "chair" / "design.json").read_bytes() == before


def test_a_second_writer_is_told_the_run_is_busy_and_nothing_is_lost(client, runs, monkeypatch):
    page = client.get("/runs/chair").text
    # another process (here: another thread) holds the run: the write is refused at once
    held, release = threading.Event(), threading.Event()

    def hold() -> None:
        with lock_run(runs / "chair"):
            held.set()
            release.wait(30)

    holder = threading.Thread(target=hold)
    holder.start()
    held.wait(10)
    try:
        busy = client.post(
            "/runs/chair/feedback", data={"text": "no panels on the seat", "seen": _seen(page)}
        )
        assert busy.status_code == 409
        assert _error(busy.text).startswith("this run is busy")
        assert "no panels on the seat</textarea>" in busy.text  # kept to send again
        shown = client.get("/runs/chair").text  # the page still shows the run, read-only
        assert "this run is busy" in shown and "id='send' disabled" in shown
        # a job of this server that waits for the lock makes a second tab's change busy too
        monkeypatch.setattr(serve_runs, "LOCK_WAIT", 30.0)
        monkeypatch.setattr(serve_app, "QUICK", 0.0)
        first = client.post(
            "/runs/chair/feedback",
            data={"text": "no panels on the backrest", "seen": _seen(page)},
            follow_redirects=False,
        )
        assert first.headers["location"].startswith("/jobs/")
        second = client.post(
            "/runs/chair/feedback", data={"text": "no panels on the seat", "seen": _seen(page)}
        )
        assert second.status_code == 409
        assert "feedback started at" in _error(second.text)
    finally:
        release.set()
        holder.join()
    client.get(f"{first.headers['location']}/events")  # until the first change is saved
    saved = Design.load(runs / "chair")
    assert [r.feedback for r in saved.history.revisions] == [None, "no panels on the backrest"]
    # a tab that still shows revision 0 cannot apply its change on top of revision 1
    monkeypatch.setattr(serve_app, "QUICK", 5.0)
    stale = client.post(
        "/runs/chair/feedback", data={"text": "no panels on the seat", "seen": _seen(page)}
    )
    assert stale.status_code == 409 and "changed since your page showed it" in _error(stale.text)
    assert len(Design.load(runs / "chair").history) == 2


def _box_stl() -> bytes:
    import trimesh

    buf = io.BytesIO()
    trimesh.creation.box((0.4, 0.4, 0.4)).export(buf, file_type="stl")
    return buf.getvalue()


def test_uploads_are_limited_in_size_and_checked_by_type_and_content(tmp_path):
    runs = tmp_path / "runs"
    client = TestClient(create_app(runs, max_upload=4000))
    form = {"prompt": "a box", **FAST}
    big = client.post("/runs", data=form, files={"mesh": ("box.stl", b"solid x\n" * 2000)})
    assert big.status_code == 413 and "larger than" in _error(big.text)
    exe = client.post("/runs", data=form, files={"mesh": ("box.exe", b"MZ\x90\x00")})
    assert exe.status_code == 400 and "not a mesh file t2a reads" in _error(exe.text)
    fake = client.post("/runs", data=form, files={"mesh": ("box.stl", b"\x00\x01" * 100)})
    assert fake.status_code == 400 and "could not be parsed as STL" in _error(fake.text)
    assert "a box" in fake.text  # the form keeps what was typed
    assert not any(runs.iterdir())  # nothing was started
    # a good mesh is built; the client's file name never becomes a path
    ok = client.post("/runs", data=form, files={"mesh": ("../../escape.stl", _box_stl())})
    assert ok.status_code == 200
    assert not list(tmp_path.rglob("escape*"))
    for _ in range(200):
        if (runs / "a-box" / "design.json").exists():
            break
        time.sleep(0.1)
    assert Design.load(runs / "a-box").options.generator == "file"


def test_a_body_that_lies_about_its_size_is_cut_off(tmp_path):
    client = TestClient(create_app(tmp_path / "runs", max_upload=1000))

    def chunks():
        yield b'--x\r\nContent-Disposition: form-data; name="mesh"; filename="a.obj"\r\n\r\n'

        for _ in range(100):
            yield b"a" * 10_000

    reply = client.post(
        "/runs", content=chunks(), headers={"Content-Type": "multipart/form-data; boundary=x"}
    )
    assert reply.status_code == 413 and "larger than" in _error(reply.text)


@pytest.mark.parametrize(
    "name",
    ["..%2Fchair%2Fdesign.json", "..%2F..%2Fsecret", "notes.txt", ".chair.t2a-lock", "missing.png"],
)
def test_only_files_t2a_wrote_in_the_run_can_be_downloaded(client, runs, name):
    (runs / "chair" / "notes.txt").write_text("the user's own")
    (runs / "secret").write_text("outside")
    reply = client.get(f"/runs/chair/files/{name}")
    assert reply.status_code == 404
    assert "to download; it has:" in _error(reply.text) and "plan.json" in reply.text


def test_downloads_and_unknown_runs(client, runs):
    plan = client.get("/runs/chair/files/plan.json")
    assert plan.status_code == 200 and plan.json()["components"]
    assert "attachment" in plan.headers["content-disposition"]
    assert client.get("/runs/chair/files/view.png").headers["content-type"] == "image/png"
    for name in ("nonesuch", "%2E%2E", ".chair.t2a-new", "chair%2F..%2Fchair", "chair%00"):
        assert client.get(f"/runs/{name}").status_code == 404


def test_a_prompt_with_markup_is_shown_as_text(tmp_path):
    client = TestClient(create_app(tmp_path / "runs"))
    prompt = "a chair <script>alert(1)</script> & <b>bold</b>"
    client.post("/runs", data={"prompt": prompt, **FAST}, files=NO_FILE)
    name = "a-chair-script-alert-1-script"
    for _ in range(200):
        if (tmp_path / "runs" / name / "design.json").exists():
            break
        time.sleep(0.1)
    for page in (client.get("/").text, client.get(f"/runs/{name}").text):
        assert "<script>alert(1)" not in page and "<b>bold" not in page
        assert html.escape(prompt) in page


@settings(max_examples=60, deadline=None)
@given(text=st.text(min_size=1, max_size=40))
def test_any_text_in_a_listing_or_a_job_stays_text(text):
    info = RunInfo(text, text, 0.0, 0, None, None)
    page = home_page([info], {"generator": [text], "assigner": [text]}, form={"prompt": text})
    job = Job(id="x", run=text, kind=text, state="failed", error=text)
    for shown in (page, job_page(job, [], back="/", events_url="/e")):
        assert html.escape(text) in shown
        assert "<script" not in shown


@settings(max_examples=80, deadline=None)
@given(cubes=st.text(max_size=6))
def test_cubes_across_is_a_whole_number_or_refused_saying_so(cubes):
    fields = {"prompt": "a chair", "cubes": cubes}
    if cubes.strip().isdecimal() and int(cubes.strip()) >= 1:
        assert serve_app._run_options(fields)[1]["cubes"] == int(cubes)
    elif cubes.strip():
        with pytest.raises(T2AError, match="cubes across must be a whole number"):
            serve_app._run_options(fields)
    else:
        assert "cubes" not in serve_app._run_options(fields)[1]  # as many as fit


def test_a_bug_in_a_job_fails_it_with_the_error_named():
    jobs = Jobs()
    job = jobs.start("run", "feedback", lambda job: 1 / 0)
    assert job.wait(10) and job.state == "failed"
    assert job.error.startswith("ZeroDivisionError") and job.error_type is ZeroDivisionError
    assert jobs.running("run") is None  # the run is free again


def test_a_form_from_another_site_is_refused(client):
    reply = client.post(
        "/runs/chair/undo", data={"seen": ""}, headers={"Origin": "http://evil.example"}
    )
    assert reply.status_code == 403 and "not from this app's own pages" in _error(reply.text)


def test_serve_listens_on_this_machine_unless_told_and_warns_then(tmp_path, monkeypatch):
    import uvicorn

    calls = []
    monkeypatch.setattr(uvicorn, "run", lambda app, **kw: calls.append((app, kw)))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        serve_app.serve(tmp_path)  # no warning
    with pytest.warns(T2AWarning, match="anyone who can reach this machine"):
        serve_app.serve(tmp_path, host="0.0.0.0", port=9000)
    assert calls[0][1]["host"] == "127.0.0.1" and calls[0][1]["port"] == 8765
    assert calls[1][1]["host"] == "0.0.0.0" and calls[1][1]["port"] == 9000
    local = TestClient(calls[0][0], base_url="http://evil.example")
    assert local.get("/").status_code == 400  # a rebound host name is refused


def test_without_the_extra_the_error_says_what_to_install(tmp_path, monkeypatch, capsys):
    import sys

    import t2a.serve
    from t2a.cli import main

    for name in [m for m in sys.modules if m == "starlette" or m.startswith("starlette.")]:
        monkeypatch.setitem(sys.modules, name, None)
    monkeypatch.delitem(sys.modules, "t2a.serve.app")
    for cached in ("serve", "create_app", "app"):  # names the package loaded already
        if cached in vars(t2a.serve):
            monkeypatch.delattr(t2a.serve, cached)
    with pytest.raises(T2AError, match=r"pip install 't2a\[serve\]'"):
        import t2a.serve.app
    assert main(["serve", str(tmp_path)]) == 2
    assert "pip install 't2a[serve]'" in capsys.readouterr().err


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


@pytest.mark.slow
def test_in_a_browser_a_prompt_and_a_feedback_change_the_panels(tmp_path):
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    if chromium is None:
        pytest.skip("chromium is not installed")
    sync_api = pytest.importorskip("playwright.sync_api")
    import uvicorn

    port = _free_port()
    server = uvicorn.Server(
        uvicorn.Config(
            create_app(tmp_path / "runs"), host="127.0.0.1", port=port, log_level="error"
        )
    )
    thread = threading.Thread(target=server.run, daemon=True)
    thread.start()
    try:
        for _ in range(100):
            if server.started:
                break
            time.sleep(0.05)
        with sync_api.sync_playwright() as p:
            browser = p.chromium.launch(executable_path=chromium, args=["--no-sandbox"])
            page = browser.new_page(viewport={"width": 1200, "height": 1600})
            page.goto(f"http://127.0.0.1:{port}/")
            page.fill("#prompt", "make me a chair")
            page.fill("#cubes", "6")
            page.select_option("#loads", "none")
            page.uncheck("#check_robot")
            page.click("#build")
            page.wait_for_url(re.compile(r".*/runs/make-me-a-chair$"), timeout=60_000)
            before = page.inner_text("#panel-labels")
            assert "backrest" in before
            drawn = page.evaluate("window.t2aViewer.visibleCount()")
            page.fill("#feedback", "no panels on the backrest")
            page.click("#send")
            page.wait_for_function(
                "t => document.querySelector('#panel-labels')?.innerText !== t",
                arg=before,
                timeout=60_000,
            )
            after = page.inner_text("#panel-labels")
            assert "backrest" not in after and "revision 1" in after
            assert page.evaluate("window.t2aViewer.visibleCount()") < drawn  # fewer panels
            page.screenshot(path=str(tmp_path / "serve.png"), full_page=True)
            browser.close()
    finally:
        server.should_exit = True
        thread.join(10)
    assert (tmp_path / "serve.png").stat().st_size > 10_000
    print(f"screenshot: {tmp_path / 'serve.png'}")
