"""Argument checks of the Python layer: one module, one exception policy.

A value of the wrong *type* (a string for a number, a float for a count, a bool anywhere but a
flag) raises ``TypeError``; a value of the right type that breaks the rule (non-finite, out of
range, wrong shape) raises ``ValueError``. Every message names the argument. The C++ core checks
its own inputs the same way (std::invalid_argument becomes ValueError).
"""

from __future__ import annotations

import os

import numpy as np

__all__ = ["file_path", "count", "number", "complex_number", "flag", "choice", "choices", "instance", "finite", "vector", "grid", "float_array", "states",
           "matrix18", "is_number", "MAX_GAIN", "gain", "gains", "gain_path", "phase"]

_REAL_TYPES = (int, float, np.integer, np.floating)

# The largest gain accepted anywhere (P in N m/rad, D in N m s/rad, P+ and D+ of the intermittent
# controllers, every axis of a map or a locus): about 670 times the paper's stiffest gain (1500).
# Up to it the closed loop's joint modes stay within what the integrators resolve (the floquet
# command's monodromy at P = 1e6 takes about 12 s); far above it they do not, and the failures are
# the solver's own (CV_TOO_MUCH_WORK at P = 1e10, CV_BAD_T at 1e300, CV_REPTD_RHSFUNC_ERR at
# D = 1e308, a NaN monodromy for LCC at P+ = 1e300). One rule: gain() below, and cli.study's keys.
MAX_GAIN = 1e6


def is_number(v) -> bool:
    """A real number that is not a bool (True is an int to Python, never a gain to us)."""
    return isinstance(v, _REAL_TYPES) and not isinstance(v, (bool, np.bool_))


def file_path(path, name: str = "path") -> str:
    """os.fspath of a file path argument (str, bytes or os.PathLike) as str."""
    if not isinstance(path, (str, bytes, os.PathLike)):
        raise TypeError(f"{name} must be a file path, got {type(path).__name__}")
    path = os.fspath(path)
    return os.fsdecode(path) if isinstance(path, bytes) else path


def count(v, name: str, low: int = 1, high: int | None = None) -> int:
    """An integer (a count, a number of samples or workers) in [low, high], as int."""
    if isinstance(v, (bool, np.bool_)) or not isinstance(v, (int, np.integer)):
        raise TypeError(f"{name} must be an integer, got {type(v).__name__}")
    if v < low or (high is not None and v > high):
        bounds = f">= {low}" if high is None else f"in [{low}, {high}]"
        raise ValueError(f"{name} must be an integer {bounds}, got {v}")
    return int(v)


def number(v, name: str, low: float | None = None, high: float | None = None, *, strict: bool = False,
           allow_none: bool = False) -> float | None:
    """A finite real number as float, optionally >= low (> low with ``strict``) and <= high;
    None passes when ``allow_none``."""
    if v is None and allow_none:
        return None
    if not is_number(v):
        raise TypeError(f"{name} must be a number, got {type(v).__name__}")
    if not np.isfinite(v):
        raise ValueError(f"{name} must be finite, got {v}")
    if low is not None and (v <= low if strict else v < low):
        raise ValueError(f"{name} must be {'>' if strict else '>='} {low:g}, got {v!r}")
    if high is not None and v > high:
        raise ValueError(f"{name} must be <= {high:g}, got {v!r}")
    return float(v)


def gain(v, name: str) -> float:
    """One gain: a finite real number (not a bool) in [0, MAX_GAIN], as float."""
    if not is_number(v):
        raise TypeError(f"{name} must be a gain (a number), got {type(v).__name__}")
    if not np.isfinite(v) or v < 0:
        raise ValueError(f"{name} must be finite and >= 0, got {v:g}")
    if v > MAX_GAIN:
        raise ValueError(f"{name} must be <= {MAX_GAIN:g} (the largest gain: flexgait.core.checks.MAX_GAIN), got {v!r}")
    return float(v)


