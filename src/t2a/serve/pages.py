"""The HTML pages of `t2a serve`: the runs and a prompt box, a run, a job's progress.

Every text that comes from a person or a run (a prompt, a feedback request, a
file or run name, a message) is escaped with `html.escape` where it is put into
the page, and every URL part is quoted; the only HTML taken as it is is the
viewer's fragment (`t2a.view.viewer_html`). Scripts read their data from
``data-`` attributes and write with ``textContent``, never ``innerHTML``.
"""

from __future__ import annotations

import html
import time
from collections.abc import Iterable, Mapping, Sequence
from typing import TYPE_CHECKING, Any
from urllib.parse import quote

if TYPE_CHECKING:
    from t2a.pipeline.design import Design
    from t2a.serve.jobs import Job, Progress
    from t2a.serve.runs import RunInfo

__all__ = ["error_page", "home_page", "job_page", "job_url", "run_page", "run_url"]

_CSS = """
body{font-family:system-ui,-apple-system,'Segoe UI',sans-serif;margin:1.5rem auto;max-width:90rem;
color:#222;padding:0 1rem}
a{color:#1a5fb4} h1{font-size:1.5rem;margin:.2rem 0} h2{font-size:1.15rem;margin-top:1.8rem;
border-bottom:1px solid #ddd;padding-bottom:.2rem}
header{display:flex;gap:1rem;align-items:baseline} header a{text-decoration:none;font-weight:600}
form.box{display:grid;gap:.6rem;background:#f7f7f9;padding:1rem;border-radius:.5rem}
textarea{width:100%;font:inherit;padding:.4rem;box-sizing:border-box}
.row{display:flex;flex-wrap:wrap;gap:1rem;align-items:center} label{font-size:.9rem}
button{font:inherit;padding:.35rem 1rem;cursor:pointer} button:disabled{cursor:default}
table{border-collapse:collapse;margin:.5rem 0} td,th{border:1px solid #ddd;padding:.25rem .6rem;
text-align:left;vertical-align:top} th{background:#f6f6f6}
.pics{display:flex;flex-wrap:wrap;gap:1rem} figure{margin:0;flex:0 1 14rem}
figure img{width:100%;border:1px solid #eee} figcaption{font-size:.85rem;color:#666}
.ok{color:#176d2c;font-weight:600} .bad{color:#b3261e;font-weight:600} .muted{color:#777}
.note{background:#fff4d6;border:1px solid #e8c76a;padding:.5rem .8rem;border-radius:.4rem}
.error{background:#fde7e6;border:1px solid #e6a19b;padding:.5rem .8rem;border-radius:.4rem}
pre{white-space:pre-wrap;background:#f4f4f4;padding:.5rem}
.run{display:grid;grid-template-columns:minmax(0,3fr) minmax(18rem,2fr);gap:1.5rem}
.run h2:first-child{margin-top:0} #notes{font-size:.9rem}
@media (max-width:60rem){.run{grid-template-columns:minmax(0,1fr)}}
"""

_JOB_SCRIPT = """
(() => {
  const page = document.getElementById('job');
  const list = document.getElementById('progress');
  const status = document.getElementById('status');
  const line = (key) => {
    let li = list.querySelector(`li[data-key="${CSS.escape(key)}"]`);
    if (!li) {
      li = document.createElement('li');
      li.dataset.key = key;
      list.appendChild(li);
    }
    return li;
  };
  const source = new EventSource(page.dataset.events);
  source.addEventListener('progress', (e) => {
    const p = JSON.parse(e.data);
    const li = line(p.key);
    li.textContent = p.text;
    li.className = p.event === 'done' ? 'muted' : '';
  });
  source.addEventListener('done', (e) => {
    source.close();
    status.textContent = 'done; opening the run...';
    location.assign(JSON.parse(e.data).url);
  });
  source.addEventListener('failed', (e) => {
    source.close();
    status.textContent = JSON.parse(e.data).error;
    status.className = 'error';
  });
})();
"""

#: The up axes and units a mesh upload may declare ("" is the file's own).
UP_AXES = ("", "+z", "+y", "+x", "-z", "-y", "-x")
UNITS = ("", "m", "cm", "mm", "inch")


def _e(value: Any) -> str:
    return html.escape(str(value))


