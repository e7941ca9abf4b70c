"""Remote generators against loopback servers that speak their APIs (no internet)."""

from __future__ import annotations

import io
import json
import threading
from collections.abc import Iterator
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from typing import Any

import numpy as np
import pytest
import trimesh

import t2a

KEY = "msy-secret-test-key-0123456789"


def _glb() -> bytes:
    buffer = io.BytesIO()
    trimesh.creation.box((0.4, 0.9, 0.4)).export(buffer, file_type="glb")
    return buffer.getvalue()


GLB = _glb()


class FakeServer:
    """A threaded HTTP server on 127.0.0.1 whose answers each test sets."""

    def __init__(self) -> None:
        self.mode = "ok"
        self.polls_before_done = 2
        self.requests: list[dict[str, Any]] = []
        server = self

        class Handler(BaseHTTPRequestHandler):
            def log_message(self, *args: Any) -> None:  # keep test output quiet
                pass

            def _send(self, status: int, body: bytes, ctype: str = "application/json") -> None:
                self.send_response(status)
                self.send_header("Content-Type", ctype)
                self.send_header("Content-Length", str(len(body)))
                self.end_headers()
                self.wfile.write(body)

            def _json(self, status: int, value: Any) -> None:
                self._send(status, json.dumps(value).encode())

            def do_POST(self) -> None:
                length = int(self.headers.get("Content-Length", 0))
                body = json.loads(self.rfile.read(length) or b"{}")
                server.requests.append(
                    {"method": "POST", "path": self.path, "body": body,
                     "auth": self.headers.get("Authorization")}
                )  # fmt: skip
                server.handle_post(self, body)

            def do_GET(self) -> None:
                server.requests.append({"method": "GET", "path": self.path,
                                        "auth": self.headers.get("Authorization")})  # fmt: skip
                server.handle_get(self)

        self.httpd = ThreadingHTTPServer(("127.0.0.1", 0), Handler)
        self.url = f"http://127.0.0.1:{self.httpd.server_address[1]}"
        self.thread = threading.Thread(
            target=self.httpd.serve_forever, kwargs={"poll_interval": 0.02}, daemon=True
        )

    # --- Meshy's endpoints -------------------------------------------------
    def handle_post(self, h: Any, body: dict[str, Any]) -> None:
        if h.path == "/openapi/v2/text-to-3d":
            if h.headers.get("Authorization") != f"Bearer {KEY}":
                return h._json(401, {"message": "Invalid API key"})
            if self.mode == "refuse":
                return h._json(402, {"message": "Insufficient credits"})
            return h._json(202, {"result": "task-42"})
        # --- Tripo's endpoints ---
        if h.path == "/v2/openapi/task":
            if h.headers.get("Authorization") != f"Bearer {KEY}":
                return h._json(401, {"code": 1002, "message": "Authentication failed",
                                     "suggestion": "check the key"})  # fmt: skip
            if self.mode == "refuse":
                return h._json(403, {"code": 2010, "message": "Not enough credit"})
            return h._json(200, {"code": 0, "data": {"task_id": "t-7"}})
        # --- the generic http generator's endpoint ---
        if h.path == "/generate":
            if self.mode == "ok":
                return h._send(200, GLB, "model/gltf-binary")
            if self.mode == "link":
                return h._json(200, {"url": "/files/model.glb"})
            if self.mode == "error":
                return h._json(500, {"error": "CUDA out of memory"})
            if self.mode == "notmesh":
                return h._send(200, b"<html>hello</html>", "text/html")
        return h._json(404, {"message": "no such endpoint"})

    def handle_get(self, h: Any) -> None:
        if h.path == "/openapi/v2/text-to-3d/task-42":
            polls = sum(1 for r in self.requests if r["path"] == h.path)
            if self.mode == "fail":
                return h._json(200, {"id": "task-42", "status": "FAILED", "progress": 0,
                                     "task_error": {"message": "prompt rejected"}})  # fmt: skip
            if self.mode == "slow" or polls <= self.polls_before_done:
                return h._json(200, {"id": "task-42", "status": "IN_PROGRESS",
                                     "progress": 30 * polls})  # fmt: skip
            glb = "/files/broken.glb" if self.mode == "notmesh" else "/files/model.glb"
            return h._json(200, {"id": "task-42", "status": "SUCCEEDED", "progress": 100,
                                 "model_urls": {"glb": self.url + glb}})  # fmt: skip
        if h.path == "/v2/openapi/task/t-7":
            polls = sum(1 for r in self.requests if r["path"] == h.path)
            if self.mode == "fail":
                data = {"task_id": "t-7", "status": "failed", "progress": 0}
            elif self.mode == "slow" or polls <= self.polls_before_done:
                data = {"task_id": "t-7", "status": "running", "progress": 20 * polls}
            else:
                glb = "/files/broken.glb" if self.mode == "notmesh" else "/files/model.glb"
                data = {"task_id": "t-7", "status": "success", "progress": 100,
                        "output": {"pbr_model": self.url + glb}}  # fmt: skip
            return h._json(200, {"code": 0, "data": data})
        if h.path == "/files/model.glb":
            return h._send(200, GLB, "model/gltf-binary")
        if h.path == "/files/broken.glb":
            return h._send(200, b"<?xml version='1.0'?><Error>AccessDenied</Error>", "text/xml")
        return h._json(404, {"message": "no such file"})


