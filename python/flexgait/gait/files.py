"""Gait samples on disk: CSV files of joint angles over a cycle (by phase, percent or time) and
the normative curves of measured walking shipped with the package (data/README.md)."""

from __future__ import annotations

import csv
import os

import numpy as np

from .._core import JOINTS
from ..core.checks import file_path, number

__all__ = ["read_gait_csv", "gait_csv_period", "read_normative_csv", "read_normative_sd"]


def read_gait_csv(path: str | os.PathLike, period: float | None = None) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """Samples of a gait cycle from a CSV: a ``phase`` (0-1), ``percent_cycle`` (0-100) or
    ``time_s`` column, and joint columns named ``<joint>_deg`` or ``<joint>_rad``. With
    ``time_s`` the phase is time_s / ``period`` (s); without a period the last row closes the
    cycle (its time is the period, its sample repeats the first). Pass the same period to
    fit_reference (gait_csv_period gives it)."""
    phase, angles, _ = _read_gait_csv(path, period)
    return phase, angles


def gait_csv_period(path: str | os.PathLike, period: float | None = None) -> float | None:
    """The period a gait CSV implies: ``period`` if given, else for a ``time_s`` file the time of
    its last row (the closing sample), else None (phase files carry no period)."""
    return _read_gait_csv(path, period)[2]


def _read_gait_csv(path, period):
    rows = _read_rows(path)
    cols = list(rows[0].keys())
    if period is not None:
        period = number(period, "period (s)", 0.0, strict=True)
    if "phase" in cols:
        phase = np.array([_cell(r, "phase", path, i) for i, r in enumerate(rows)])
    elif "percent_cycle" in cols:
        phase = np.array([_cell(r, "percent_cycle", path, i) for i, r in enumerate(rows)]) / 100.0
    elif "time_s" in cols:
        t = np.array([_cell(r, "time_s", path, i) for i, r in enumerate(rows)])
        if period is None:
            period = float(t[-1] - t[0])
            if not period > 0:
                raise ValueError(f"{path}: column 'time_s' must increase to the last row (the period) when no period "
                                 "is given")
        phase = (t - t[0]) / period
    else:
        raise ValueError(f"{path}: needs a 'phase', 'percent_cycle' or 'time_s' column")
    angles = {}
    for c in cols:
        for unit, scale in (("_deg", np.pi / 180.0), ("_rad", 1.0)):
            if c is not None and c.endswith(unit):
                joint = c[: -len(unit)]
                if joint not in JOINTS:
                    raise ValueError(f"{path}: column '{c}' is not a joint; joints are {JOINTS}")
                angles[joint] = scale * np.array([_cell(r, c, path, i) for i, r in enumerate(rows)])
    phase, angles = _one_cycle(phase, angles, path)
    return phase, angles, period


def read_normative_csv(path: str | os.PathLike) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """The normative curves of ``NORMATIVE_DATA`` (or a file in its layout) as left-limb samples
    in flexgait's convention: hip relative to the HAT = hip flexion − anterior pelvic tilt
    (its README), knee flexion and ankle dorsiflexion as they are, in radians."""
    return _normative(path, "mean")


def read_normative_sd(path: str | os.PathLike) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """The standard deviations of read_normative_csv's curves, in radians (the hip's is
    sqrt(sd_hip² + sd_tilt²): the two taken as independent, the file gives no covariance)."""
    return _normative(path, "sd")


def _normative(path, stat: str):
    rows = _read_rows(path)
    need = ("percent_cycle", f"hip_flexion_{stat}_deg", f"knee_flexion_{stat}_deg", f"ankle_dorsiflexion_{stat}_deg",
            f"pelvic_tilt_anterior_{stat}_deg")
    for c in need:
        if c not in rows[0]:
            raise ValueError(f"{path}: missing column '{c}'")
    get = {c: np.array([_cell(r, c, path, i) for i, r in enumerate(rows)]) for c in need}
    d = np.pi / 180.0
    hip, tilt = get[f"hip_flexion_{stat}_deg"], get[f"pelvic_tilt_anterior_{stat}_deg"]
    angles = {
        "ankle_left": d * get[f"ankle_dorsiflexion_{stat}_deg"],
        "knee_left": d * get[f"knee_flexion_{stat}_deg"],
        "hip_left": d * (hip - tilt if stat == "mean" else np.hypot(hip, tilt)),
    }
    return _one_cycle(get["percent_cycle"] / 100.0, angles, path)


def _read_rows(path):
    path = file_path(path)
    if not os.path.isfile(path):
        raise FileNotFoundError(f"gait samples not found: {path!r}")
    try:
        with open(path, newline="", encoding="utf-8") as fh:
            rows = list(csv.DictReader(fh))
    except UnicodeDecodeError as err:
        raise ValueError(f"{path}: not a UTF-8 text file ({err.reason} at byte {err.start})") from None
    except csv.Error as err:
        raise ValueError(f"{path}: not a valid CSV file: {err}") from None
    if not rows:
        raise ValueError(f"{path}: no samples")
    return rows


def _cell(row, column, path, index):
    """The number in ``column`` of data row ``index`` (line index + 2 of the file)."""
    text = row.get(column)
    where = f"{path}: line {index + 2}, column '{column}'"
    if text is None:
        raise ValueError(f"{where}: missing (the row is short)")
    try:
        v = float(text)
    except ValueError:
        raise ValueError(f"{where}: non-number {text!r}") from None
    if not np.isfinite(v):
        raise ValueError(f"{where}: not finite: {text!r}")
    return v


def _one_cycle(phase, angles, path):
    if np.any(phase < 0) or np.any(phase > 1.0 + 1e-12):
        raise ValueError(f"{path}: phase must lie in [0, 1] (percent_cycle in [0, 100], time_s in [0, period])")
    # A closing sample at 100 % repeats 0 %: keep one of them.
    keep = phase < 1.0 - 1e-12
    return phase[keep], {k: v[keep] for k, v in angles.items()}


