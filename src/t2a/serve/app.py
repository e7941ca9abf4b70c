"""The web app of `t2a serve`: its routes, and `serve`, which runs it with uvicorn.

Routes (every form is POSTed from the app's own pages; a form from another
site is refused)::

    GET  /                          the runs and the prompt box (and mesh upload)
    POST /runs                      start a run: prompt, cubes, generator, assigner, loads,
                                    check_robot, mesh (a file), up, units
    GET  /runs/{run}                a run: viewer, pictures, panels and their reasons,
                                    checks, files, the feedback box and undo
    POST /runs/{run}/feedback       text, seen (the state the page showed)
    POST /runs/{run}/undo           seen
    GET  /runs/{run}/files/{file}   one of the files t2a wrote in the run
    GET  /jobs/{job}                a job's progress (goes on to the run when done)
    GET  /jobs/{job}/events         the same as server-sent events: ``progress``
                                    (``{"stage", "event", "text", "key"}``: ``key`` names
                                    the line it updates, one per stage),
                                    then ``done`` (``{"url"}``) or ``failed`` (``{"error"}``)

A change that takes less than `QUICK` seconds goes straight to the run's page;
a longer one shows its job's progress first.
"""

from __future__ import annotations

import ipaddress
import json
import warnings
from collections.abc import AsyncIterator, Callable
from pathlib import Path
from typing import Any
from urllib.parse import urlsplit

from t2a.errors import MeshError, T2AError, T2AWarning, one_line

try:
    from starlette.applications import Starlette
    from starlette.concurrency import run_in_threadpool
    from starlette.middleware import Middleware
    from starlette.middleware.trustedhost import TrustedHostMiddleware
    from starlette.requests import Request
    from starlette.responses import (
        FileResponse,
        HTMLResponse,
        RedirectResponse,
        Response,
        StreamingResponse,
    )
    from starlette.routing import Route
except ImportError as exc:  # pragma: no cover - the extra is part of the test setup
    raise T2AError(
        f"t2a serve needs Starlette and uvicorn, which are not installed ({exc.name} is "
        f"missing): pip install 't2a[serve]'"
    ) from exc

from t2a.serve import pages
from t2a.serve.jobs import Job, Jobs, RunBusy
from t2a.serve.runs import (
    DesignCache,
    RunChanged,
    UnknownRun,
    create_run,
    design_digest,
    download_path,
    list_runs,
    new_run_folder,
    revise_run,
    run_files,
    run_folder,
)
from t2a.serve.upload import DEFAULT_MAX_UPLOAD, UploadTooLarge, mesh_upload, read_form

__all__ = ["DEFAULT_PORT", "QUICK", "create_app", "serve"]

#: The port ``t2a serve`` listens on by default.
DEFAULT_PORT = 8765
#: Seconds a POST waits for its job before showing the job's progress page instead.
QUICK = 1.5
#: How often the event stream looks for new progress (s).
_POLL = 0.1
#: Host names a server on a loopback address answers to (DNS rebinding stays out).
_LOOPBACK_NAMES = ("127.0.0.1", "localhost", "::1", "[::1]")


def create_app(
    runs_dir: str | Path,
    *,
    max_upload: int = DEFAULT_MAX_UPLOAD,
    allowed_hosts: tuple[str, ...] | None = None,
) -> Starlette:
    """The app over the run folders in ``runs_dir`` (created when missing).

    Args:
        runs_dir: the folder whose subfolders are the runs (one per conversation).
        max_upload: the largest mesh upload accepted (bytes).
        allowed_hosts: the ``Host`` names the app answers to; None: any.
    """
    site = _Site(Path(runs_dir).resolve(), max_upload)
    routes = [
        Route("/", site.home),
        Route("/runs", site.new_run, methods=["POST"]),
        Route("/runs/{run}", site.run),
        Route("/runs/{run}/feedback", site.feedback, methods=["POST"]),
        Route("/runs/{run}/undo", site.undo, methods=["POST"]),
        Route("/runs/{run}/files/{file:path}", site.download),
        Route("/jobs/{job}", site.job),
        Route("/jobs/{job}/events", site.events),
    ]
    middleware = []
    if allowed_hosts is not None:
        middleware.append(Middleware(TrustedHostMiddleware, allowed_hosts=list(allowed_hosts)))
    app = Starlette(routes=routes, middleware=middleware)
    app.state.site = site
    return app


