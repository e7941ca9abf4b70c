"""The ``meshy`` generator: Meshy's hosted text-to-3D REST API.

Meshy's text-to-3D "preview" stage makes an untextured mesh, which is all
t2a needs. The client creates a task (``POST /openapi/v2/text-to-3d``),
polls it (``GET /openapi/v2/text-to-3d/{id}``) until it succeeds, fails or
the time limit passes, and downloads the GLB named in ``model_urls``.

The API key is read from the environment variable ``MESHY_API_KEY`` (name
configurable) and sent only in the ``Authorization`` header; it never
appears in an error message or a log. ``MESHY_BASE_URL`` (or the option
``base_url``) points the client at another server, such as a test double.
"""

from __future__ import annotations

import os
import time
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field

from t2a.errors import GeneratorError, MeshError, PromptError
from t2a.generators._web import fetch, request_json
from t2a.generators.files import mesh_from_bytes
from t2a.models import Mesh
from t2a.plugins.backends import Generator

__all__ = ["MeshyGenerator"]

DEFAULT_BASE_URL = "https://api.meshy.ai"
_DONE_BAD = {"FAILED", "CANCELED", "EXPIRED"}


class MeshyGenerator(Generator):
    """Meshy text-to-3D (hosted; needs MESHY_API_KEY)."""

    name = "meshy"
    description = "Meshy's hosted text-to-3D API (needs MESHY_API_KEY; preview mesh as GLB)"

    class Options(BaseModel):
        """Options of the Meshy client."""

        model_config = ConfigDict(extra="forbid")

        base_url: str | None = Field(
            None, description="API root; default $MESHY_BASE_URL or https://api.meshy.ai"
        )
        api_key_env: str = Field("MESHY_API_KEY", description="environment variable of the key")
        ai_model: str = "latest"
        topology: Literal["triangle", "quad"] = "triangle"
        target_polycount: int = Field(30000, ge=100, le=300000)
        should_remesh: bool = True
        poll_interval: float = Field(5.0, gt=0, description="seconds between status checks")
        timeout: float = Field(900.0, gt=0, description="seconds to wait for the task in all")
        request_timeout: float = Field(60.0, gt=0, description="seconds per HTTP request")

    def generate(self, prompt: str, *, seed: int = 0, **options: Any) -> Mesh:
        """Create a preview task for ``prompt``, wait for it, download and read its GLB.

        Raises:
            PromptError: the prompt is empty.
            GeneratorError: the key is missing, Meshy refused the request, the
                task failed or did not finish in time, or the download is not a mesh.
        """
        opts = self.parse_options(options)
        if not isinstance(prompt, str) or not prompt.strip():
            raise PromptError("the prompt is empty; describe the object for Meshy to make")
        key = os.environ.get(opts.api_key_env, "").strip()
        if not key:
            raise GeneratorError(
                f"the meshy generator needs an API key in the environment variable "
                f"{opts.api_key_env}, which is not set. Create a key at "
                f"https://www.meshy.ai/api and `export {opts.api_key_env}=...`; or use the "
                f"offline 'parametric' generator, or your own mesh with --mesh FILE"
            )
        base = (opts.base_url or os.environ.get("MESHY_BASE_URL") or DEFAULT_BASE_URL).rstrip("/")
        headers = {"Authorization": f"Bearer {key}"}
        hint = (
            f"Check {opts.api_key_env} and your Meshy credits "
            "(401: bad key, 402: no credits, 429: too many requests)"
        )
        body = {
            "mode": "preview",
            "prompt": prompt.strip()[:600],
            "ai_model": opts.ai_model,
            "topology": opts.topology,
            "target_polycount": opts.target_polycount,
            "should_remesh": opts.should_remesh,
            "seed": int(seed),
        }
        created = request_json(
            "POST", f"{base}/openapi/v2/text-to-3d", service="Meshy", headers=headers,
            body=body, timeout=opts.request_timeout, hint=hint,
        )  # fmt: skip
        task_id = created.get("result") if isinstance(created, dict) else None
        if not isinstance(task_id, str) or not task_id:
            raise GeneratorError(f"Meshy accepted the request but sent no task id: {created!r}")
        task = self._wait(base, task_id, headers, opts, hint)
        urls = task.get("model_urls") or {}
        glb_url = urls.get("glb") if isinstance(urls, dict) else None
        if not glb_url:
            raise GeneratorError(
                f"Meshy task {task_id} succeeded but names no GLB file (model_urls: {urls!r})"
            )
        answer = fetch("GET", glb_url, service="Meshy's file server", timeout=opts.request_timeout)
        try:
            return mesh_from_bytes(answer.body, "glb", source=f"meshy:{task_id}")
        except MeshError as exc:
            raise GeneratorError(
                f"Meshy task {task_id}: the downloaded model is unusable: {exc}"
            ) from exc

    def _wait(
        self, base: str, task_id: str, headers: dict[str, str], opts: Any, hint: str
    ) -> dict[str, Any]:
        """Poll the task until it succeeds; fail on a failed task or when time runs out."""
        deadline = time.monotonic() + opts.timeout
        url = f"{base}/openapi/v2/text-to-3d/{task_id}"
        while True:
            task = request_json(
                "GET", url, service="Meshy", headers=headers, timeout=opts.request_timeout,
                hint=hint,
            )  # fmt: skip
            if not isinstance(task, dict):
                raise GeneratorError(f"Meshy sent a task status that is not an object: {task!r}")
            status = str(task.get("status", "")).upper()
            if status == "SUCCEEDED":
                return task
            if status in _DONE_BAD:
                error = task.get("task_error") or {}
                reason = error.get("message") if isinstance(error, dict) else error
                raise GeneratorError(
                    f"Meshy task {task_id} {status.lower()}: {reason or 'no reason given'}. "
                    f"Try another wording, or the offline 'parametric' generator"
                )
            if time.monotonic() + opts.poll_interval > deadline:
                raise GeneratorError(
                    f"Meshy task {task_id} is not done after {opts.timeout:g} s (status "
                    f"{status or 'unknown'}, {task.get('progress', '?')}% done); raise the "
                    f"option timeout, or fetch it later from Meshy's dashboard"
                )
            time.sleep(opts.poll_interval)
