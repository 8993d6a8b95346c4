"""Exclusive use of a folder: two runs writing into one output folder or cell store would do the
work twice and race on each other's files, so the second one is refused at once, naming the
first (its pid, command and start time).

The lock is an advisory ``flock`` on the folder itself, held while the process lives: the kernel
drops it when the process ends however it ends (SIGKILL included), so no stale lock is ever left
to remove by hand. Beside it, ``.flexgait-lock`` says who holds it, for the message only. Where
``fcntl`` does not exist (Windows) folders are not locked.
"""

from __future__ import annotations

import atexit
import datetime
import os
import sys

__all__ = ["FolderLock", "FolderInUse", "LOCK_INFO"]

LOCK_INFO = ".flexgait-lock"


class FolderInUse(RuntimeError):
    """Another process holds the folder (its pid, command and start in the message)."""


_HELD: dict = {}  # realpath -> FolderLock held by this process (a lock is re-entrant per process)


class FolderLock:
    """Holds ``folder`` (created if missing) for this process until release() or exit;
    FolderInUse if another process holds it. Taking a folder this process holds already is
    allowed (reproduce holds its folder while each step's store holds its own)."""

    def __init__(self, folder, what: str = ""):
        self.folder = os.fspath(folder)
        os.makedirs(self.folder, exist_ok=True)
        self.key = os.path.realpath(self.folder)
        self.fd = None
        if self.key in _HELD:
            return
        try:
            import fcntl
        except ModuleNotFoundError:  # pragma: no cover - Windows
            return
        fd = os.open(self.folder, os.O_RDONLY)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            os.close(fd)
            raise FolderInUse(f"{self.folder} is in use by another flexgait run ({_holder(self.folder)}); wait for "
                              "it to finish or choose another output folder") from None
        self.fd = fd
        _HELD[self.key] = self
        info = os.path.join(self.folder, LOCK_INFO)
        try:
            with open(info, "w") as fh:
                fh.write(f"pid {os.getpid()}, {what or ' '.join(sys.argv) or 'python'}, since "
                         f"{datetime.datetime.now().strftime('%Y-%m-%d %H:%M:%S')}\n")
        except OSError:
            pass
        atexit.register(self.release)

    def release(self) -> None:
        if self.fd is None:
            return
        try:
            os.remove(os.path.join(self.folder, LOCK_INFO))
        except OSError:
            pass
        os.close(self.fd)  # closing the descriptor drops the flock
        self.fd = None
        _HELD.pop(self.key, None)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.release()
        return False


def _holder(folder: str) -> str:
    try:
        with open(os.path.join(folder, LOCK_INFO)) as fh:
            return fh.read().strip() or "holder unknown"
    except OSError:
        return "holder unknown"