def run_url(name: str) -> str:
    """The URL path of run ``name``."""
    return f"/runs/{quote(name, safe='')}"


def job_url(job: Job) -> str:
    """The URL path of ``job``'s progress page."""
    return f"/jobs/{quote(job.id, safe='')}"


def _when(seconds: float) -> str:
    return time.strftime("%Y-%m-%d %H:%M", time.localtime(seconds))


def _layout(title: str, body: str, *, head: str = "") -> str:
    return (
        "<!doctype html><html lang='en'><head><meta charset='utf-8'>"
        "<meta name='viewport' content='width=device-width,initial-scale=1'>"
        f"<title>{_e(title)} · t2a</title><style>{_CSS}</style>{head}</head><body>"
        "<header><a href='/'>t2a</a><span class='muted'>text to robotic assembly</span></header>"
        f"{body}</body></html>"
    )


def _verdict(flag: bool | None, yes: str, no: str, unknown: str = "not checked") -> str:
    if flag is None:
        return f"<span class='muted'>{_e(unknown)}</span>"
    return f"<span class='ok'>{_e(yes)}</span>" if flag else f"<span class='bad'>{_e(no)}</span>"


def _select(name: str, options: Iterable[str], chosen: str, shown: Mapping[str, str]) -> str:
    items = "".join(
        f"<option value='{_e(o)}'{' selected' if o == chosen else ''}>"
        f"{_e(shown.get(o, o))}</option>"
        for o in options
    )
    return f"<select name='{_e(name)}' id='{_e(name)}'>{items}</select>"


def _error(message: str | None) -> str:
    return "" if not message else f"<p class='error' role='alert' id='error'>{_e(message)}</p>"


def home_page(
    runs: Sequence[RunInfo],
    choices: Mapping[str, Sequence[str]],
    *,
    form: Mapping[str, str] | None = None,
    error: str | None = None,
    mesh_types: Sequence[str] = (),
    max_upload: int = 0,
) -> str:
    """The runs of the runs folder, newest first, and the form that starts a new one.

    Args:
        runs: the run folders (`t2a.serve.runs.list_runs`).
        choices: the installed ``generator`` and ``assigner`` names.
        form: the values sent last (kept when a form is refused).
        error: why the last form was refused.
        mesh_types: the file extensions an upload may have (``.stl``, ...).
        max_upload: the largest upload accepted (bytes).
    """
    f = dict(form or {})
    rows = "".join(
        f"<tr><td><a href='{_e(run_url(r.name))}'>{_e(r.prompt)}</a>"
        f"<div class='muted'>{_e(r.name)}</div></td><td>{_e(_when(r.modified))}</td>"
        f"<td>{r.revision}</td><td>{_verdict(r.stable, 'stands', 'falls', 'unknown')}</td>"
        f"<td>{_verdict(r.feasible, 'buildable', 'not buildable')}</td></tr>"
        for r in runs
    )
    listing = (
        "<table id='runs'><tr><th>prompt</th><th>saved</th><th>revision</th><th>stability</th>"
        f"<th>robot check</th></tr>{rows}</table>"
        if runs
        else "<p class='muted' id='runs'>No runs yet: describe an object above.</p>"
    )
    generator = _select(
        "generator", choices.get("generator", ()), f.get("generator", "parametric"), {}
    )
    assigner = _select("assigner", choices.get("assigner", ()), f.get("assigner", "heuristic"), {})
    loads = _select(
        "loads",
        ("use", "none"),
        f.get("loads", "use"),
        {"use": "the loads of its use", "none": "its weight only"},
    )
    up = _select("up", UP_AXES, f.get("up", ""), {"": "as in the file"})
    units = _select("units", UNITS, f.get("units", ""), {"": "as in the file"})
    checked = " checked" if f.get("check_robot", "on") == "on" else ""
    body = f"""
<h1>What shall the robot build?</h1>
{_error(error)}
<form class='box' method='post' action='/runs' enctype='multipart/form-data' id='new-run'>
<textarea name='prompt' id='prompt' rows='2' required
 placeholder='make me a chair'>{_e(f.get("prompt", ""))}</textarea>
<div class='row'>
<label>cubes across <input type='number' name='cubes' id='cubes' min='1' max='60'
 value='{_e(f.get("cubes", ""))}' placeholder='as fit, ≤ 10' style='width:7rem'></label>
<label>generator {generator}</label><label>assigner {assigner}</label>
<label>loads {loads}</label>
<label><input type='checkbox' name='check_robot' id='check_robot'{checked}> robot check</label>
</div>
<div class='row'>
<label>or a mesh <input type='file' name='mesh' id='mesh'
 accept='{_e(",".join(mesh_types))}'></label>
<label>up {up}</label><label>units {units}</label>
<span class='muted'>{_e(", ".join(mesh_types))}, at most {max_upload / 2**20:.0f} MB;
the prompt then says what it is</span>
</div>
<div><button type='submit' id='build'>Build it</button></div>
</form>
<h2>Runs</h2>
{listing}
"""
    return _layout("t2a", body)


