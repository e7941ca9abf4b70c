"""Small HTTP helpers on the standard library for the remote generators.

Every failure becomes a `t2a.GeneratorError` that says which service failed
and how: refused (with the HTTP status and the service's own message),
unreachable, too slow, or an answer that is not what was asked for.
Request headers (which carry API keys) never appear in a message.
"""

from __future__ import annotations

import json
import urllib.error
import urllib.parse
import urllib.request
from collections.abc import Mapping
from typing import Any

from t2a.errors import GeneratorError

__all__ = ["MAX_DOWNLOAD", "Response", "fetch", "request_json"]

#: Largest download accepted (bytes): 512 MiB.
MAX_DOWNLOAD = 512 * 1024 * 1024


class Response:
    """A finished HTTP exchange: status, content type and body bytes."""

    def __init__(self, status: int, content_type: str, body: bytes) -> None:
        self.status = status
        self.content_type = content_type
        self.body = body

    def json(self, service: str, url: str) -> Any:
        """The body as JSON; a `GeneratorError` if it is not JSON."""
        try:
            return json.loads(self.body.decode("utf-8"))
        except (UnicodeDecodeError, json.JSONDecodeError):
            head = self.body[:120].decode("utf-8", "replace")
            raise GeneratorError(
                f"{service} answered {_where(url)} with something that is not JSON: {head!r}"
            ) from None


def _where(url: str) -> str:
    parts = urllib.parse.urlsplit(url)
    return f"{parts.scheme}://{parts.netloc}{parts.path}"


def _server_message(body: bytes) -> str:
    text = body[:2000].decode("utf-8", "replace").strip()
    try:
        data = json.loads(text)
    except json.JSONDecodeError:
        return text[:300]
    if isinstance(data, dict):
        for key in ("message", "error", "detail", "msg"):
            value = data.get(key)
            if isinstance(value, dict):
                value = value.get("message", value)
            if value:
                return str(value)[:300]
    return text[:300]


def fetch(
    method: str,
    url: str,
    *,
    service: str,
    headers: Mapping[str, str] | None = None,
    body: Any = None,
    timeout: float = 60.0,
    max_bytes: int = MAX_DOWNLOAD,
    hint: str = "",
) -> Response:
    """Send one request and read the whole answer.

    Args:
        method: "GET" or "POST".
        url: the full URL.
        service: who is being asked, for messages ("Meshy", "the http generator").
        headers: request headers (never shown in messages).
        body: a JSON-serialisable value to send as JSON, or None.
        timeout: seconds to wait for the connection and for each read.
        max_bytes: refuse answers longer than this.
        hint: what to do about a refusal, appended to its message.

    Raises:
        GeneratorError: refused (HTTP 4xx/5xx), unreachable, timed out, or too large.
    """
    data = None
    all_headers = {"Accept": "*/*", "User-Agent": "t2a"}
    if body is not None:
        data = json.dumps(body).encode("utf-8")
        all_headers["Content-Type"] = "application/json"
    all_headers.update(headers or {})
    request = urllib.request.Request(url, data=data, method=method, headers=all_headers)
    where = _where(url)
    try:
        with urllib.request.urlopen(request, timeout=timeout) as answer:
            length = answer.headers.get("Content-Length")
            if length is not None and length.isdigit() and int(length) > max_bytes:
                raise GeneratorError(
                    f"{service} sent {int(length)} bytes from {where}, more than the "
                    f"{max_bytes} accepted"
                )
            payload = answer.read(max_bytes + 1)
            if len(payload) > max_bytes:
                raise GeneratorError(
                    f"{service} sent more than {max_bytes} bytes from {where}; refused"
                )
            return Response(answer.status, answer.headers.get_content_type(), payload)
    except urllib.error.HTTPError as exc:
        message = _server_message(exc.read() if exc.fp is not None else b"")
        raise GeneratorError(
            f"{service} refused {method} {where}: HTTP {exc.code} {exc.reason}"
            + (f": {message}" if message else "")
            + (f". {hint}" if hint else "")
        ) from None
    except urllib.error.URLError as exc:
        if isinstance(exc.reason, TimeoutError):
            raise GeneratorError(
                f"{service} did not answer {method} {where} within {timeout:g} s"
            ) from None
        raise GeneratorError(
            f"could not reach {service} at {where}: {exc.reason}. Check the URL and your network"
        ) from None
    except TimeoutError:
        raise GeneratorError(
            f"{service} did not answer {method} {where} within {timeout:g} s"
        ) from None
    except (ConnectionError, OSError) as exc:
        raise GeneratorError(f"the connection to {service} at {where} failed: {exc}") from None


def request_json(
    method: str,
    url: str,
    *,
    service: str,
    headers: Mapping[str, str] | None = None,
    body: Any = None,
    timeout: float = 60.0,
    hint: str = "",
) -> Any:
    """`fetch` and decode the JSON answer."""
    answer = fetch(
        method, url, service=service, headers=headers, body=body, timeout=timeout, hint=hint
    )
    return answer.json(service, url)
