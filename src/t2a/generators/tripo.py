"""The ``tripo`` generator: Tripo's hosted text-to-3D REST API.

The client creates a ``text_to_model`` task (``POST /v2/openapi/task``),
polls ``GET /v2/openapi/task/{id}`` until its status is ``success``, fails
or the time limit passes, and downloads the model file named in the task's
``output`` (``pbr_model``, ``model`` or ``base_model``, a GLB).

The API key is read from ``TRIPO_API_KEY`` (name configurable) and sent only
in the ``Authorization`` header; it never appears in an error message.
``TRIPO_BASE_URL`` (or the option ``base_url``) points the client at another
server, such as a test double.
"""

from __future__ import annotations

import os
import time
from typing import Any

from pydantic import BaseModel, ConfigDict, Field

from t2a.errors import GeneratorError, MeshError, PromptError
from t2a.generators._web import fetch, request_json
from t2a.generators.files import mesh_from_bytes
from t2a.models import Mesh
from t2a.plugins.backends import Generator

__all__ = ["TripoGenerator"]

DEFAULT_BASE_URL = "https://api.tripo3d.ai"
_FAILED = {"failed", "cancelled", "banned", "expired", "unknown"}
_OUTPUT_KEYS = ("pbr_model", "model", "base_model")


class TripoGenerator(Generator):
    """Tripo text-to-3D (hosted; needs TRIPO_API_KEY)."""

    name = "tripo"
    description = "Tripo's hosted text-to-3D API (needs TRIPO_API_KEY; model as GLB)"

    class Options(BaseModel):
        """Options of the Tripo client."""

        model_config = ConfigDict(extra="forbid")

        base_url: str | None = Field(
            None, description="API root; default $TRIPO_BASE_URL or https://api.tripo3d.ai"
        )
        api_key_env: str = Field("TRIPO_API_KEY", description="environment variable of the key")
        model_version: str | None = Field(None, description="Tripo model version; None: theirs")
        texture: bool = Field(False, description="ask for textures (t2a needs only geometry)")
        poll_interval: float = Field(3.0, gt=0, description="seconds between status checks")
        timeout: float = Field(900.0, gt=0, description="seconds to wait for the task in all")
        request_timeout: float = Field(60.0, gt=0, description="seconds per HTTP request")

    def generate(self, prompt: str, *, seed: int = 0, **options: Any) -> Mesh:
        """Create a text_to_model task for ``prompt``, wait for it and read its GLB.

        Raises:
            PromptError: the prompt is empty.
            GeneratorError: the key is missing, Tripo refused the request, the
                task failed or did not finish in time, or the download is not a mesh.
        """
        opts = self.parse_options(options)
        if not isinstance(prompt, str) or not prompt.strip():
            raise PromptError("the prompt is empty; describe the object for Tripo to make")
        key = os.environ.get(opts.api_key_env, "").strip()
        if not key:
            raise GeneratorError(
                f"the tripo generator needs an API key in the environment variable "
                f"{opts.api_key_env}, which is not set. Create a key at "
                f"https://platform.tripo3d.ai and `export {opts.api_key_env}=...`; or use the "
                f"offline 'parametric' generator, or your own mesh with --mesh FILE"
            )
        base = (opts.base_url or os.environ.get("TRIPO_BASE_URL") or DEFAULT_BASE_URL).rstrip("/")
        headers = {"Authorization": f"Bearer {key}"}
        hint = f"Check {opts.api_key_env} and your Tripo balance"
        body: dict[str, Any] = {
            "type": "text_to_model",
            "prompt": prompt.strip(),
            "model_seed": int(seed),
            "texture": opts.texture,
        }
        if opts.model_version:
            body["model_version"] = opts.model_version
        created = request_json(
            "POST", f"{base}/v2/openapi/task", service="Tripo", headers=headers, body=body,
            timeout=opts.request_timeout, hint=hint,
        )  # fmt: skip
        data = _data(created)
        task_id = data.get("task_id")
        if not isinstance(task_id, str) or not task_id:
            raise GeneratorError(f"Tripo accepted the request but sent no task id: {created!r}")
        task = self._wait(base, task_id, headers, opts, hint)
        output = task.get("output") or {}
        url = next((output[k] for k in _OUTPUT_KEYS if isinstance(output, dict) and output.get(k)),
                   None)  # fmt: skip
        if not isinstance(url, str):
            raise GeneratorError(
                f"Tripo task {task_id} succeeded but names no model file (output: {output!r})"
            )
        answer = fetch("GET", url, service="Tripo's file server", timeout=opts.request_timeout)
        try:
            return mesh_from_bytes(answer.body, "glb", source=f"tripo:{task_id}")
        except MeshError as exc:
            raise GeneratorError(
                f"Tripo task {task_id}: the downloaded model is unusable: {exc}"
            ) from exc

    def _wait(
        self, base: str, task_id: str, headers: dict[str, str], opts: Any, hint: str
    ) -> dict[str, Any]:
        deadline = time.monotonic() + opts.timeout
        url = f"{base}/v2/openapi/task/{task_id}"
        while True:
            task = _data(
                request_json(
                    "GET",
                    url,
                    service="Tripo",
                    headers=headers,
                    timeout=opts.request_timeout,
                    hint=hint,
                )
            )
            status = str(task.get("status", "")).lower()
            if status == "success":
                return task
            if status in _FAILED:
                reason = task.get("error") or task.get("message") or "no reason given"
                raise GeneratorError(
                    f"Tripo task {task_id} {status}: {reason}. Try another wording, or the "
                    f"offline 'parametric' generator"
                )
            if time.monotonic() + opts.poll_interval > deadline:
                raise GeneratorError(
                    f"Tripo task {task_id} is not done after {opts.timeout:g} s (status "
                    f"{status or 'unknown'}, {task.get('progress', '?')}% done); raise the "
                    f"option timeout, or fetch it later from Tripo's dashboard"
                )
            time.sleep(opts.poll_interval)


def _data(answer: Any) -> dict[str, Any]:
    """The ``data`` object of a Tripo answer ``{"code": 0, "data": {...}}``."""
    if not isinstance(answer, dict):
        raise GeneratorError(f"Tripo sent an answer that is not an object: {answer!r}")
    if answer.get("code", 0) != 0:
        raise GeneratorError(
            f"Tripo refused: code {answer.get('code')}: {answer.get('message', '')} "
            f"{answer.get('suggestion', '')}".strip()
        )
    data = answer.get("data")
    if not isinstance(data, dict):
        raise GeneratorError(f"Tripo sent no task data: {answer!r}")
    return data
