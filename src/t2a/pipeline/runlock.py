"""One writer at a time on a run folder, across processes and threads.

`lock_run` takes an exclusive lock on a run folder for as long as its block
runs. The lock is a file beside the folder, ``.NAME.t2a-lock``, locked with
``flock`` and holding the holder's pid: the kernel drops the lock of a process
that dies, so a lock left by a killed run is stale and taken over at once (the
pid in the file is only for the message). The file is removed on release.

A second process that wants the folder waits (``timeout`` seconds, then a
`RunFolderError` naming the holder's pid); the thread that holds the lock may
take it again (saving inside a locked feedback), other threads wait like other
processes. The lock protects writers from each other; readers need none, since
a save replaces the folder whole.
"""

from __future__ import annotations

import fcntl
import os
import threading
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path

from t2a._files import current_umask
from t2a.errors import RunFolderError

__all__ = ["DEFAULT_TIMEOUT", "lock_path", "lock_run"]

#: Seconds a writer waits for another to finish with a run folder.
DEFAULT_TIMEOUT = 300.0
_POLL = 0.05


@dataclass
class _Hold:
    """This process's hold on one folder's lock."""

    thread_lock: threading.RLock = field(default_factory=threading.RLock)
    depth: int = 0
    fd: int | None = None


_holds: dict[Path, _Hold] = {}
_holds_lock = threading.Lock()


def lock_path(folder: Path) -> Path:
    """The lock file of ``folder``: ``.NAME.t2a-lock`` beside it."""
    folder = Path(folder).resolve()
    return folder.parent / f".{folder.name}.t2a-lock"


@contextmanager
def lock_run(
    folder: str | os.PathLike[str],
    *,
    timeout: float = DEFAULT_TIMEOUT,
    on_wait: Callable[[int | None], None] | None = None,
) -> Iterator[None]:
    """Hold the lock of run folder ``folder`` for the block.

    Args:
        folder: the run folder (it need not exist yet; its parent is created).
        timeout: seconds to wait for another holder before giving up.
        on_wait: called once with the holder's pid (None if unknown) when the
            lock is busy, e.g. to tell a person why nothing happens.

    Raises:
        RunFolderError: another process or thread held the lock for ``timeout`` s.
    """
    path = lock_path(Path(folder))
    with _holds_lock:
        hold = _holds.setdefault(path, _Hold())
    deadline = time.monotonic() + timeout
    if not hold.thread_lock.acquire(timeout=max(timeout, 0.0)):
        raise _busy(path, None, timeout)
    try:
        if hold.depth == 0:
            hold.fd = _acquire(path, deadline, timeout, on_wait)
        hold.depth += 1
        try:
            yield
        finally:
            hold.depth -= 1
            if hold.depth == 0 and hold.fd is not None:
                _release(path, hold.fd)
                hold.fd = None
    finally:
        hold.thread_lock.release()


def _acquire(
    path: Path, deadline: float, timeout: float, on_wait: Callable[[int | None], None] | None
) -> int:
    path.parent.mkdir(parents=True, exist_ok=True)
    told = False
    while True:
        fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o666 & ~current_umask())
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = _holder(fd)
            os.close(fd)
            if time.monotonic() >= deadline:
                raise _busy(path, holder, timeout) from None
            if not told and on_wait is not None:
                on_wait(holder)
                told = True
            time.sleep(_POLL)
            continue
        if _same_file(fd, path):  # not a file the last holder removed on release
            os.ftruncate(fd, 0)
            os.write(fd, f"{os.getpid()}\n".encode("ascii"))
            return fd
        os.close(fd)


def _release(path: Path, fd: int) -> None:
    try:
        path.unlink(missing_ok=True)
    finally:
        fcntl.flock(fd, fcntl.LOCK_UN)
        os.close(fd)


def _same_file(fd: int, path: Path) -> bool:
    try:
        on_disk = os.stat(path)
    except FileNotFoundError:
        return False
    held = os.fstat(fd)
    return (held.st_dev, held.st_ino) == (on_disk.st_dev, on_disk.st_ino)


def _holder(fd: int) -> int | None:
    try:
        return int(os.pread(fd, 32, 0).decode("ascii").strip())
    except (OSError, ValueError, UnicodeDecodeError):
        return None


def _busy(path: Path, holder: int | None, timeout: float) -> RunFolderError:
    folder = path.parent / path.name[1 : -len(".t2a-lock")]
    who = f"t2a process {holder}" if holder else "another t2a process"
    return RunFolderError(
        f"{folder} is being written by {who} and stayed busy for {timeout:.0f} s; "
        f"wait for it to finish and try again"
    )