def _assignment(design: Design) -> str:
    a = design.assignment
    by = a.method + (f" ({a.provider}, {a.model})" if a.provider else "")
    labels = ", ".join(map(str, a.labels)) or "none"
    parts = ", ".join(a.parts) or "no parts"
    notes = "".join(f"<li>{_e(n)}</li>" for n in a.notes)
    history = "".join(
        f"<tr><td>{r.revision}</td><td>{_e(r.feedback or '(the first assignment)')}</td>"
        f"<td>{_e(', '.join(map(str, r.labels)) or 'none')}</td></tr>"
        for r in design.history.revisions
    )
    return (
        f"<p id='panel-labels'>Panels on labels <b>{_e(labels)}</b> ({_e(parts)}), "
        f"by {_e(by)}, revision {a.revision}.</p>"
        f"<ul id='notes'>{notes}</ul>"
        "<table id='history'><tr><th>revision</th><th>request</th><th>panels on labels</th></tr>"
        f"{history}</table>"
    )


def _checks(design: Design) -> str:
    out = []
    s = design.stability
    if s is not None:
        out.append(
            f"<p id='stability'>{_verdict(s.stable, 'stands', 'falls')}: {_e(s.message)}</p>"
        )
        cases = "".join(
            f"<li>{_verdict(c.stable, 'holds', 'fails')}: {_e(c.message)}</li>"
            for c in s.load_cases
        )
        notes = "".join(f"<li class='muted'>{_e(n)}</li>" for n in s.load_notes)
        if cases or notes:
            out.append(f"<ul id='load-cases'>{cases}{notes}</ul>")
    f = design.feasibility
    if f is None:
        out.append(
            "<p id='robot'><span class='muted'>robot check: not run</span> (this run was made "
            "without it: start a run with <i>robot check</i> ticked, or <code>t2a run</code> "
            "without <code>--no-check</code>)</p>"
        )
    else:
        out.append(
            f"<p id='robot'>robot check: {_verdict(bool(f.ok), 'buildable', 'not buildable')}"
            f"</p><pre>{_e(f.summary())}</pre>"
        )
    return "".join(out)


def _pictures(name: str, files: Sequence[tuple[str, int]], version: str) -> str:
    names = [n for n, _ in files]
    labeled = [n for n in names if n.startswith("labels_")]
    shown = [n for n in ("view.png", *labeled, "assembly.png") if n in names]
    captions = {"view.png": "shaded view", "assembly.png": "the assembly: cubes and panels"}
    figs = "".join(
        f"<figure><img src='{_e(_file_url(name, n))}?v={_e(version)}' alt='{_e(n)}' "
        f"loading='lazy'><figcaption>"
        f"{_e(captions.get(n, 'labeled faces, ' + n[:-4].split('_', 2)[-1]))}"
        "</figcaption></figure>"
        for n in shown
    )
    return f"<div class='pics' id='pictures'>{figs}</div>"


def _file_url(run: str, file: str) -> str:
    return f"{run_url(run)}/files/{quote(file, safe='')}"