def gains(v, name: str, sizes=(3, 9)):
    """Gains: one number (every joint) or a sequence of ``sizes`` entries, each as gain(): the
    number as float, a sequence as a float array; bools refused, in a sequence too."""
    if is_number(v) or isinstance(v, (bool, np.bool_)):
        return gain(v, name)
    if isinstance(v, (str, bytes)) or not hasattr(v, "__len__"):
        raise TypeError(f"{name} must be a number or a sequence of {' or '.join(map(str, sizes))} gains, "
                        f"got {type(v).__name__}")
    a = np.asarray(v, dtype=object)
    if a.ndim != 1 or len(a) not in sizes:
        raise ValueError(f"{name} must be a number or {' or '.join(map(str, sizes))} gains, got shape {a.shape}")
    for i, x in enumerate(a):
        gain(x, f"{name}[{i}]")
    return np.asarray(v, dtype=float)


def phase(v, name: str) -> float:
    """A phase of the cycle: a finite number in [0, 1), as float."""
    v = number(v, name)
    if not 0.0 <= v < 1.0:
        raise ValueError(f"{name} must lie in [0, 1) (a phase of the cycle), got {v!r}")
    return v


def complex_number(v, name: str) -> complex:
    """A finite real or complex number (a multiplier) as complex; not a bool, not a string."""
    if isinstance(v, (bool, np.bool_, str, bytes)) or not isinstance(v, _REAL_TYPES + (complex, np.complexfloating)):
        raise TypeError(f"{name} must be a number, got {type(v).__name__}")
    if not np.isfinite(v):
        raise ValueError(f"{name} must be finite, got {v!r}")
    return complex(v)


def flag(v, name: str) -> bool:
    """True or False (a NumPy bool too), nothing else."""
    if not isinstance(v, (bool, np.bool_)):
        raise TypeError(f"{name} must be True or False, got {type(v).__name__} {v!r}")
    return bool(v)


def _alternatives(options) -> str:
    """'a', 'b' or 'c'"""
    words = [repr(o) for o in options]
    return words[0] if len(words) == 1 else ", ".join(words[:-1]) + " or " + words[-1]


def choice(v, name: str, options) -> str:
    """One of the strings ``options`` (a method, a controller's name)."""
    if not isinstance(v, str):
        raise TypeError(f"{name} must be {_alternatives(options)}, got {type(v).__name__}")
    if v not in options:
        raise ValueError(f"{name} must be {_alternatives(options)}, got {v!r}")
    return v


def choices(v, name: str, options, empty: bool = False, item: str | None = None) -> tuple:
    """A sequence of strings each one of ``options`` (the controllers of a study), as a tuple;
    non-empty unless ``empty``. ``item``: what an entry is called in messages (default ``name``)."""
    if isinstance(v, (str, bytes)) or not hasattr(v, "__iter__"):
        raise TypeError(f"{name} must be a sequence of {_alternatives(options)}, got {type(v).__name__}")
    v = tuple(v)
    if not v and not empty:
        raise ValueError(f"{name} must not be empty; each entry is {_alternatives(options)}")
    out = []
    for i, entry in enumerate(v):
        try:
            out.append(choice(entry, item or name, options))
        except (TypeError, ValueError) as err:
            raise type(err)(f"{err} (entry {i} of {name})") from None
    return tuple(out)


def instance(v, types, name: str, what: str):
    """``v`` if it is an instance of ``types`` (a class or a tuple of them), described as ``what``
    (e.g. "a flexgait.gait.ReferenceCycle") in the TypeError."""
    if not isinstance(v, types):
        raise TypeError(f"{name} must be {what}, got {type(v).__name__}")
    return v


def finite(a: np.ndarray, name: str) -> np.ndarray:
    """``a`` (an array of numbers) if every entry is finite."""
    ok = np.isfinite(a)
    if not np.all(ok):
        bad = np.size(ok) - int(np.count_nonzero(ok))
        shown = a if np.size(a) <= 18 else f"{bad} of {np.size(a)} entries not finite, shape {np.shape(a)}"
        raise ValueError(f"{name} must be finite, got {shown}")
    return a


