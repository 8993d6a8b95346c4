"""TOML files (body parameters, study files): one reader, with the backport on Python < 3.11."""

from __future__ import annotations

try:
    import tomllib
except ModuleNotFoundError:  # Python 3.9 and 3.10: the same parser as the backport (pyproject.toml's tomli)
    import tomli as tomllib  # type: ignore[no-redef]

__all__ = ["tomllib", "read", "loads"]


def read(path: str) -> dict:
    """The TOML file ``path`` as a dict; ValueError naming the file if it is not valid TOML. The
    file is UTF-8, with or without a byte-order mark (as some editors write one)."""
    with open(path, "rb") as fh:
        data = fh.read()
    try:
        return tomllib.loads(data.decode("utf-8-sig"))
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as err:
        raise ValueError(f"{path}: not valid TOML: {err}") from None


def loads(text: str) -> dict:
    """TOML text as a dict (tomllib.TOMLDecodeError if it is not TOML)."""
    return tomllib.loads(text)