def run_page(
    name: str,
    design: Design,
    *,
    viewer: str,
    files: Sequence[tuple[str, int]],
    version: str,
    busy: str | None = None,
    busy_url: str | None = None,
    error: str | None = None,
    typed: str = "",
) -> str:
    """The page of run ``name``: the viewer, the conversation, the checks, the files.

    Args:
        name: the run folder's name.
        design: the run as loaded.
        viewer: the viewer's HTML fragment (`t2a.view.viewer_html`), inserted as it is.
        files: the run's files (name, bytes), offered for download.
        version: the state of the run shown (the sha256 of its ``design.json``);
            a change sent from this page is refused if the run is no longer in it.
        busy: why the run cannot be changed now (another writer), or None.
        busy_url: the progress page of the job that keeps it busy, if it is this server's.
        error: why the last change was refused, or None.
        typed: the request that was refused, put back into the feedback box.
    """
    can_undo = design.history.can_undo and busy is None
    off = "" if busy is None else " disabled"
    links = "".join(
        f"<li><a href='{_e(_file_url(name, n))}' download>{_e(n)}</a> "
        f"<span class='muted'>{size / 1024:.1f} KB</span></li>"
        for n, size in files
    )
    more = "" if busy_url is None else f" <a href='{_e(busy_url)}'>its progress</a>"
    note = "" if busy is None else f"<p class='note' id='busy'>{_e(busy)}{more}</p>"
    head = "" if busy is None else "<meta http-equiv='refresh' content='3'>"
    body = f"""
<h1 id='prompt'>{_e(design.prompt)}</h1>
<p class='muted'>run {_e(name)} · {design.grid.count if design.grid else 0} cubes ·
<a href='{_e(_file_url(name, "report.html"))}'>report</a></p>
{note}{_error(error)}
<div class='run'><div id='viewer'>{viewer}</div><div>
<h2>Talk to it</h2>
<form class='box' method='post' action='{_e(run_url(name))}/feedback' id='feedback-form'>
<input type='hidden' name='seen' value='{_e(version)}'>
<textarea name='text' id='feedback' rows='2' required
 placeholder='e.g. no panels on the backrest'>{_e(typed)}</textarea>
<div class='row'><button type='submit' id='send'{off}>Send</button></div>
</form>
<form method='post' action='{_e(run_url(name))}/undo' id='undo-form' style='margin-top:.5rem'>
<input type='hidden' name='seen' value='{_e(version)}'>
<button type='submit' id='undo'{"" if can_undo else " disabled"}>Undo the last change</button>
</form>
<h2>Panels</h2>
{_assignment(design)}
</div></div>
<h2>Pictures</h2>
{_pictures(name, files, version[:12])}
<h2>Checks</h2>
{_checks(design)}
<h2>Files</h2>
<ul id='files'>{links}</ul>
"""
    return _layout(design.prompt, body, head=head)


def job_page(job: Job, events: Sequence[Progress], *, back: str, events_url: str) -> str:
    """The progress of ``job``: a line per stage with its latest report, live
    (server-sent events) after ``events``.

    Without scripts the page reloads itself every 2 s until the job is over.

    Args:
        job: the job.
        events: its progress so far.
        back: where the person goes when it is done (the run) or failed.
        events_url: the event stream of the progress after ``events``.
    """
    lines: dict[str, Progress] = {}
    for p in events:  # one line per stage, showing its latest report
        lines[p.key] = p
    items = "".join(
        f"<li data-key='{_e(k)}'{' class=muted' if p.event == 'done' else ''}>{_e(p.text)}</li>"
        for k, p in lines.items()
    )
    if job.state == "failed":
        status = f"<p class='error' id='status' role='alert'>{_e(job.error)}</p>"
    else:
        status = f"<p id='status'>{_e(job.state)}...</p>"
    head = "" if job.finished else "<noscript><meta http-equiv='refresh' content='2'></noscript>"
    script = "" if job.finished else f"<script>{_JOB_SCRIPT}</script>"
    body = f"""
<main id='job' data-events='{_e(events_url)}'>
<h1>{_e(job.kind)}: {_e(job.run)}</h1>
<ol id='progress'>{items}</ol>
{status}
<p><a href='{_e(back)}'>back</a></p>
</main>{script}
"""
    return _layout(f"{job.kind}: {job.run}", body, head=head)


def error_page(title: str, message: str, *, back: str = "/") -> str:
    """A page that says what was wrong and links back."""
    body = f"<h1>{_e(title)}</h1>{_error(message)}<p><a href='{_e(back)}'>back</a></p>"
    return _layout(title, body)
