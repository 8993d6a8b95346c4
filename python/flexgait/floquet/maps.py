"""The stability map of figure 3: the largest Floquet multiplier over a (Pa, Pk, Ph) grid of
gains, by the gain-affine fast path (docs/floquet.md), in parallel over the cores."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import _core
from .._core import PAPER_D, VARIATIONAL_GRID_STEPS, VariationalGrid, variational_grid
from ..core.checks import gain, vector

__all__ = ["StabilityMap", "stability_map"]


@dataclass
class StabilityMap:
    """Maximum Floquet multiplier (unit one excluded) over a (Pa, Pk, Ph) grid (figure 3)."""

    Pa: np.ndarray
    Pk: np.ndarray
    Ph: np.ndarray
    max_multiplier: np.ndarray  # shape (len(Pa), len(Pk), len(Ph))
    D: float
    phi0: float

    @property
    def stable(self) -> np.ndarray:
        return self.max_multiplier < 1.0

    def most_stable(self) -> tuple[float, float, float, float]:
        """(Pa, Pk, Ph, max multiplier) of the smallest maximum multiplier on the grid."""
        if np.size(self.max_multiplier) == 0:
            raise ValueError("most_stable: the stability map is empty")
        if not np.all(np.isfinite(self.max_multiplier)):
            raise ValueError("most_stable: the stability map has non-finite values")
        i = np.unravel_index(np.argmin(self.max_multiplier), self.max_multiplier.shape)
        return float(self.Pa[i[0]]), float(self.Pk[i[1]]), float(self.Ph[i[2]]), float(self.max_multiplier[i])

    def save(self, path) -> None:
        """NumPy .npz with the coordinates (N m/rad), the values and D, phi0."""
        np.savez(path, Pa=self.Pa, Pk=self.Pk, Ph=self.Ph, max_multiplier=self.max_multiplier, D=self.D, phi0=self.phi0)

    @classmethod
    def load(cls, path) -> "StabilityMap":
        try:
            with np.load(path) as z:
                out = cls(z["Pa"], z["Pk"], z["Ph"], z["max_multiplier"], float(z["D"]), float(z["phi0"]))
        except (OSError, ValueError, EOFError, KeyError, TypeError) as err:
            if isinstance(err, FileNotFoundError):
                raise
            raise ValueError(f"{path!r} is not a stability map file (.npz from StabilityMap.save): {err}") from None
        if out.max_multiplier.shape != (len(out.Pa), len(out.Pk), len(out.Ph)):
            raise ValueError(f"{path!r}: max_multiplier's shape does not match the axes")
        return out


def stability_map(model, cycle, Pa, Pk, Ph, D: float = PAPER_D, phi0: float = 0.0, steps: int = VARIATIONAL_GRID_STEPS,
                  threads: int = 0, grid: VariationalGrid | None = None) -> StabilityMap:
    """The maximum multiplier over the grid of gains (N m/rad), in parallel over the cores,
    by the gain-affine fast path (docs/floquet.md). Ctrl-C stops it within about 10 ms and
    raises KeyboardInterrupt whose ``partial`` attribute is the StabilityMap of the cells
    finished so far (NaN where not computed)."""
    Pa, Pk, Ph = (vector(v, name) for v, name in ((Pa, "Pa"), (Pk, "Pk"), (Ph, "Ph")))
    for axis, name in ((Pa, "Pa"), (Pk, "Pk"), (Ph, "Ph")):  # each a gain (flexgait.core.checks.MAX_GAIN)
        for i, g in enumerate(axis):
            gain(float(g), f"{name}[{i}]")
    D = gain(D, "D")
    grid = grid or variational_grid(model, cycle, phi0, steps)
    values, interrupted = _core.max_multiplier_map(grid, Pa, Pk, Ph, D, threads)
    smap = StabilityMap(Pa, Pk, Ph, values, D, phi0)
    if interrupted:
        done = int(np.isfinite(values).sum())
        err = KeyboardInterrupt(f"stability map interrupted: {done} of {values.size} cells computed; the partial map "
                                "(NaN where not computed) is this exception's .partial")
        err.partial = smap
        raise err
    return smap
