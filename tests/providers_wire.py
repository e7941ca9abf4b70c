"""Loopback servers that speak the Gemini, OpenAI and Anthropic wire formats, for provider tests.

A `WireServer` listens on 127.0.0.1, records every request (path, headers,
JSON body) and answers from a script of `Reply` objects (the last one repeats).
A `Wire` describes one provider's format: how a reply and an error look, and
how to read back what the SDK sent.
"""

from __future__ import annotations

import base64
import json
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from typing import Any


@dataclass
class Reply:
    status: int = 200
    body: Any = None
    headers: dict[str, str] = field(default_factory=dict)
    delay: float = 0.0


@dataclass
class Request:
    path: str
    headers: dict[str, str]
    body: Any


class WireServer:
    """A threaded HTTP server on 127.0.0.1 answering from a script."""

    def __init__(self, script: list[Reply]) -> None:
        self.script = list(script)
        self.requests: list[Request] = []
        self._lock = threading.Lock()
        server = self

        class Handler(BaseHTTPRequestHandler):
            def do_POST(self) -> None:
                length = int(self.headers.get("content-length") or 0)
                raw = self.rfile.read(length)
                try:
                    body = json.loads(raw)
                except ValueError:
                    body = raw.decode("utf-8", "replace")
                with server._lock:
                    server.requests.append(
                        Request(self.path, {k.lower(): v for k, v in self.headers.items()}, body)
                    )
                    index = min(len(server.requests), len(server.script)) - 1
                    reply = server.script[index]
                if reply.delay:
                    time.sleep(reply.delay)
                data = json.dumps(reply.body).encode()
                try:
                    self.send_response(reply.status)
                    self.send_header("content-type", "application/json")
                    self.send_header("content-length", str(len(data)))
                    for name, value in reply.headers.items():
                        self.send_header(name, value)
                    self.end_headers()
                    self.wfile.write(data)
                except (BrokenPipeError, ConnectionResetError):
                    pass  # the client timed out and left

            def log_message(self, *args: Any) -> None:
                pass

        self.httpd = ThreadingHTTPServer(("127.0.0.1", 0), Handler)
        self.httpd.daemon_threads = True
        self.thread = threading.Thread(target=self.httpd.serve_forever, daemon=True)

    @property
    def url(self) -> str:
        return f"http://127.0.0.1:{self.httpd.server_port}"

    def __enter__(self) -> WireServer:
        self.thread.start()
        return self

    def __exit__(self, *exc: Any) -> None:
        self.httpd.shutdown()
        self.httpd.server_close()


@dataclass
class Sent:
    """What one request carried, provider-neutral."""

    model: str
    system: str
    turns: list[tuple[str, str, list[tuple[str, bytes]]]]  # role, text, (mime, image bytes)
    key: str | None
    body: Any


@dataclass
class Wire:
    provider: str
    key_env: str
    ok: Callable[[str], Any]
    error: Callable[[int, str], Any]
    sent: Callable[[Request], Sent]
    base_url: Callable[[str], str]
    assistant_role: str


# --- Gemini: POST /{version}/models/{model}:generateContent -----------------
def _gemini_ok(text: str) -> Any:
    return {
        "candidates": [
            {"content": {"role": "model", "parts": [{"text": text}]}, "finishReason": "STOP"}
        ]
    }


def _gemini_error(status: int, message: str) -> Any:
    return {"error": {"code": status, "message": message, "status": "ERROR"}}


def _std(data: str) -> str:
    """The SDK sends URL-safe base64; accept either alphabet."""
    return data.replace("+", "-").replace("/", "_")


def _gemini_sent(req: Request) -> Sent:
    model = req.path.split("/models/", 1)[1].split(":", 1)[0]
    body = req.body
    turns = []
    for content in body["contents"]:
        texts, images = [], []
        for part in content["parts"]:
            if "text" in part:
                texts.append(part["text"])
            inline = part.get("inlineData") or part.get("inline_data")
            if inline:
                mime = inline.get("mimeType") or inline.get("mime_type")
                images.append((mime, base64.urlsafe_b64decode(_std(inline["data"]))))
        turns.append((content["role"], "".join(texts), images))
    system = "".join(p["text"] for p in body["systemInstruction"]["parts"])
    return Sent(model, system, turns, req.headers.get("x-goog-api-key"), body)


# --- OpenAI: POST /v1/chat/completions --------------------------------------
def _openai_ok(text: str) -> Any:
    return {
        "id": "chatcmpl-1",
        "object": "chat.completion",
        "created": 1,
        "model": "m",
        "choices": [
            {
                "index": 0,
                "message": {"role": "assistant", "content": text},
                "finish_reason": "stop",
            }
        ],
    }


def _openai_error(status: int, message: str) -> Any:
    return {"error": {"message": message, "type": "error", "code": str(status)}}


def _data_url(url: str) -> tuple[str, bytes]:
    head, data = url.split(",", 1)
    return head[len("data:") :].split(";", 1)[0], base64.b64decode(data)


def _openai_sent(req: Request) -> Sent:
    body = req.body
    system = ""
    turns = []
    for message in body["messages"]:
        if message["role"] == "system":
            system = message["content"]
            continue
        content = message["content"]
        if isinstance(content, str):
            turns.append((message["role"], content, []))
            continue
        texts = [c["text"] for c in content if c["type"] == "text"]
        images = [_data_url(c["image_url"]["url"]) for c in content if c["type"] == "image_url"]
        turns.append((message["role"], "".join(texts), images))
    auth = req.headers.get("authorization", "")
    return Sent(body["model"], system, turns, auth.removeprefix("Bearer ") or None, body)


# --- Anthropic: POST /v1/messages --------------------------------------------
def _anthropic_ok(text: str) -> Any:
    return {
        "id": "msg_1",
        "type": "message",
        "role": "assistant",
        "model": "claude",
        "content": [{"type": "text", "text": text}],
        "stop_reason": "end_turn",
        "usage": {"input_tokens": 1, "output_tokens": 1},
    }


def _anthropic_error(status: int, message: str) -> Any:
    return {"type": "error", "error": {"type": "api_error", "message": message}}


def _anthropic_sent(req: Request) -> Sent:
    body = req.body
    turns = []
    for message in body["messages"]:
        texts, images = [], []
        for block in message["content"]:
            if block["type"] == "text":
                texts.append(block["text"])
            elif block["type"] == "image":
                source = block["source"]
                images.append((source["media_type"], base64.b64decode(source["data"])))
        turns.append((message["role"], "".join(texts), images))
    key = req.headers.get("x-api-key") or req.headers.get("authorization", "").removeprefix(
        "Bearer "
    )
    return Sent(body["model"], body.get("system", ""), turns, key or None, body)


WIRES = {
    "gemini": Wire(
        "gemini", "GEMINI_API_KEY", _gemini_ok, _gemini_error, _gemini_sent, lambda u: u, "model"
    ),
    "openai": Wire(
        "openai",
        "OPENAI_API_KEY",
        _openai_ok,
        _openai_error,
        _openai_sent,
        lambda u: u + "/v1",
        "assistant",
    ),
    "anthropic": Wire(
        "anthropic",
        "ANTHROPIC_API_KEY",
        _anthropic_ok,
        _anthropic_error,
        _anthropic_sent,
        lambda u: u,
        "assistant",
    ),
}
