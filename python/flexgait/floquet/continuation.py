"""Periodic orbits of the full model under U_ff + PD, followed in the gains (docs/floquet.md,
"Continuation"): shooting on the stroboscopic map with the monodromy as Newton's Jacobian, and
pseudo-arclength continuation along gains = start - p * direction (the root locus's line, by
default the paper's diagonal), with the Floquet multipliers at every point, every loss of
stability located and classified, and branch switching: the period-2T branch at a flip, the
crossing branch at a +1 crossing (a branch point). The criticality of a crossing is read from
the side the new branch leaves to: a supercritical flip's period-2T branch lies where the
period-T orbit is unstable, a subcritical one's where it is stable.

The reference is time-periodic (period T, the gait's), so an orbit of period kT is a fixed
point of the kT stroboscopic map (flexgait.floquet.shooting: the map, its Jacobian and Newton).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .._core import PAPER_D, ReferenceCycle
from ..core import checks
from ..core.names import NOT_X
from ..protocol.paper import DIAGONAL, DIAGONAL_START
from .shooting import (NEWTON_ITERATIONS, P_SCALE, OrbitPoint, ShootingFailed, StroboscopicMap, branch_tangent,
                       correct, orbit_point, periodic_orbit, scaled, solve_constrained)

__all__ = ["BranchEvent", "Branch", "Continuation", "ContinuationInterrupted", "continuation", "periodic_orbit",
           "BRANCH_EVENT_KINDS"]

# What happens on a branch: a real multiplier through -1 ("flip"), a complex pair through the
# unit circle ("neimark_sacker"), a real multiplier through +1 where the branch goes on in p
# ("branch_point": another branch crosses it, transcritical or pitchfork) or turns back
# ("fold": the orbit and another meet and vanish).
BRANCH_EVENT_KINDS = ("flip", "neimark_sacker", "branch_point", "fold")

# a located crossing: |its test value| below this, or at most this many secant steps
_LOCATE_TOLERANCE = 1e-6
_LOCATE_ITERATIONS = 6
# the first point of a switched branch: this far (in z's units) along the new branch's direction
_SWITCH_AMPLITUDE = 2e-3
# ... and no farther than this from the crossing (scaled: 10 N m/rad of p)
_SWITCH_REACH = 10.0 / P_SCALE
# a multiplier is real when its imaginary part is below this
_REAL = 1e-9


@dataclass(frozen=True)
class BranchEvent:
    """A crossing of the unit circle located on a branch (between points ``index - 1`` and
    ``index``, refined to where the multiplier's modulus is 1): its ``kind`` (one of
    BRANCH_EVENT_KINDS), the path parameter ``p`` and ``gains`` (N m/rad) there, the
    ``multiplier`` on the circle (a pair's upper member), ``direction`` ("out": stability lost
    in the direction of continuation, "in": regained), the ``state`` x at the section (18,)
    and, for a Neimark-Sacker crossing, the ``rotation`` number arg(mu) / 2 pi. ``criticality``
    ("supercritical", "subcritical") and ``child`` (the index of the branch that leaves it in
    Continuation.branches) when a branch was switched to there."""

    kind: str
    p: float
    gains: tuple
    multiplier: complex
    direction: str
    index: int
    state: np.ndarray = field(repr=False)
    rotation: float | None = None
    criticality: str | None = None
    child: int | None = None
    # p - p* ~ coefficient * amplitude^2 on the period-2T branch at a flip (N m/rad per unit^2):
    # the measured normal-form coefficient; its sign against the unstable side is the criticality
    coefficient: float | None = None

    def describe(self) -> str:
        what = {"flip": "flip (a multiplier through -1)", "neimark_sacker": "Neimark-Sacker (a complex pair through the circle)",
                "branch_point": "branch point (a multiplier through +1, the branch goes on)",
                "fold": "fold (a multiplier through +1, the branch turns back)"}[self.kind]
        out = (f"{what} at p = {self.p:.6g} (gains {', '.join(f'{g:.6g}' for g in self.gains)} N m/rad), "
               f"{'leaving' if self.direction == 'out' else 'entering'} the circle")
        if self.rotation is not None:
            out += f", rotation number {self.rotation:.4f}"
        if self.criticality:
            out += f", {self.criticality}"
        return out


@dataclass
class Branch:
    """One branch of periodic orbits of period ``period`` T: at each of its n points the path
    parameter ``p`` and ``gains`` (n, 3) (N m/rad), the orbit's k = ``period`` stroboscopic
    states ``states`` (n, k, 18) at t0 + jT (x of the first one x_r's), its 17 non-trivial
    Floquet multipliers ``multipliers`` (n, 17; sorted by modulus, largest first; the x
    translation's 1 left out) and ``distance`` (n,), the largest |x(t0 + jT) - x_r(t0)| over
    j (x excluded). ``events`` on it, ``origin`` (how it started), ``parent`` (the branch it
    was switched from, or None) and why it ended (``stop``)."""

    period: int
    p: np.ndarray
    gains: np.ndarray
    states: np.ndarray
    multipliers: np.ndarray
    distance: np.ndarray
    events: list
    origin: str
    parent: int | None
    stop: str

    @property
    def max_multiplier(self) -> np.ndarray:
        return np.abs(self.multipliers[:, 0])

    @property
    def stable(self) -> np.ndarray:
        return self.max_multiplier < 1.0

    @property
    def amplitude(self) -> np.ndarray:
        """Half the largest distance between the orbit's stroboscopic states (x excluded): 0 for
        period 1; for a period-2T orbit near a flip it grows as sqrt(|p - p*|)."""
        s = self.states[:, :, NOT_X]
        if self.period == 1:
            return np.zeros(len(self.p))
        d = np.linalg.norm(s[:, :, None, :] - s[:, None, :, :], axis=-1)
        return 0.5 * d.reshape(len(self.p), -1).max(axis=1)


@dataclass
class Continuation:
    """The branches found (``branches[0]`` the one started from; the others switched to at its
    crossings, each naming its ``parent``), with the settings they were computed with."""

    branches: list
    start: tuple
    direction: tuple
    D: float
    phi0: float
    period_T: float
    wall_time: float

    @property
    def events(self) -> list:
        return [(i, e) for i, b in enumerate(self.branches) for e in b.events]

    def first_loss(self, kinds=None):
        """The first BranchEvent on branches[0] that leaves the unit circle (of one of ``kinds``,
        BRANCH_EVENT_KINDS, if given), None if none does: RootLocus.first_loss off x_r."""
        if not self.branches:
            return None
        return next((e for e in self.branches[0].events if e.direction == "out" and (kinds is None or e.kind in kinds)),
                    None)

    def lines(self) -> list[str]:
        out = []
        for i, b in enumerate(self.branches):
            out.append(f"branch {i}: period {b.period}T, {len(b.p)} points, p from {b.p[0]:.6g} to {b.p[-1]:.6g} "
                       f"({b.origin}); ended: {b.stop}")
            out.extend("  " + e.describe() for e in b.events)
        return out


# --- following a branch -------------------------------------------------------------------------

def _signed_gap(mu: np.ndarray, target: float) -> float:
    """sign(det(A - target I)) times the distance of the nearest multiplier from target: its
    sign changes exactly when a real multiplier passes target (a complex pair's factors are
    |mu - target|^2 > 0), it is continuous (also where a pair turns real next to the crossing),
    and near the crossing it is that multiplier's distance: a root to locate, unlike the
    determinant itself, scaled by every other multiplier."""
    return float(np.sign(np.prod(mu - target).real)) * float(np.abs(mu - target).min())


def _pair_nearest_circle(mu: np.ndarray) -> complex | None:
    pair = mu[mu.imag > _REAL]
    return complex(pair[np.argmin(np.abs(np.abs(pair) - 1.0))]) if len(pair) else None


def _n_out(mu: np.ndarray) -> int:
    return int(np.sum(np.abs(mu) > 1.0))


# the test functions whose sign change marks each kind; each is continuous along a branch. det(A + I)
# and det(A - I) change sign only when a real multiplier passes -1 or +1 (a complex pair's factors
# are |mu -+ 1|^2 > 0), unlike "the real multiplier nearest -1", which jumps between modes.
_TESTS = {
    "flip": lambda pt: _signed_gap(pt.mu, -1.0),
    "branch_point": lambda pt: _signed_gap(pt.mu, 1.0),
    "fold": lambda pt: float(pt.tangent[17]),
    "neimark_sacker": lambda pt: (abs(_pair_nearest_circle(pt.mu)) - 1.0) if _pair_nearest_circle(pt.mu) is not None else np.nan,
}


def _sign(v: float) -> float:
    return float(np.sign(v)) if np.isfinite(v) else 0.0


def _crossings(a: OrbitPoint, b: OrbitPoint) -> list[str]:
    """The kinds whose test changes sign from a to b."""
    out = []
    if _sign(_TESTS["flip"](a)) * _sign(_TESTS["flip"](b)) < 0:
        out.append("flip")
    if _sign(_TESTS["branch_point"](a)) * _sign(_TESTS["branch_point"](b)) < 0:
        # a multiplier through +1: where the branch turns back in p a fold, else a branch point
        out.append("fold" if a.tangent[17] * b.tangent[17] < 0 else "branch_point")
    # a complex pair through the circle: the count outside changes by 2 beyond the real crossings',
    # with a pair on either side of the circle at both ends
    # (a real crossing moves the count by one, a pair by two, a collision by none)
    ns_a, ns_b = _TESTS["neimark_sacker"](a), _TESTS["neimark_sacker"](b)
    if abs(_n_out(b.mu) - _n_out(a.mu)) - len(out) == 2 and _sign(ns_a) * _sign(ns_b) < 0:
        out.append("neimark_sacker")
    return out


def _locate(f: StroboscopicMap, a: OrbitPoint, b: OrbitPoint, k: int, kind: str) -> OrbitPoint:
    """The point between a and b where the test of ``kind`` is zero (Illinois on the arclength
    along a's tangent, each trial corrected onto the branch)."""
    test = _TESTS[kind]
    ya = scaled(a)
    lo, hi = 0.0, float(a.tangent @ (scaled(b) - ya))
    flo, fhi = test(a), test(b)
    best = a if abs(flo) < abs(fhi) else b
    side = 0
    for _ in range(_LOCATE_ITERATIONS):
        s = hi - fhi * (hi - lo) / (fhi - flo) if np.isfinite(flo - fhi) and fhi != flo else 0.5 * (lo + hi)
        if not lo < s < hi:
            s = 0.5 * (lo + hi)
        try:
            try:
                y, _ = correct(f, a, ya + s * a.tangent, k, a.tangent)
                c = orbit_point(f, y[:17], y[17] * P_SCALE, k, a.tangent)
            except ShootingFailed:  # next to a branch point the chord's Jacobian is near-singular
                c = solve_constrained(f, ya + s * a.tangent, a.tangent, k, 2 * abs(hi - lo) + 1e-12)
                c.tangent = branch_tangent(c.A, c.Gp, a.tangent)
        except ShootingFailed:
            return best
        fc = test(c)
        best = c
        if not np.isfinite(fc) or abs(fc) < _LOCATE_TOLERANCE:
            return c
        if np.sign(fc) == np.sign(fhi):
            hi, fhi = s, fc
            if side == 1:
                flo /= 2
            side = 1
        else:
            lo, flo = s, fc
            if side == -1:
                fhi /= 2
            side = -1
    return best


def _event(f: StroboscopicMap, kind: str, c: OrbitPoint, a: OrbitPoint, b: OrbitPoint, index: int) -> BranchEvent:
    if kind == "flip":
        mu = complex(-1.0)
    elif kind in ("branch_point", "fold"):
        mu = complex(1.0)
    else:
        mu = _pair_nearest_circle(c.mu) or _pair_nearest_circle(b.mu)
        mu = mu / abs(mu)
    direction = "out" if _n_out(b.mu) > _n_out(a.mu) else "in"
    rotation = float(np.angle(mu) / (2 * np.pi)) if kind == "neimark_sacker" else None
    return BranchEvent(kind, float(c.p), tuple(float(g) for g in f.gains(c.p)), mu, direction, index, f.full(c.z),
                       rotation)


class _Branch:
    """A branch being followed: its points, their states and events (with their points, for
    switching)."""

    def __init__(self, k: int, origin: str, parent: int | None):
        self.k, self.origin, self.parent = k, origin, parent
        self.points: list[OrbitPoint] = []
        self.states: list[np.ndarray] = []
        self.events: list[tuple[BranchEvent, OrbitPoint, OrbitPoint, OrbitPoint]] = []  # (event, located, before, after)
        self.stop = ""


def _append(f: StroboscopicMap, br: _Branch, pt: OrbitPoint) -> None:
    x = f.flow(pt.z, pt.p, br.k)
    if x is None:
        raise ShootingFailed("the orbit's run falls")
    br.points.append(pt)
    br.states.append(np.vstack([f.full(pt.z)[None, :], x[:-1]]))


def _follow(f: StroboscopicMap, br: _Branch, p_lo: float, p_hi: float, step: float, max_step: float, max_points: int) -> None:
    """Pseudo-arclength from br's first point until p leaves [p_lo, p_hi] (the last point put on
    the bound), max_points points, or a step that cannot be taken even at step / 64."""
    ds, ds_max, ds_min = step / P_SCALE, max_step / P_SCALE, step / (64 * P_SCALE)
    k = br.k
    while len(br.points) < max_points:
        a = br.points[-1]
        ya = scaled(a)
        # the secant of the last two points predicts: next to a branch point the tangent is unsure
        d = a.tangent
        if len(br.points) >= 2:
            d = ya - scaled(br.points[-2])
            d /= np.linalg.norm(d)
        try:
            try:
                y, its = correct(f, a, ya + ds * d, k, d)
                b = orbit_point(f, y[:17], y[17] * P_SCALE, k, a.tangent)
            except ShootingFailed:  # the chord's Jacobian may be singular there: Newton's own
                b = solve_constrained(f, ya + ds * d, d, k, 4 * ds)
                b.tangent = branch_tangent(b.A, b.Gp, a.tangent)
                its = NEWTON_ITERATIONS
            step_dir = scaled(b) - ya
            if d @ step_dir < 0.9 * np.linalg.norm(step_dir):
                raise ShootingFailed("the branch turns too sharply for the step")
        except ShootingFailed as err:
            ds /= 2
            if ds < ds_min:
                br.stop = (f"no step of {ds * 2 * P_SCALE:.3g} N m/rad or more could be taken from p = {a.p:.6g} "
                           f"({err})")
                return
            continue
        beyond = b.p > p_hi or b.p < p_lo
        if beyond:  # the last point on the bound: corrected at fixed p
            bound = p_hi if b.p > p_hi else p_lo
            w = (bound - a.p) / (b.p - a.p)
            y_pred = ya + w * (scaled(b) - ya)
            normal = np.zeros(18)
            normal[17] = 1.0
            try:
                y, _ = correct(f, a, y_pred, k, normal)
                b = orbit_point(f, y[:17], bound, k, a.tangent)
            except ShootingFailed:
                pass
        index = len(br.points)
        for kind in _crossings(a, b):
            c = _locate(f, a, b, k, kind)
            br.events.append((_event(f, kind, c, a, b, index), c, a, b))
        try:
            _append(f, br, b)
        except ShootingFailed as err:
            br.stop = f"at p = {b.p:.6g}: {err}"
            return
        if beyond:
            br.stop = f"reached p = {b.p:.6g}, the end of the range"
            return
        ds = min(ds * (1.5 if its <= 4 else 1.0 if its <= 6 else 0.6), ds_max)
    br.stop = f"{max_points} points (max_points)"


def _finish(f: StroboscopicMap, br: _Branch) -> Branch:
    P = br.points
    z_r = f.cycle.state(np.array(f.t0))[NOT_X]
    states = np.array(br.states)
    distance = np.linalg.norm(states[:, :, NOT_X] - z_r[None, None, :], axis=-1).max(axis=1)
    return Branch(br.k, np.array([p.p for p in P]), np.array([f.gains(p.p) for p in P]), states,
                  np.array([p.mu for p in P]), distance, [e for e, *_ in br.events], br.origin, br.parent,
                  br.stop)


# --- branch switching ---------------------------------------------------------------------------

def _unstable_side(c: OrbitPoint, e: BranchEvent) -> float:
    """+1 or -1: the side in p on which the parent's crossing mode is outside the circle."""
    travel = np.sign(c.tangent[17])
    return travel if e.direction == "out" else -travel


def _flip_start(f: StroboscopicMap, e: BranchEvent, c: OrbitPoint, k: int) -> tuple[OrbitPoint, np.ndarray]:
    """The period-2kT branch's first point: along the -1 eigenvector w, p free, at amplitude
    _SWITCH_AMPLITUDE (then a quarter of it, where the branch bends fast)."""
    mu, V = np.linalg.eig(c.A)
    i = int(np.argmin(np.abs(mu + 1.0)))
    w = np.real(V[:, i])
    w /= np.linalg.norm(w)
    normal = np.concatenate([w, [0.0]])
    err = None
    for eps in (_SWITCH_AMPLITUDE, _SWITCH_AMPLITUDE / 4):
        try:
            return solve_constrained(f, scaled(c) + eps * normal, normal, 2 * k, _SWITCH_REACH), normal
        except ShootingFailed as failed:
            err = failed
    raise err


def _branch_point_direction(c: OrbitPoint, secant: np.ndarray) -> np.ndarray:
    """The direction (scaled y, unit) of the branch crossing c's branch at a branch point: in
    span{(w, 0), the parent's direction} (w: the +1 eigenvector), orthogonal to the parent's
    direction, taken from the secant of the points either side (the tangent is unsure there)."""
    mu, V = np.linalg.eig(c.A)
    w = np.real(V[:, int(np.argmin(np.abs(mu - 1.0)))])
    v = np.concatenate([w / np.linalg.norm(w), [0.0]])
    t = secant / np.linalg.norm(secant)
    v = v - (v @ t) * t
    return v / np.linalg.norm(v)


def _switch(f: StroboscopicMap, out: list, parent: int, e: BranchEvent, c: OrbitPoint, a: OrbitPoint, b: OrbitPoint, p_lo, p_hi, step,
            max_step, max_points):
    """Follows the branches leaving event e (located at c, between a and b) of branch
    ``parent``; returns e with its criticality, its normal-form coefficient and its first child."""
    from dataclasses import replace

    k = out[parent].k
    starts = []
    if e.kind == "flip":
        try:
            starts.append((*_flip_start(f, e, c, k), 2 * k))
        except ShootingFailed as err:
            return replace(e, criticality=f"no period-{2 * k}T branch found ({err})")
    elif e.kind == "branch_point":
        v = _branch_point_direction(c, scaled(b) - scaled(a))
        for sign in (1.0, -1.0):
            try:
                pt = solve_constrained(f, scaled(c) + sign * _SWITCH_AMPLITUDE * v, sign * v, k, _SWITCH_REACH)
                starts.append((pt, sign * v, k))
            except ShootingFailed:
                continue
        if not starts:
            return replace(e, criticality="no crossing branch found")
    else:
        return e
    sides, first_child, coefficient = [], None, None
    for pt, normal, kk in starts:
        br = _Branch(kk, f"switched at the {e.kind.replace('_', ' ')} of branch {parent} at p = {e.p:.6g}", parent)
        try:
            _append(f, br, pt)
        except ShootingFailed:
            continue
        out.append(br)  # before it is followed: a Ctrl-C keeps the points it has
        first_child = len(out) - 1 if first_child is None else first_child
        _follow(f, br, p_lo, p_hi, step, max_step, max_points)
        dp = pt.p - e.p
        sides.append(np.sign(dp))
        if kk == 2 * k:
            amplitude = _finish(f, br).amplitude[0]
            coefficient = float(dp / amplitude**2) if amplitude > 0 else None
    if not sides:
        return replace(e, criticality="the new branch's first point falls")
    u = _unstable_side(c, e)
    if len(set(sides)) > 1:
        criticality = "transcritical"
    else:
        criticality = "supercritical" if sides[0] == u else "subcritical"
    return replace(e, criticality=criticality, child=first_child, coefficient=coefficient)


# --- the call -----------------------------------------------------------------------------------

def continuation(model, cycle: ReferenceCycle, p_to: float = 1400.0, p_from: float = 0.0, start=DIAGONAL_START,
                 direction=DIAGONAL, D: float = PAPER_D, x0=None, period: int = 1, step: float = 10.0,
                 max_step: float = 50.0, max_points: int = 200, phi0: float = 0.0, switch: bool = True) -> Continuation:
    """Periodic orbits of the full model under U_ff + PD along gains = start - p * direction
    (N m/rad; the root locus's line: by default P = 1500 - p on every joint), from p_from to
    p_to, by pseudo-arclength continuation of the kT stroboscopic map's fixed points (k =
    ``period``) from ``x0`` at t0 = phi0 T (default x_r(t0): x_r is a periodic orbit at every
    gain set). ``step``: the first step (N m/rad of p on a flat branch), adapted up to
    ``max_step``; ``max_points`` per branch. With ``switch``, at every flip and branch point of
    the first branch the branches leaving it are followed over the same range (one level).

    Returns a Continuation: branches[0] from x0, the switched ones after it; each crossing of
    the unit circle as a BranchEvent with its kind, location, direction and (where a branch was
    switched to) its criticality and normal-form coefficient. ValueError naming the argument for
    a path leaving [0, MAX_GAIN], a step that is not positive, an x0 that is not near a periodic
    orbit at p_from."""
    import time

    t_start = time.perf_counter()
    checks.instance(cycle, ReferenceCycle, "cycle", "a ReferenceCycle")
    p_to, p_from = checks.number(p_to, "p_to (N m/rad)"), checks.number(p_from, "p_from (N m/rad)")
    if p_to == p_from:
        raise ValueError(f"continuation: p_to must differ from p_from, both are {p_from:g}")
    start, direction = checks.vector(start, "start", 3), checks.vector(direction, "direction", 3)
    if not np.any(direction):
        raise ValueError("continuation: direction must not be zero (the gains would not change along the path)")
    checks.gain_path(start, direction, (p_from, p_to), "continuation", ("p_from", "p_to"))  # linear in p: the ends
    D = checks.gain(D, "D (N m s/rad)")
    k = checks.count(period, "period (cycles of T)", 1, 8)
    step = checks.number(step, "step (N m/rad)", 0.0, strict=True)
    max_step = checks.number(max_step, "max_step (N m/rad)", step)
    max_points = checks.count(max_points, "max_points", 2, 100000)
    phi0 = checks.phase(phi0, "phi0")
    switch = checks.flag(switch, "switch")
    f = StroboscopicMap(model, cycle, start, direction, D, phi0)
    x = cycle.state(np.array(f.t0)) if x0 is None else checks.states(x0, "x0")
    if x.shape != (18,):
        raise ValueError(f"continuation: x0 must be one state (18,), got shape {x.shape}")
    z = np.asarray(x, float)[NOT_X].copy()
    normal = np.zeros(18)
    normal[17] = 1.0
    try:
        first = solve_constrained(f, np.concatenate([z, [p_from / P_SCALE]]), normal, k)
    except ShootingFailed as err:
        raise ValueError(f"continuation: x0 is not near a period-{k}T orbit at p = p_from = {p_from:g} "
                         f"(gains {', '.join(f'{g:g}' for g in f.gains(p_from))} N m/rad): {err}") from None
    if first.tangent[17] * (p_to - p_from) < 0:
        first.tangent = -first.tangent
    p_lo, p_hi = min(p_from, p_to), max(p_from, p_to)
    root = _Branch(k, "from x_r" if x0 is None else "from x0", None)
    out, events = [root], []

    def result():
        branches = [_finish(f, br) for br in out]
        branches[0].events = events + [e for e, *_ in root.events[len(events):]]
        return Continuation(branches, tuple(start), tuple(direction), D, phi0, cycle.period,
                            time.perf_counter() - t_start)

    try:
        _append(f, root, first)
        _follow(f, root, p_lo, p_hi, step, max_step, max_points)
        for e, c, a, b in root.events:
            if switch and e.kind in ("flip", "branch_point"):
                e = _switch(f, out, 0, e, c, a, b, p_lo, p_hi, step, max_step, max_points)
            events.append(e)
    except KeyboardInterrupt:
        for br in out:
            if not br.stop:
                br.stop = f"interrupted (Ctrl-C) at p = {br.points[-1].p:.6g}" if br.points else "interrupted (Ctrl-C)"
        partial = result() if root.points else None
        n = sum(len(b.points) for b in out)
        raise ContinuationInterrupted(f"continuation interrupted: {n} points on {len(out)} branches kept", partial) from None
    return result()


class ContinuationInterrupted(KeyboardInterrupt):
    """Ctrl-C during a continuation: ``continuation`` is what was found until then (each branch
    that was being followed ends where it was, its ``stop`` saying so; a crossing whose branches
    were not yet switched to has no criticality), None if not even the first point was."""

    def __init__(self, message: str, continuation: Continuation | None):
        super().__init__(message)
        self.continuation = continuation