@pytest.fixture
def server() -> Iterator[FakeServer]:
    s = FakeServer()
    s.thread.start()
    yield s
    s.httpd.shutdown()
    s.httpd.server_close()


@pytest.fixture
def meshy(server: FakeServer, monkeypatch: pytest.MonkeyPatch) -> dict[str, Any]:
    monkeypatch.setenv("MESHY_API_KEY", KEY)
    return {"base_url": server.url, "poll_interval": 0.01, "timeout": 5.0}


def test_meshy_creates_polls_and_downloads(server, meshy):
    mesh = t2a.generate("a wooden chair", generator="meshy", seed=7, **meshy)
    assert isinstance(mesh, t2a.Mesh) and len(mesh.faces) == 12
    assert mesh.up == "+y" and mesh.units == "m" and mesh.source == "meshy:task-42"
    np.testing.assert_allclose(mesh.extents, [0.4, 0.9, 0.4], atol=1e-6)
    create = server.requests[0]
    assert create["body"]["mode"] == "preview" and create["body"]["prompt"] == "a wooden chair"
    assert create["body"]["seed"] == 7 and create["auth"] == f"Bearer {KEY}"
    polls = [r for r in server.requests if r["path"].endswith("task-42")]
    assert len(polls) == server.polls_before_done + 1
    assert t2a.normalize(mesh).extents[2] == pytest.approx(0.9)  # y-up GLB stands upright


def test_meshy_missing_key_names_the_variable(monkeypatch):
    monkeypatch.delenv("MESHY_API_KEY", raising=False)
    with pytest.raises(t2a.GeneratorError, match="MESHY_API_KEY") as info:
        t2a.generate("a chair", generator="meshy")
    assert "parametric" in str(info.value)


def test_meshy_refused_request_says_why_without_the_key(server, meshy, monkeypatch):
    server.mode = "refuse"
    with pytest.raises(t2a.GeneratorError, match=r"HTTP 402.*Insufficient credits") as info:
        t2a.generate("a chair", generator="meshy", **meshy)
    assert KEY not in str(info.value)
    monkeypatch.setenv("MESHY_API_KEY", "msy-wrong")
    server.mode = "ok"
    with pytest.raises(t2a.GeneratorError, match=r"HTTP 401.*Invalid API key") as info:
        t2a.generate("a chair", generator="meshy", **meshy)
    assert "msy-wrong" not in str(info.value)


def test_meshy_failed_task(server, meshy):
    server.mode = "fail"
    with pytest.raises(t2a.GeneratorError, match="task-42 failed: prompt rejected"):
        t2a.generate("a chair", generator="meshy", **meshy)


def test_meshy_polling_is_bounded(server, meshy):
    server.mode = "slow"
    meshy.update(timeout=0.2, poll_interval=0.05)
    with pytest.raises(t2a.GeneratorError, match=r"not done after 0.2 s \(status IN_PROGRESS"):
        t2a.generate("a chair", generator="meshy", **meshy)
    polls = [r for r in server.requests if r["path"].endswith("task-42")]
    assert 1 <= len(polls) <= 6


def test_meshy_download_that_is_not_a_mesh(server, meshy):
    server.mode = "notmesh"
    with pytest.raises(t2a.GeneratorError, match="not a GLB file"):
        t2a.generate("a chair", generator="meshy", **meshy)


def test_meshy_unreachable_server(meshy):
    meshy["base_url"] = "http://127.0.0.1:9"  # discard port: nothing listens
    with pytest.raises(t2a.GeneratorError, match="could not reach Meshy"):
        t2a.generate("a chair", generator="meshy", **meshy)


@pytest.fixture
def tripo(server: FakeServer, monkeypatch: pytest.MonkeyPatch) -> dict[str, Any]:
    monkeypatch.setenv("TRIPO_API_KEY", KEY)
    return {"base_url": server.url, "poll_interval": 0.01, "timeout": 5.0}


