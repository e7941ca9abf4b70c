"""Forms and mesh uploads of `t2a serve`: size-limited, checked by type and content.

A form is read by Starlette's parser (python-multipart) from a request body
that may not grow past a limit: a ``Content-Length`` over it is refused before
anything is read, and a body that streams past it is cut off (`UploadTooLarge`).
An uploaded mesh is accepted by its extension (`t2a.generators.files.SUPPORTED_FORMATS`)
and then parsed from its bytes (`t2a.generators.files.mesh_from_bytes`), so a
file that only looks like a mesh is refused before any stage runs. The
client's file name is only shown in messages and read for its extension;
it never becomes a path.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from t2a.errors import MeshError, T2AError

if TYPE_CHECKING:
    from starlette.datastructures import FormData, UploadFile
    from starlette.requests import Request

__all__ = ["DEFAULT_MAX_UPLOAD", "UploadTooLarge", "mesh_upload", "read_form"]

#: The largest mesh upload accepted by default (bytes): 50 MB.
DEFAULT_MAX_UPLOAD = 50 * 1024 * 1024
#: Room in a request body for the form's other fields (bytes).
_FIELDS_ROOM = 256 * 1024


class UploadTooLarge(T2AError):
    """A request body larger than the server accepts."""


def _too_large(limit: int) -> UploadTooLarge:
    return UploadTooLarge(
        f"the upload is larger than {_mb(limit)}, the most this server accepts; reduce the "
        f"mesh (fewer triangles, e.g. with Blender's Decimate) or start t2a serve with a "
        f"larger --max-upload"
    )


def _mb(size: int) -> str:
    return f"{size / (1024 * 1024):.3g} MB"


async def read_form(request: Request, max_upload: int) -> FormData:
    """The form of ``request``, whose files may hold ``max_upload`` bytes in all.

    The caller closes the form (``await form.close()``): its files may be spooled to disk.

    Raises:
        UploadTooLarge: the body is (or says it is) larger.
        T2AError: the body is not a form Starlette can parse.
    """
    from starlette.exceptions import HTTPException
    from starlette.requests import Request as StarletteRequest

    limit = max_upload + _FIELDS_ROOM
    declared = request.headers.get("content-length", "")
    if declared.isdecimal() and int(declared) > limit:
        raise _too_large(max_upload)
    seen = 0
    receive = request.receive

    async def limited() -> Any:
        nonlocal seen
        message = await receive()
        if message["type"] == "http.request":
            seen += len(message.get("body", b""))
            if seen > limit:
                raise _too_large(max_upload)
        return message

    capped = StarletteRequest(request.scope, limited)
    try:
        return await capped.form(max_files=1, max_fields=32, max_part_size=_FIELDS_ROOM)
    except HTTPException as exc:  # the parser's refusal of a malformed or oversized form
        raise T2AError(f"the form could not be read: {exc.detail}; send it again") from None


async def mesh_upload(file: UploadFile | str | None, max_upload: int) -> tuple[str, bytes] | None:
    """The uploaded mesh of a form field: ``(file type, bytes)``, or None when no file was sent.

    Raises:
        MeshError: the file's extension is not a mesh type t2a reads, or its
            contents do not parse as that type (or hold no triangles).
        UploadTooLarge: the file is larger than ``max_upload`` bytes.
    """
    from starlette.concurrency import run_in_threadpool

    from t2a.generators.files import SUPPORTED_FORMATS, mesh_from_bytes

    if file is None or isinstance(file, str) or not file.filename:
        return None
    shown = repr(file.filename[-80:])
    stem, dot, ext = file.filename.rpartition(".")
    file_type = SUPPORTED_FORMATS.get(f".{ext.lower()}") if dot and stem else None
    if file_type is None:
        raise MeshError(
            f"the upload {shown} is not a mesh file t2a reads: give a file ending in "
            f"{', '.join(SUPPORTED_FORMATS)} (convert it, e.g. in Blender, first)"
        )
    data = await file.read(max_upload + 1)
    if len(data) > max_upload:
        raise _too_large(max_upload)
    # parsed once here, so that what is not a mesh is refused before any stage runs
    await run_in_threadpool(mesh_from_bytes, data, file_type, source=f"the upload {shown}")
    return file_type, data
