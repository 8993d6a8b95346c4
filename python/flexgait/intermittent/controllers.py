"""The intermittent controllers of §5 as torque laws, and the one factory from a controller's
name to its law (``make_law``: "PD", "LCC", "SMC-onset", "SMC-phase").

- SMC (eq. 5.1-5.4) steers the state to the stable manifold of the (unstable) reference cycle:
  the target is x_r plus the current error with its unstable Floquet modes removed.
- LCC (eq. 5.6) steers it to the cycle itself.

Gains: a number, (ankle, knee, hip) or a 9-vector diagonal (zero on the HAT rows); P in N m/rad,
D in N m s/rad; phi_on in cycles of the desired trajectory's phase, w in seconds.
"""

from __future__ import annotations

from .. import _core
from .._core import PAPER_D, VARIATIONAL_GRID_STEPS, IntermittentLaw, TrackingLaw
from ..core.checks import MAX_GAIN, choice, gains, instance, number, phase
from ..protocol.paper import PAPER_SETTINGS

__all__ = ["CONTROLLERS", "LAWS", "SMC", "LCC", "IntermittentLaw", "make_law", "check_cycle", "check_law", "check_settings", "check_window", "law_name",
           "phi0_of"]

# The intermittent controllers compared in §5: the paper's SMC (its Floquet basis frozen at the
# window's onset, eq. 5.1), SMC with the basis following the phase inside the window, and LCC;
# LAWS adds continuous PD alone.
CONTROLLERS = ("SMC-onset", "SMC-phase", "LCC")
LAWS = ("PD",) + CONTROLLERS


def check_cycle(cycle):
    instance(cycle, _core.ReferenceCycle, "cycle", "a flexgait.gait.ReferenceCycle")


def check_law(law):
    if not hasattr(law, "period") or not (hasattr(law, "phi0") or hasattr(law, "base")):
        raise TypeError(f"law must be a torque law that follows a cycle (TrackingLaw, SMC, LCC), got {type(law).__name__}")


def law_name(law) -> str:
    """The name make_law knows a law by: "PD" (a TrackingLaw), "LCC", "SMC-onset" or "SMC-phase";
    else the law's type."""
    if isinstance(law, TrackingLaw):
        return "PD"
    if isinstance(law, IntermittentLaw):
        return "LCC" if law.target == "limit_cycle" else f"SMC-{law.basis}"
    return type(law).__name__


def phi0_of(law) -> float:
    return float(law.phi0 if hasattr(law, "phi0") else law.base.phi0)


def check_window(P, D, P_plus, D_plus, phi_on, w) -> tuple:
    """The arguments of an intermittent law, checked as every layer checks them
    (flexgait.core.checks): gains in [0, MAX_GAIN] (no bools), phi_on a phase in [0, 1), w > 0 s."""
    def window_gain(v, name):
        try:
            return gains(v, name)
        except ValueError as err:  # the core's wording of the rule, with the entry and value
            raise ValueError(f"P_plus and D_plus must be >= 0, finite and <= {MAX_GAIN:g}: {err}") from None

    return (gains(P, "P"), gains(D, "D"), window_gain(P_plus, "P_plus"), window_gain(D_plus, "D_plus"),
            phase(phi_on, "phi_on"), number(w, "w (s)", 0.0, strict=True))


def SMC(model, cycle, P, D, P_plus, D_plus, phi_on: float, w: float, basis: str = "onset", phi0: float = 0.0,
        sub_windows: int = 8, steps: int = VARIATIONAL_GRID_STEPS) -> IntermittentLaw:
    """The stable-manifold controller. ``basis="onset"``: the paper's Floquet basis frozen at the
    window's onset phase for the whole window (eq. 5.1); ``"phase"``: the basis at the phase of
    each of ``sub_windows`` pieces of the window (the eigenvectors jump at heel contact and
    toe-off, figure 5, and a window of 0.1 s straddles them). The projectors come from the
    continuous-PD cycle's monodromy (fast path, ``steps`` grid steps) at those phases; a cycle
    with no unstable mode there is refused (ValueError)."""
    P, D, P_plus, D_plus, phi_on, w = check_window(P, D, P_plus, D_plus, phi_on, w)
    base = TrackingLaw(model, cycle, P, D, phi0)
    return IntermittentLaw(model, base, "stable_manifold", P_plus, D_plus, phi_on, w, basis, sub_windows, steps)


def LCC(model, cycle, P, D, P_plus, D_plus, phi_on: float, w: float, phi0: float = 0.0) -> IntermittentLaw:
    """The limit-cycle controller: in the windows, P + P+ and D + D+ toward x_r (eq. 5.6)."""
    P, D, P_plus, D_plus, phi_on, w = check_window(P, D, P_plus, D_plus, phi_on, w)
    return IntermittentLaw(model, TrackingLaw(model, cycle, P, D, phi0), "limit_cycle", P_plus, D_plus, phi_on, w)


def check_settings(settings) -> dict:
    """PAPER_SETTINGS overridden by ``settings`` (None, or a dict of some of P_plus, D_plus, phi_on, w;
    their values are checked by the law that takes them)."""
    if settings is not None and not isinstance(settings, dict):
        raise TypeError(f"settings must be a dict of P_plus, D_plus, phi_on, w or None, got {type(settings).__name__}")
    unknown = set(settings or {}) - set(PAPER_SETTINGS)
    if unknown:
        raise ValueError(f"settings: unknown key(s) {sorted(map(str, unknown))}; keys are {', '.join(PAPER_SETTINGS)}")
    return dict(PAPER_SETTINGS, **(settings or {}))


def make_law(name: str, model, cycle, P, D=PAPER_D, settings: dict | None = None):
    """The torque law ``name`` (CONTROLLERS or "PD") at gains P, D with the window settings
    (PAPER_SETTINGS overridden by ``settings``: P_plus, D_plus, phi_on, w)."""
    choice(name, "controller (name)", LAWS)
    s = check_settings(settings)
    if name == "PD":
        return TrackingLaw(model, cycle, gains(P, "P"), gains(D, "D"))
    if name == "LCC":
        return LCC(model, cycle, P, D, s["P_plus"], s["D_plus"], s["phi_on"], s["w"])
    return SMC(model, cycle, P, D, s["P_plus"], s["D_plus"], s["phi_on"], s["w"], basis=name[4:])