def test_tripo_creates_polls_and_downloads(server, tripo):
    mesh = t2a.generate("a wooden chair", generator="tripo", seed=5, **tripo)
    assert len(mesh.faces) == 12 and mesh.up == "+y" and mesh.source == "tripo:t-7"
    create = server.requests[0]
    assert create["body"]["type"] == "text_to_model" and create["body"]["model_seed"] == 5
    polls = [r for r in server.requests if r["path"].endswith("t-7")]
    assert len(polls) == server.polls_before_done + 1


def test_tripo_errors(server, tripo, monkeypatch):
    server.mode = "refuse"
    with pytest.raises(t2a.GeneratorError, match=r"HTTP 403.*Not enough credit") as info:
        t2a.generate("a chair", generator="tripo", **tripo)
    assert KEY not in str(info.value)
    for mode, pattern in [("fail", "t-7 failed"), ("notmesh", "not a GLB file")]:
        server.mode = mode
        with pytest.raises(t2a.GeneratorError, match=pattern):
            t2a.generate("a chair", generator="tripo", **tripo)
    server.mode = "slow"
    with pytest.raises(t2a.GeneratorError, match=r"not done after 0\.1 s"):
        t2a.generate("a chair", generator="tripo", **{**tripo, "timeout": 0.1})
    monkeypatch.delenv("TRIPO_API_KEY")
    with pytest.raises(t2a.GeneratorError, match="TRIPO_API_KEY"):
        t2a.generate("a chair", generator="tripo", **tripo)


def test_http_generator_receives_a_glb(server):
    mesh = t2a.generate("a lamp", generator="http", seed=3, url=server.url + "/generate",
                        prompt_field="text", extra={"octree_resolution": 128})  # fmt: skip
    assert len(mesh.faces) == 12 and mesh.up == "+y"
    body = server.requests[0]["body"]
    assert body == {"text": "a lamp", "seed": 3, "octree_resolution": 128}


def test_http_generator_follows_a_link(server):
    server.mode = "link"
    mesh = t2a.generate("a lamp", generator="http", url=server.url + "/generate")
    assert len(mesh.faces) == 12
    assert server.requests[-1]["path"] == "/files/model.glb"


def test_http_generator_sends_a_token(server, monkeypatch):
    monkeypatch.setenv("T2A_HTTP_TOKEN", "tok-123")
    t2a.generate("a lamp", generator="http", url=server.url + "/generate")
    assert server.requests[0]["auth"] == "Bearer tok-123"
    server.mode = "link"  # a link on the same server gets the token too
    t2a.generate("a lamp", generator="http", url=server.url + "/generate")
    assert server.requests[-1]["path"] == "/files/model.glb"
    assert server.requests[-1]["auth"] == "Bearer tok-123"


def test_http_generator_server_error(server):
    server.mode = "error"
    with pytest.raises(t2a.GeneratorError, match=r"HTTP 500.*CUDA out of memory"):
        t2a.generate("a lamp", generator="http", url=server.url + "/generate")


def test_http_generator_answer_that_is_not_a_mesh(server):
    server.mode = "notmesh"
    with pytest.raises(t2a.GeneratorError, match="did not return a usable mesh"):
        t2a.generate("a lamp", generator="http", url=server.url + "/generate")


def test_http_generator_needs_a_url(monkeypatch):
    monkeypatch.delenv("T2A_HTTP_GENERATOR_URL", raising=False)
    with pytest.raises(t2a.GeneratorError, match="T2A_HTTP_GENERATOR_URL"):
        t2a.generate("a lamp", generator="http")


def test_http_generator_timeout():
    import socket

    quiet = socket.socket()
    quiet.bind(("127.0.0.1", 0))
    quiet.listen(1)  # accepts the connection, never answers
    try:
        port = quiet.getsockname()[1]
        with pytest.raises(t2a.GeneratorError, match="did not answer"):
            t2a.generate("a lamp", generator="http", url=f"http://127.0.0.1:{port}/generate",
                         timeout=0.3)  # fmt: skip
    finally:
        quiet.close()


@pytest.mark.parametrize("generator", ["meshy", "http"])
def test_empty_prompt(generator):
    with pytest.raises(t2a.PromptError, match="empty"):
        t2a.generate("  ", generator=generator, **({"url": "http://127.0.0.1:9/x"}
                                                     if generator == "http" else {}))  # fmt: skip


def test_plugins_lists_the_four_generators(fresh_plugins):
    names = {info.name: info for info in t2a.plugins.list_backends("generator")}
    builtin = ("parametric", "file", "meshy", "tripo", "http")
    assert set(builtin) <= set(names)
    assert all(names[n].origin == "built-in" for n in builtin)