def vector(v, name: str, size: int | None = None) -> np.ndarray:
    """A 1-D float array (a number: one entry) of finite values, of ``size`` entries if given."""
    if v is None or isinstance(v, (str, bytes, bool, np.bool_)):
        raise TypeError(f"{name} must be a number or a 1-D sequence of numbers, got {type(v).__name__}")
    try:
        a = np.atleast_1d(np.asarray(v, dtype=float))
    except (TypeError, ValueError):
        raise TypeError(f"{name} must be a number or a 1-D sequence of numbers, got {type(v).__name__}") from None
    if a.ndim != 1:
        raise ValueError(f"{name} must be 1-D, got shape {a.shape}")
    if size is not None and a.shape != (size,):
        raise ValueError(f"{name} must have {size} entries, got shape {a.shape}")
    if a.size == 0:
        raise ValueError(f"{name} must not be empty")
    return finite(a, name)


def gain_path(start: np.ndarray, direction: np.ndarray, p, who: str, names=None) -> np.ndarray:
    """gains = start - p * direction (N m/rad) for each p of ``p``, (n, 3), every one a gain set
    within [0, MAX_GAIN]; ValueError naming ``who`` and the p (with its name from ``names``, a
    sequence beside ``p``) where the path leaves the range."""
    p = np.atleast_1d(np.asarray(p, dtype=float))
    out = start[None, :] - p[:, None] * direction[None, :]
    for i, (pi, g) in enumerate(zip(p, out)):
        try:
            gains(g, "P", (3,))
        except ValueError as err:
            name = f" ({names[i]})" if names is not None else ""
            raise ValueError(f"{who}: gains = start - p * direction leave [0, {MAX_GAIN:g}] at p = {pi:g}{name}: "
                             f"({', '.join(f'{x:g}' for x in g)}); {err}") from None
    return out


def grid(v, name: str) -> np.ndarray:
    """A non-empty 1-D grid of finite numbers (a sweep's axis)."""
    if isinstance(v, (str, bytes)):
        raise TypeError(f"{name} must be a 1-D sequence of numbers, got {type(v).__name__}")
    return vector(v, name)


def float_array(v, what: str, not_numbers: str | None = None) -> np.ndarray:
    """``v`` as a float array (any shape, not checked for finiteness); TypeError "{what}, got
    <type>" for None, a string or a bool, and ``not_numbers`` (default the same) for entries that
    are not numbers."""
    if v is None or isinstance(v, (str, bytes, bool, np.bool_)):
        raise TypeError(f"{what}, got {type(v).__name__}")
    try:
        return np.asarray(v, dtype=float)
    except (TypeError, ValueError):
        raise TypeError(not_numbers or f"{what}, got {type(v).__name__}") from None


def states(v, name: str, rows: bool = False, empty: bool = False) -> np.ndarray:
    """States of the model as a float array of finite numbers: one (18,) or N of them in rows (N, 18);
    only rows with ``rows``; no rows at all (0, 18) only with ``empty``."""
    what = f"{name} must be an array of states, (18,) or (N, 18)"
    a = float_array(v, what, f"{what}, of numbers")
    if a.ndim not in ((2,) if rows else (1, 2)) or a.shape[-1] != 18:
        raise ValueError(f"{name} must have shape {'(N, 18)' if rows else '(18,) or (N, 18)'}, got {a.shape}")
    if a.ndim == 2 and len(a) == 0 and not empty:
        raise ValueError(f"{name} must have at least one state, got shape {a.shape}")
    return finite(a, name)


def matrix18(m, name: str) -> np.ndarray:
    """An (18, 18) array of finite numbers (a monodromy, a symmetry map)."""
    try:
        a = np.asarray(m, dtype=float)
    except (TypeError, ValueError):
        raise TypeError(f"{name} must be an (18, 18) array of numbers") from None
    if a.shape != (18, 18):
        raise ValueError(f"{name} must have shape (18, 18), got {a.shape}")
    return finite(a, name)