def serve(
    runs_dir: str | Path,
    *,
    host: str = "127.0.0.1",
    port: int = DEFAULT_PORT,
    max_upload: int = DEFAULT_MAX_UPLOAD,
) -> None:
    """Serve the app on ``host``:``port`` until interrupted.

    On an address other than a loopback one, anyone who can reach it on the
    network can start runs and read them; a `t2a.T2AWarning` says so.
    """
    try:
        import uvicorn
    except ImportError as exc:  # pragma: no cover
        raise T2AError(
            f"t2a serve needs uvicorn, which is not installed: pip install 't2a[serve]' ({exc})"
        ) from exc
    loopback = _is_loopback(host)
    if not loopback:
        warnings.warn(
            f"t2a serve listens on {host}: anyone who can reach this machine on the network "
            f"can start runs, read them and download their files; use --host 127.0.0.1 "
            f"(the default) to keep it to this machine",
            T2AWarning,
            stacklevel=2,
        )
    app = create_app(
        runs_dir, max_upload=max_upload, allowed_hosts=_LOOPBACK_NAMES if loopback else None
    )
    uvicorn.run(app, host=host, port=port, log_level="warning")


def _is_loopback(host: str) -> bool:
    if host == "localhost":
        return True
    try:
        return ipaddress.ip_address(host.strip("[]")).is_loopback
    except ValueError:
        return False


