"""flexgait: the seven-link heel-toe biped of Fu et al. (2014), its Floquet stability and its
intermittent control.

The package in layers (docs/architecture.md), each importing only those below it::

    cli           the ``flexgait`` command: one module per subcommand
    plots         figures by family, the animation, figures of result files
    results       result files (NetCDF) and resumable sweeps  |  design: gait design and optimisation
    experiments   the paper's experiments: returns, checks, below the edge, §5's study, the claims
    intermittent  SMC and LCC, their linear monodromy, runs and window maps
    floquet       monodromy, multipliers, stability maps, root loci, symmetry, growth
    protocol      what the paper fixes: its gains, its start, the distance from x_r, the rules
    gait          the desired gait: references, files, named gaits, orbit, x_r, walking measures
    core          the C++ core wrapped: model, dynamics, simulate, names, checks

This module re-exports ``core`` (``flexgait.make_model``, ``flexgait.simulate``, ...) and
``load`` for result files; the other layers are subpackages (``flexgait.floquet``, ...).
"""

from __future__ import annotations

import importlib

from . import _core, core
from .core import *  # noqa: F401,F403 - the front door is the core's names
from .core import __all__ as _core_all

__version__ = _core.__version__

__all__ = list(_core_all) + ["load", "__version__"]

_SUBPACKAGES = ("core", "gait", "protocol", "floquet", "intermittent", "experiments", "design", "results", "plots",
                "report", "cli")


def load(path, verify: bool = True):
    """A flexgait result file (NetCDF written by a ``flexgait`` command or flexgait.results.save)
    as an xarray Dataset, in memory: named coordinates with units, the study configuration and
    provenance in ``.attrs`` (flexgait.results). FileNotFoundError if missing, ValueError if
    it is not a flexgait result file, flexgait.results.DamagedFile (a ValueError) if a byte of
    it differs from what was written; ``verify=False`` reads a file without a checksum (from a
    flexgait before them) unchecked."""
    from .results import load as load_result

    return load_result(core.checks.file_path(path, "path"), verify=core.checks.flag(verify, "verify"))


def __getattr__(name: str):
    """``flexgait.floquet`` and the other layers on first use (``import flexgait`` stays light)."""
    if name in _SUBPACKAGES:
        return importlib.import_module(f".{name}", __name__)
    raise AttributeError(f"module 'flexgait' has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(_SUBPACKAGES))
