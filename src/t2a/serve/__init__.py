"""`t2a serve`: the conversation in a browser, over a folder of run folders.

A local web app (Starlette, served by uvicorn; the ``serve`` extra:
``pip install 't2a[serve]'``): a prompt box and a mesh upload start a run, a run's
page shows the interactive viewer (`t2a.view`), the labeled pictures, the
panels with their reasons, the stability and robot checks and the run's files,
and takes feedback and undo. Each conversation is a run folder in the runs
folder, written by the library (`t2a.Design.save`), so the command line
continues what the browser started. One module per job:

- `t2a.serve.app`: the routes and `serve`;
- `t2a.serve.pages`: the HTML (everything from a person or a run escaped);
- `t2a.serve.jobs`: the long work in worker threads, and its progress;
- `t2a.serve.runs`: the runs folder: listing, names from the browser, the writes;
- `t2a.serve.upload`: size-limited forms and checked mesh uploads.

Importing this package loads nothing; `create_app` and `serve` load Starlette.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from t2a._lazy import lazy_exports

if TYPE_CHECKING:
    from t2a.serve.app import create_app, serve

__all__ = ["create_app", "serve"]

__getattr__, __dir__ = lazy_exports(
    __name__, {"create_app": "t2a.serve.app", "serve": "t2a.serve.app"}
)