class _Site:
    """The route handlers over one runs folder."""

    def __init__(self, runs_dir: Path, max_upload: int) -> None:
        self.runs_dir = runs_dir
        self.max_upload = max_upload
        self.jobs = Jobs()
        self.designs = DesignCache()
        runs_dir.mkdir(parents=True, exist_ok=True)

    # --- the home page and new runs ------------------------------------------------------
    async def home(self, request: Request) -> Response:
        return HTMLResponse(await run_in_threadpool(self._home_html, {}, None))

    def _home_html(self, form: dict[str, str], error: str | None) -> str:
        from t2a.generators.files import SUPPORTED_FORMATS
        from t2a.plugins import list_backends

        choices = {
            kind: [b.name for b in list_backends(kind) if not b.missing]
            for kind in ("generator", "assigner")
        }
        return pages.home_page(
            list_runs(self.runs_dir),
            choices,
            form=form,
            error=error,
            mesh_types=tuple(SUPPORTED_FORMATS),
            max_upload=self.max_upload,
        )

    async def new_run(self, request: Request) -> Response:
        refused = _foreign(request)
        if refused is not None:
            return refused
        fields: dict[str, str] = {}
        try:
            form = await read_form(request, self.max_upload)
            try:
                fields = {k: v for k, v in form.items() if isinstance(v, str)}
                prompt, options = _run_options(fields)
                mesh = await mesh_upload(form.get("mesh"), self.max_upload)
            finally:
                await form.close()
        except T2AError as exc:
            status = 413 if isinstance(exc, UploadTooLarge) else 400
            html = await run_in_threadpool(self._home_html, fields, one_line(exc))
            return HTMLResponse(html, status_code=status)
        drop = ("up", "units") if mesh is None else ("generator",)  # what has no effect
        options = {k: v for k, v in options.items() if k not in drop}
        folder = new_run_folder(self.runs_dir, prompt)
        job = self.jobs.start(
            folder.name,
            "new run",
            lambda job: self.designs.put(
                folder, create_run(folder, prompt, options, job, mesh=mesh)
            ),
        )

        def on_failure(job: Job) -> Response:
            return HTMLResponse(self._home_html(fields, job.error), status_code=400)

        return await self._after(job, on_failure)

    # --- a run ---------------------------------------------------------------------------
    async def run(self, request: Request) -> Response:
        return await run_in_threadpool(self._run_response, request.path_params["run"], None, 200)

    def _run_response(self, name: str, error: str | None, status: int, typed: str = "") -> Response:
        """The page of run ``name``; ``error`` says why the change ``typed`` was refused."""
        from t2a.view import viewer_html

        running = self.jobs.running(name)
        try:
            folder = run_folder(self.runs_dir, name)
        except UnknownRun as exc:
            if running is not None:  # a new run, not saved yet
                return RedirectResponse(pages.job_url(running), status_code=303)
            return _error("no such run", exc, 404)
        try:
            design, busy = self.designs.get(folder)
        except RunBusy as exc:
            return _error("this run is busy", exc, 409, back=pages.run_url(name))
        except T2AError as exc:
            return _error("this run cannot be read", exc, 500)
        note, link = None, None
        if running is not None:
            note = f"this run is busy: {running.kind} is running; this page reloads when it is done"
            link = pages.job_url(running)
        elif busy:
            note = "this run is busy: another t2a process is writing it; this page reloads"
        html = pages.run_page(
            name,
            design,
            viewer=viewer_html(design),
            files=run_files(folder),
            version=design_digest(design) or "",
            busy=note,
            busy_url=link,
            error=error,
            typed=typed,
        )
        return HTMLResponse(html, status_code=status)

    async def feedback(self, request: Request) -> Response:
        return await self._revise(request, "feedback")

    async def undo(self, request: Request) -> Response:
        return await self._revise(request, "undo")

    async def _revise(self, request: Request, kind: str) -> Response:
        refused = _foreign(request)
        if refused is not None:
            return refused
        name, text = request.path_params["run"], ""
        try:
            folder = run_folder(self.runs_dir, name)
            form = await read_form(request, 0)
            await form.close()
            seen = str(form.get("seen") or "") or None
            text = str(form.get("text") or "")
            if kind == "feedback":
                from t2a._text import clean_request

                text = clean_request(text)  # an empty request is refused at once
            job = self.jobs.start(
                name, kind, lambda job: self._revised(folder, seen, job, kind, text)
            )
        except UnknownRun as exc:
            return _error("no such run", exc, 404)
        except RunBusy as exc:
            return await run_in_threadpool(self._run_response, name, one_line(exc), 409, text)
        except T2AError as exc:
            return await run_in_threadpool(self._run_response, name, one_line(exc), 400, text)

        def on_failure(job: Job) -> Response:
            busy = job.error_type is not None and issubclass(job.error_type, (RunBusy, RunChanged))
            return self._run_response(name, job.error, 409 if busy else 400, text)

        return await self._after(job, on_failure)

    def _revised(self, folder: Path, seen: str | None, job: Job, kind: str, text: str) -> None:
        if kind == "feedback":
            design = revise_run(
                folder, seen, job, lambda d: d.feedback(text, progress=job.progress)
            )
        else:
            design = revise_run(folder, seen, job, lambda d: d.undo(progress=job.progress))
        self.designs.put(folder, design)

    async def download(self, request: Request) -> Response:
        try:
            folder = run_folder(self.runs_dir, request.path_params["run"])
            path = download_path(folder, request.path_params["file"])
        except UnknownRun as exc:
            return _error("no such file", exc, 404)
        inline = path.suffix in (".png", ".html")
        return FileResponse(
            path,
            filename=path.name,
            content_disposition_type="inline" if inline else "attachment",
            headers={"X-Content-Type-Options": "nosniff", "Cache-Control": "no-cache"},
        )

    # --- jobs ----------------------------------------------------------------------------
    async def _after(self, job: Job, on_failure: Callable[[Job], Response]) -> Response:
        """The response to a POST that started ``job``: its run when it is done within
        `QUICK` s, ``on_failure(job)`` when it failed as quickly, else its progress page."""
        await run_in_threadpool(job.wait, QUICK)
        if job.state == "done":
            return RedirectResponse(pages.run_url(job.run), status_code=303)
        if job.state == "failed":
            return await run_in_threadpool(on_failure, job)
        return RedirectResponse(pages.job_url(job), status_code=303)

    def _job(self, request: Request) -> Job | None:
        return self.jobs.get(request.path_params["job"])

    async def job(self, request: Request) -> Response:
        job = self._job(request)
        if job is None:
            return _unknown_job()
        if job.state == "done":
            return RedirectResponse(pages.run_url(job.run), status_code=303)
        events = job.events()
        back = pages.run_url(job.run) if self._exists(job.run) else "/"
        url = f"{pages.job_url(job)}/events?since={len(events)}"
        return HTMLResponse(pages.job_page(job, events, back=back, events_url=url))

    def _exists(self, run: str) -> bool:
        try:
            run_folder(self.runs_dir, run)
        except UnknownRun:
            return False
        return True

    async def events(self, request: Request) -> Response:
        job = self._job(request)
        if job is None:
            return _unknown_job()
        since = _since(request)
        return StreamingResponse(
            _event_stream(job, since),
            media_type="text/event-stream",
            headers={"Cache-Control": "no-cache", "X-Accel-Buffering": "no"},
        )


