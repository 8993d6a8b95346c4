"""The command line's one error rule: an input that cannot be used is an ``InputError``, printed
as ``flexgait COMMAND: error: ...`` with exit code 2 (argparse's own errors too); a computation
that fails exits 1; an interrupt 130. The checks of output paths raise it before any work."""

from __future__ import annotations

import os

__all__ = ["InputError", "check_writable_dir", "check_writable_file", "check_file"]


class InputError(ValueError):
    """A command-line input that cannot be used; the command prints it and exits with 2."""


def check_writable_dir(path: str, option: str) -> None:
    """Creates the folder ``path`` if needed; InputError naming ``option`` if it cannot be written."""
    try:
        os.makedirs(path, exist_ok=True)
    except OSError as err:
        raise InputError(f"{option}: cannot create the folder {path!r}: {err.strerror}") from None
    if not os.access(path, os.W_OK | os.X_OK):
        raise InputError(f"{option}: the folder {path!r} is not writable")


def check_writable_file(path: str, option: str) -> None:
    """InputError naming ``option`` unless a file can be written at ``path`` (not created here)."""
    folder = os.path.dirname(os.path.abspath(path))
    if os.path.isdir(path):
        raise InputError(f"{option}: {path!r} is a folder")
    if not os.path.isdir(folder):
        raise InputError(f"{option}: the folder of {path!r} does not exist")
    if not os.access(folder, os.W_OK | os.X_OK) or (os.path.exists(path) and not os.access(path, os.W_OK)):
        raise InputError(f"{option}: cannot write {path!r}")


def check_file(path: str | None, option: str) -> None:
    if path is not None and not os.path.isfile(path):
        raise InputError(f"{option}: file not found: {path!r}")
