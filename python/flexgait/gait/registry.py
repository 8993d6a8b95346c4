"""The named gaits: the shipped gait files by the name a command or a study takes, and which of
them is the default (DEFAULT_GAIT_NAME, the one rule)."""

from __future__ import annotations

import os

from ..core.checks import file_path
from .._core import JointReference, knee_bend_reference

__all__ = ["DEFAULT_GAIT", "DEFAULT_GAIT_NAME", "DESIGNED_GAIT", "GAIT_FILES", "IMPACT_LANDING_GAIT", "NORMATIVE_GAIT",
           "NAMED_GAITS", "NORMATIVE_DATA", "default_gait", "designed_gait", "impact_landing_gait", "gait_name",
           "gait_file", "gait_from_argument", "load_gait"]

_PACKAGE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
_GAITS = os.path.join(_PACKAGE, "gaits")
# flexgait.design's gait (docs/designed_gait.md), the default until the optimised one met every
# realism target of docs/optimize.md: python -m flexgait.design -o designed.json
DESIGNED_GAIT = os.path.join(_GAITS, "designed.json")
# The designed gait landing each heel with a spike (docs/gait.md, "Named gaits"):
#   python -m flexgait.design --set heel_strike_pitch_deg=12 --set foot_flat=0.10 -o impact_landing.json
# It has the paper's stability pattern on the diagonal (stable at P = 1500, unstable at 700) but a
# 2.79 BW heel-strike peak and 3.1 % double support.
IMPACT_LANDING_GAIT = os.path.join(_GAITS, "impact_landing.json")
# The gait nearest to the normative curves that the model walks, by flexgait.optimize
# (docs/optimize.md): python -m flexgait.optimize python/flexgait/data/normative-sagittal-gait.csv -o normative.json
NORMATIVE_GAIT = os.path.join(_GAITS, "normative.json")
# The shipped gaits by the name a command takes (--gait NAME).
GAIT_FILES = {"designed": DESIGNED_GAIT, "impact-landing": IMPACT_LANDING_GAIT, "normative": NORMATIVE_GAIT}
# Which of them every command uses unless given another: the one rule. The optimised gait since it
# met all twelve realism targets and stays stable at P = 1500 (docs/optimize.md, "The default").
DEFAULT_GAIT_NAME = "normative"
DEFAULT_GAIT = GAIT_FILES[DEFAULT_GAIT_NAME]


# Normative joint-angle curves of measured walking shipped with the package (data/README.md:
# source and licence), read by read_normative_csv; what the reports overlay.
NORMATIVE_DATA = os.path.join(_PACKAGE, "data", "normative-sagittal-gait.csv")


def default_gait() -> JointReference:
    """flexgait's default walking gait (DEFAULT_GAIT_NAME: the gait optimised from the normative
    curves, docs/optimize.md): the gait every command uses unless given another."""
    return load_gait(DEFAULT_GAIT)


def designed_gait() -> JointReference:
    """The gait of flexgait.design (DESIGNED_GAIT, docs/designed_gait.md): stable at P = 1500 and
    at 700 (D = 10), the default before the optimised one."""
    return load_gait(DESIGNED_GAIT)


def impact_landing_gait() -> JointReference:
    """The impact-landing variant of the designed gait (IMPACT_LANDING_GAIT): heel strike with the
    sole pitched 12 deg, foot flat at phase 0.10; stable at P = 1500, unstable at 700 (D = 10)."""
    return load_gait(IMPACT_LANDING_GAIT)


# Gaits a command accepts by name (--gait NAME) besides a file path: "default" (whichever
# DEFAULT_GAIT_NAME names), the shipped files, and the provisional knee-bend reference.
NAMED_GAITS = ("default",) + tuple(GAIT_FILES) + ("knee-bend",)


def gait_name(name: str | None) -> str | None:
    """The shipped gait a --gait value names (None and "default" -> DEFAULT_GAIT_NAME), or
    None for a file path or the knee-bend reference: the key for per-gait tables such as
    flexgait.intermittent.P_ANALOGUE."""
    if name is not None and not isinstance(name, (str, os.PathLike)):
        raise TypeError(f"gait must be None, one of {NAMED_GAITS} or the path of a gait file, got {type(name).__name__}")
    key = DEFAULT_GAIT_NAME if name is None or str(name) == "default" else str(name)
    return key if key in GAIT_FILES else None


def gait_file(name: str | os.PathLike | None) -> str | os.PathLike | None:
    """The file a --gait value reads: a shipped gait's file in the package (None and "default":
    DEFAULT_GAIT_NAME's), the path itself for a gait file, None for the knee-bend reference (no
    file). What records of the inputs hash, so a changed file is never taken for the same input."""
    key = gait_name(name)
    if key is not None:
        return GAIT_FILES[key]
    return None if str(name) == "knee-bend" else name


def gait_from_argument(model, name: str | os.PathLike | None) -> JointReference:
    """The gait a command was given: None or "default" for the default walking gait
    (DEFAULT_GAIT_NAME), "designed" for flexgait.design's gait, "impact-landing" for
    impact_landing_gait, "normative" for NORMATIVE_GAIT (optimised from the normative curves,
    docs/optimize.md), "knee-bend" for the provisional knee-bend reference
    (knee_bend_reference), else the path of a gait file."""
    if name is not None and not isinstance(name, (str, os.PathLike)):
        raise TypeError(f"name must be None, one of {NAMED_GAITS} or the path of a gait file, got {type(name).__name__}")
    if str(name) == "knee-bend":
        return knee_bend_reference(model)
    return load_gait(gait_file(name))


def load_gait(path: str | os.PathLike) -> JointReference:
    """Read a gait file (JSON, docs/gait.md). A missing file raises FileNotFoundError; a
    malformed one (unknown key, missing joint, bad period, non-finite coefficient) or one of a
    format version (``flexgait_gait``) other than flexgait._core.GAIT_FORMAT_VERSION ValueError."""
    path = file_path(path)
    if not os.path.isfile(path):
        raise FileNotFoundError(f"gait file not found: {path!r}")
    return JointReference.load(path)