async def _event_stream(job: Job, since: int) -> AsyncIterator[str]:
    """The server-sent events of ``job`` from progress number ``since`` on, until it ends."""
    import anyio

    i = since
    while True:
        finished = job.finished  # read before the events, so none is missed
        for p in job.events(i):
            data = {"stage": p.stage, "event": p.event, "text": p.text, "key": p.key}
            yield f"id: {i}\nevent: progress\ndata: {json.dumps(data)}\n\n"
            i += 1
        if finished:
            break
        await anyio.sleep(_POLL)
    if job.state == "done":
        yield f"event: done\ndata: {json.dumps({'url': pages.run_url(job.run)})}\n\n"
    else:
        yield f"event: failed\ndata: {json.dumps({'error': job.error})}\n\n"


def _since(request: Request) -> int:
    """The first progress number a client wants: ``?since=N``, or after its Last-Event-ID."""
    last = request.headers.get("last-event-id", "")
    if last.isdecimal():
        return int(last) + 1
    since = request.query_params.get("since", "")
    return int(since) if since.isdecimal() else 0


def _run_options(fields: dict[str, str]) -> tuple[str, dict[str, Any]]:
    """The cleaned prompt and the `t2a.DesignOptions` fields of the new-run form.

    Raises:
        PromptError: the prompt is empty or not text.
        T2AError: a field has a value the form does not offer.
    """
    from t2a._text import clean_prompt

    prompt = clean_prompt(fields.get("prompt", ""))
    options: dict[str, Any] = {
        "generator": fields.get("generator") or "parametric",
        "assigner": fields.get("assigner") or "heuristic",
        "check_robot": fields.get("check_robot") == "on",
    }
    loads = fields.get("loads") or "use"
    if loads not in ("use", "none"):
        raise T2AError(f"loads must be 'use' or 'none', not {loads!r}")
    options["loads"] = loads
    cubes = fields.get("cubes", "").strip()
    if cubes:
        if not cubes.isdecimal() or int(cubes) < 1:
            raise T2AError(f"cubes across must be a whole number of at least 1, not {cubes!r}")
        options["cubes"] = int(cubes)
    for key, allowed in (("up", pages.UP_AXES), ("units", pages.UNITS)):
        value = fields.get(key, "")
        if value not in allowed:
            raise MeshError(
                f"{key} must be one of {', '.join(a for a in allowed if a)}, not {value!r}"
            )
        if value:
            options[key] = value
    return prompt, options


def _foreign(request: Request) -> Response | None:
    """A refusal of a form sent from another site's page (its ``Origin`` is not ours)."""
    origin = request.headers.get("origin")
    if origin is None or urlsplit(origin).netloc == request.headers.get("host"):
        return None
    return HTMLResponse(
        pages.error_page(
            "refused",
            f"this form came from {origin}, not from this app's own pages; t2a serve only "
            f"takes forms from its own pages: open it at http://{request.headers.get('host')}/",
        ),
        status_code=403,
    )


def _error(title: str, exc: BaseException, status: int, *, back: str = "/") -> Response:
    return HTMLResponse(pages.error_page(title, one_line(exc), back=back), status_code=status)


def _unknown_job() -> Response:
    message = (
        "this job is not known to this server (it finished long ago, or the server was "
        "restarted); the home page lists the runs"
    )
    return HTMLResponse(pages.error_page("no such job", message), status_code=404)
