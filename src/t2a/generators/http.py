"""The ``http`` generator: any self-hosted text-to-3D model behind a small server.

The contract is one request: ``POST {url}`` with a JSON body
``{"prompt": "...", "seed": 0, ...extra}`` (the prompt's key is configurable,
e.g. ``"text"`` for Hunyuan3D-2's api_server). The server answers with the
mesh itself (a GLB body, ``model/gltf-binary``), or with JSON naming where
to fetch it (``{"url": "..."}`` or ``{"glb_url": "..."}``), or with JSON
``{"error": "..."}`` and an HTTP error status. TRELLIS, Hunyuan3D-2 and
Shap-E fit behind such a server in a few lines (see docs/generators.md).

An optional bearer token is read from ``T2A_HTTP_TOKEN`` (name configurable).
"""

from __future__ import annotations

import os
import urllib.parse
from typing import Any

from pydantic import BaseModel, ConfigDict, Field

from t2a.errors import GeneratorError, MeshError, PromptError
from t2a.generators._web import Response, fetch
from t2a.generators.files import SUPPORTED_FORMATS, mesh_from_bytes
from t2a.models import Mesh
from t2a.plugins.backends import Generator

__all__ = ["HttpGenerator"]

_CONTENT_TYPES = {
    "model/gltf-binary": "glb",
    "model/obj": "obj",
    "model/stl": "stl",
    "application/sla": "stl",
    "model/x-ply": "ply",
    "application/ply": "ply",
}


class HttpGenerator(Generator):
    """A self-hosted text-to-3D server (TRELLIS, Hunyuan3D-2, Shap-E): POST a prompt, get a GLB."""

    name = "http"
    description = "self-hosted text-to-3D server: POST the prompt, receive a GLB (option url=...)"

    class Options(BaseModel):
        """Options of the http generator."""

        model_config = ConfigDict(extra="forbid")

        url: str | None = Field(None, description="endpoint; default $T2A_HTTP_GENERATOR_URL")
        prompt_field: str = Field("prompt", description="JSON key of the prompt")
        extra: dict[str, Any] = Field(default_factory=dict, description="more JSON fields")
        token_env: str = Field("T2A_HTTP_TOKEN", description="env var of a bearer token")
        timeout: float = Field(600.0, gt=0, description="seconds to wait for the mesh")
        up: str = Field("+y", description="up axis of the returned mesh (GLB: +y)")
        units: str = Field("m", description="units of the returned mesh")

    def generate(self, prompt: str, *, seed: int = 0, **options: Any) -> Mesh:
        """POST the prompt, read the mesh the server returns.

        Raises:
            PromptError: the prompt is empty.
            GeneratorError: no URL, the server refused or failed, or its answer is not a mesh.
        """
        opts = self.parse_options(options)
        if not isinstance(prompt, str) or not prompt.strip():
            raise PromptError("the prompt is empty; describe the object for the server to make")
        url = opts.url or os.environ.get("T2A_HTTP_GENERATOR_URL")
        if not url:
            raise GeneratorError(
                "the http generator needs the server's URL: pass url=... or set "
                "T2A_HTTP_GENERATOR_URL (e.g. http://127.0.0.1:8081/generate)"
            )
        headers = {"Accept": "model/gltf-binary, application/json"}
        token = os.environ.get(opts.token_env, "").strip()
        if token:
            headers["Authorization"] = f"Bearer {token}"
        body = {opts.prompt_field: prompt.strip(), "seed": int(seed), **opts.extra}
        service = f"the text-to-3D server at {urllib.parse.urlsplit(url).netloc}"
        answer = fetch(
            "POST", url, service=service, headers=headers, body=body, timeout=opts.timeout
        )
        if answer.content_type == "application/json" or answer.body[:1] in (b"{", b"["):
            answer = self._follow(answer, url, service, opts.timeout, headers)
        file_type = self._file_type(answer)
        try:
            return mesh_from_bytes(
                answer.body, file_type, source=f"http:{url}", up=opts.up, units=opts.units
            )
        except MeshError as exc:
            raise GeneratorError(f"{service} did not return a usable mesh: {exc}") from exc

    @staticmethod
    def _follow(
        answer: Response, url: str, service: str, timeout: float, headers: dict[str, str]
    ) -> Response:
        """Fetch the mesh a JSON answer links to (the token goes only to the same server)."""
        data = answer.json(service, url)
        if isinstance(data, dict) and data.get("error"):
            raise GeneratorError(f"{service} could not make the mesh: {data['error']}")
        link = data.get("url") or data.get("glb_url") if isinstance(data, dict) else None
        if not isinstance(link, str) or not link:
            raise GeneratorError(
                f"{service} answered JSON without a mesh: expected a GLB body or "
                f'{{"url": ...}}, got {str(data)[:200]!r}'
            )
        target = urllib.parse.urljoin(url, link)
        same_server = urllib.parse.urlsplit(target).netloc == urllib.parse.urlsplit(url).netloc
        return fetch(
            "GET", target, service=service, timeout=timeout, headers=headers if same_server else {}
        )

    @staticmethod
    def _file_type(answer: Response) -> str:
        if answer.body[:4] == b"glTF":
            return "glb"
        by_type = _CONTENT_TYPES.get(answer.content_type)
        if by_type is not None and by_type in SUPPORTED_FORMATS.values():
            return by_type
        return "glb"  # mesh_from_bytes says clearly that it is not a GLB
