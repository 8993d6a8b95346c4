"""Floquet analysis from Python: both monodromy routes, the unit multiplier, classification."""

import dataclasses
import json

import numpy as np
import pytest

import flexgait as fg
from flexgait import floquet, gait, results


@pytest.fixture(scope="module")
def cycle(model):
    return gait.reference_cycle(model, gait.knee_bend_reference(model))


def test_routes_agree_and_unit_multiplier(model, cycle):
    law = gait.TrackingLaw(model, cycle, 1500.0, 10.0)
    x0 = cycle.state(0.0)
    A, info = floquet.monodromy(model, law, x0, 0.0, cycle.period)
    B, _ = floquet.monodromy(model, law, x0, 0.0, cycle.period, "finite_difference", rtol=1e-12, atol=1e-14, fd_step=1e-5)
    assert np.abs(A - B).max() <= 1e-5 * np.abs(B).max()
    assert info["n_steps"] > 0 and info["n_jacobian"] > 0
    f = floquet.floquet(model, cycle, 1500.0)
    u = f.unit_index
    assert abs(f.multipliers[u] - 1) < 1e-8
    assert abs(f.vectors[1, u]) == pytest.approx(1.0, abs=1e-8)
    assert f.stable and f.max_multiplier < 0.97
    np.testing.assert_allclose(f.monodromy, A, rtol=0, atol=1e-12 * np.abs(A).max())


def test_classification_and_phase_independence(model, cycle):
    weak = floquet.floquet(model, cycle, 50.0)
    assert not weak.stable and weak.n_unstable >= 1
    a = floquet.floquet(model, cycle, (1500.0, 1200.0, 1500.0), phi0=0.0)
    b = floquet.floquet(model, cycle, (1500.0, 1200.0, 1500.0), phi0=0.6)
    np.testing.assert_allclose(np.abs(a.multipliers[:4]), np.abs(b.multipliers[:4]), atol=1e-6)


def test_impedance_split(model, cycle):
    x = cycle.state(0.2)
    J = fg.mass_matrix(model, x[:9])
    K1, B1 = floquet.impedance_split(fg.rhs_jacobian(model, gait.TrackingLaw(model, cycle, 1500.0, 10.0), x, 0.2), J)
    K2, B2 = floquet.impedance_split(fg.rhs_jacobian(model, gait.TrackingLaw(model, cycle, 1000.0, 10.0), x, 0.2), J)
    np.testing.assert_allclose(np.diag(K1 - K2), [0, 0, 0] + [500.0] * 6, atol=1e-6 * np.abs(K1).max())
    with pytest.raises(ValueError, match="method must be 'variational' or 'finite_difference'"):
        floquet.monodromy(model, gait.TrackingLaw(model, cycle, 1500.0, 10.0), x, 0.0, 1.0, "magic")


def test_fast_path_map_and_locus(model, cycle, tmp_path):
    grid = floquet.variational_grid(model, cycle, 0.0, 1000)
    exact = floquet.floquet(model, cycle, (1200.0, 900.0, 1400.0))
    fast = floquet.monodromy_affine(grid, (1200.0, 900.0, 1400.0), 10.0)
    assert np.abs(fast - exact.monodromy).max() <= 1e-6 * np.abs(exact.monodromy).max()
    smap = floquet.stability_map(model, cycle, [50.0, 1500.0], [50.0, 1500.0], [50.0, 1500.0], grid=grid)
    assert smap.max_multiplier.shape == (2, 2, 2)
    assert smap.stable[1, 1, 1] and not smap.stable[0, 0, 0]
    assert smap.max_multiplier[1, 1, 1] == pytest.approx(floquet.floquet(model, cycle, 1500.0).max_multiplier, abs=1e-6)
    smap.save(tmp_path / "map.npz")
    back = floquet.StabilityMap.load(tmp_path / "map.npz")
    np.testing.assert_array_equal(back.max_multiplier, smap.max_multiplier)
    assert back.most_stable()[:3] == smap.most_stable()[:3]
    locus = floquet.root_locus(model, cycle, p=np.linspace(0, 1500, 31), grid=grid)
    mm = locus.max_multiplier()
    assert mm[0] < 1 and mm[-1] > 1
    assert np.abs(np.abs(locus.multipliers[:, locus.unit_column]) - 1).max() < 1e-6
    lost = [e for e in locus.events if e.direction == "out"]
    assert lost and 0 < lost[0].p < 1500
    from flexgait import plots

    for fig in (plots.stability_map_sections(smap), plots.root_locus_plot(locus)):
        fig.savefig(tmp_path / "f.png")
    phases, vecs, mult = floquet.eigenvector_phase_scan(model, cycle, 1500.0, phases=[0.0, 0.5], steps=1000)
    assert vecs.shape == (2, 3, 18)
    plots.eigenvector_phase_plot(phases, vecs).savefig(tmp_path / "v.png")
    t, c, strobe, fl = floquet.coefficient_traces(model, cycle, 1500.0, cycles=2)
    assert c.shape == (len(t), 18) and abs(c[strobe[-1], 0]) < abs(c[0, :3]).max() + 1e-3
    plots.coefficient_trace_plot(t, c, strobe).savefig(tmp_path / "c.png")


# --- kinds of a real +1 crossing: transcritical or symmetry-breaking pitchfork ---------------

S = floquet.leg_swap_matrix()
X = 1  # x: the translation; the flow does not depend on it


def _embed_x(G_rest, rng):
    """An (18, 18) linear map that leaves x alone as the full model's maps do: column x is e_x
    (a shift in x stays a shift), row x is arbitrary (the other states move x)."""
    keep = np.arange(18) != X
    G = np.zeros((18, 18))
    G[np.ix_(keep, keep)] = G_rest
    G[X, X] = 1.0
    G[X, keep] = rng.normal(size=17)
    return G


def _half_period_case(mu_critical, rng):
    """(Phi_T, S Phi_{T/2}) of a cycle with the walking symmetry (swap legs, shift T/2):
    Phi_T = (S Phi_{T/2})^2, the critical mode of S Phi_{T/2} has multiplier mu_critical."""
    mus = np.r_[mu_critical, rng.uniform(-0.8, 0.8, 16)]
    W = rng.normal(size=(17, 17))
    G = _embed_x(W @ np.diag(mus) @ np.linalg.inv(W), rng)
    half = S @ G  # the half-period map itself
    return G @ G, S @ half


def _equivariant_case(critical_antisymmetric, rng):
    """(Phi_T, S) of a cycle with both limbs alike (swap legs, no shift): S Phi_T S = Phi_T,
    every Floquet vector symmetric (S v = v) or antisymmetric (S v = -v)."""
    sym, anti = [], []
    for i in range(18):
        j = floquet.LEG_SWAP[i]
        if j == i:
            sym.append(np.eye(18)[i])
        elif j > i:
            sym.append(np.eye(18)[i] + np.eye(18)[j])
            anti.append(np.eye(18)[i] - np.eye(18)[j])
    sym, anti = np.array(sym).T, np.array(anti).T  # 12 and 6 columns
    V = np.c_[np.eye(18)[X], sym @ rng.normal(size=(12, 11)), anti @ rng.normal(size=(6, 6))]
    lam = np.r_[1.0, rng.uniform(-0.8, 0.8, 17)]
    lam[12 if critical_antisymmetric else 1] = 1.03  # column 12: the first antisymmetric vector
    return V @ np.diag(lam) @ np.linalg.inv(V), S


@pytest.mark.parametrize("mu, kind", [(1.02, "transcritical"), (-1.02, "pitchfork")])
def test_half_period_parity_decides_the_kind(mu, kind):
    """The period-T map alone cannot tell the two apart: both cases have lambda = mu^2 = 1.0404
    with the same spectrum; the half-period map's sign can."""
    Phi, G = _half_period_case(mu, np.random.default_rng(3))
    got, parity, residual = floquet.classify_unit_crossing(Phi, G, 1.0404)
    assert got == kind and parity.real == pytest.approx(mu, abs=1e-9) and residual < 1e-8
    other, _ = _half_period_case(-mu, np.random.default_rng(3))
    np.testing.assert_allclose(np.sort_complex(np.linalg.eigvals(Phi)), np.sort_complex(np.linalg.eigvals(other)),
                               atol=1e-9)


@pytest.mark.parametrize("antisymmetric, kind", [(False, "transcritical"), (True, "pitchfork")])
def test_equivariant_parity_decides_the_kind(antisymmetric, kind):
    Phi, G = _equivariant_case(antisymmetric, np.random.default_rng(4))
    assert np.abs(S @ Phi @ S - Phi).max() < 1e-9 * np.abs(Phi).max()
    got, parity, residual = floquet.classify_unit_crossing(Phi, G, 1.03)
    assert got == kind and parity.real == pytest.approx(-1.0 if antisymmetric else 1.0, abs=1e-9)
    assert residual < 1e-8


class _Cycle:
    """A stand-in with a cycle's period and state(t, phi0): left joints sin(w t), right joints
    given by ``right``, HAT tilt twice per cycle, x advancing."""

    period = 1.0

    def __init__(self, right):
        self.right = right

    def state(self, t, phi0=0.0):
        w = 2 * np.pi
        x = np.zeros(18)
        x[0], x[1], x[2] = 0.01 * np.cos(2 * w * t), 1.1 * t, 0.9
        x[3:6] = np.sin(w * t + np.array([0.0, 1.0, 2.0]))
        x[6:9] = self.right(t)
        x[12:15] = w * np.cos(w * t + np.array([0.0, 1.0, 2.0]))
        x[15:18] = (self.right(t + 1e-7) - self.right(t - 1e-7)) / 2e-7
        return x


def test_symmetry_shift():
    left = lambda t: np.sin(2 * np.pi * t + np.array([0.0, 1.0, 2.0]))  # noqa: E731
    assert floquet.symmetry_shift(_Cycle(lambda t: left(t - 0.5))) == 0.5
    assert floquet.symmetry_shift(_Cycle(left)) == 0.0
    assert floquet.symmetry_shift(_Cycle(lambda t: left(t - 0.45))) is None
    # what symmetry_shift tests, per state: the right joints lag 0.05 T too little
    a = floquet.asymmetry(_Cycle(lambda t: left(t - 0.45)), samples=400)
    assert a[1] == 0.0 and a[0] < 1e-12 and a[2] < 1e-12  # the HAT tilt is periodic in T/2; x translates
    assert a[3:9] == pytest.approx(2 * np.sin(np.pi * 0.05), rel=1e-3)  # |sin(u) - sin(u + 0.1 pi)| at most
    assert floquet.asymmetry(_Cycle(lambda t: left(t - 0.5))).max() < 1e-7  # the stand-in's rates: differences
    assert floquet.asymmetry(_Cycle(left), 0.0).max() < 1e-7
    with pytest.raises(TypeError, match="cycle"):
        floquet.asymmetry(object())
    with pytest.raises(ValueError, match="tau"):
        floquet.asymmetry(_Cycle(left), float("nan"))


@pytest.fixture(scope="module")
def walking(model):
    ref = gait.designed_gait()
    cycle = gait.reference_cycle(model, ref, gait.constraint_orbit(model, ref))
    return cycle, floquet.variational_grid(model, cycle, 0.0, 2000)


@pytest.mark.parametrize("a, b, partner, kind", [
    (0.9 + 0.2j, 1.02 + 0.1j, None, "neimark_sacker"),  # a pair through the circle: its upper member's event
    (0.9 - 0.2j, 1.02 - 0.1j, None, None),  # ... and none for the lower
    (-0.955 - 0.05j, -1.036 + 0j, -0.884 + 0j, "flip"),  # collided inside, then one real through -1
    (0.905 + 0.12j, 1.037 + 0j, 0.802 + 0j, "unit"),  # collided inside, then one real through +1
    (0.95 + 0.1j, 1.05 + 0j, 1.03 + 0j, "neimark_sacker"),  # both out: the pair crossed, then collided
    (0.95 - 0.1j, 1.03 + 0j, 1.05 + 0j, None),
    (-0.9 + 0j, -1.1 + 0j, None, "flip"), (0.9 + 0j, 1.1 + 0j, None, "unit")])
def test_a_crossing_is_classified_by_where_it_ends(a, b, partner, kind):
    assert floquet.locus._crossing_kind(a, b, partner) == kind


def test_root_locus_reports_a_flip_that_follows_a_collision_within_one_step(model):
    """On the shipped normative gait a complex pair near -0.947 turns real at P ~ 1011.9 and one
    of the two passes -1 at ~ 1010.1 (docs/optimize.md, the band): a step of 5 N m/rad spans
    both; the locus must report the flip, not drop it as the pair's lower member."""
    ref = gait.gait_from_argument(model, "normative")
    cycle = gait.reference_cycle(model, ref, gait.constraint_orbit(model, ref))
    for P in (np.array([1015.0, 1010.0, 1005.0]), np.arange(1015.0, 1004.0, -1.0)):
        locus = floquet.root_locus(model, cycle, p=1500.0 - P)
        flips = [e for e in locus.events if e.kind == "flip"]
        assert len(flips) == 1 and flips[0].direction == "out", locus.events
        assert flips[0].collided == (len(P) == 3)  # the step of 5 spans the collision too
        assert flips[0].multiplier == -1.0 and flips[0].describe() == "flip, leaves the unit circle"
        # figure 4 marks that flip, at -1, as where stability is lost (by its direction; a
        # flip that collided first has its mark too)
        from flexgait.plots import locus_marks
        marks = [m for m in locus_marks(locus) if m["kind"] == "flip"]
        assert [m["stability"] for m in marks] == ["lost"] and list(marks[0]["points"]) == [-1.0]
        assert 1005.0 < flips[0].gains[0] < 1015.0
        assert not any(e.kind == "neimark_sacker" for e in locus.events)


@pytest.fixture(scope="module")
def walking_locus(model, walking):
    cycle, grid = walking
    return floquet.root_locus(model, cycle, p=np.linspace(0.0, 1200.0, 121), grid=grid)


def test_designed_gait_loses_stability_by_a_symmetric_transcritical_crossing(model, walking, walking_locus):
    """From P = 1500 down to 300 (D = 10) the one real +1 crossing, near P = 336, has a mode
    that the leg swap + half-period shift maps to itself (mu = +1 of S Phi_{T/2}): the cycles
    that branch off x_r are left-right symmetric, the crossing transcritical, not a
    symmetry-breaking pitchfork. The designed gait is symmetric with shift T/2."""
    cycle, grid = walking
    assert floquet.symmetry_shift(cycle) == pytest.approx(cycle.period / 2)
    locus = walking_locus
    real = [e for e in locus.events if e.kind in floquet.UNIT_KINDS]
    assert len(real) == 1 and {e.kind for e in locus.events} <= set(floquet.EVENT_KINDS)
    e = real[0]
    assert e.gains[0] == pytest.approx(336.0, abs=5.0) and e.direction == "out" and e.multiplier == 1.0
    assert e.kind == "transcritical" and e.parity.real > 1.0  # past the crossing: mu = sqrt(lambda) > 1
    assert e.mode == "symmetric" and e.symmetry_phase == 0.5 and e.residual < 1e-8
    # the mode is classified at the first sample past the crossing, on the multiplier tracked there
    i = e.samples[1]
    assert e.samples == (i - 1, i) and locus.gains[i - 1, 0] > e.gains[0] > locus.gains[i, 0]
    assert e.past_gains == tuple(locus.gains[i]) and e.past_multiplier in locus.multipliers[i]
    # mu^2 = lambda, to the agreement of the half-period map (CVODES) with the fast path
    assert e.parity.real == pytest.approx(np.sqrt(e.past_multiplier.real), rel=1e-4)
    assert e.mode_text().startswith("symmetric mode (leg swap + half-period shift: mu = +")
    assert e.describe() == "transcritical, leaves the unit circle; " + e.mode_text()
    # the structure classify_unit_crossing relies on: Phi_T = (S Phi_{T/2})^2 on the cycle
    law = gait.TrackingLaw(model, cycle, 330.0, 10.0)
    half, _ = floquet.monodromy(model, law, cycle.state(0.0), 0.0, cycle.period / 2)
    full = floquet.monodromy_affine(grid, 330.0, 10.0)
    G = S @ half
    assert np.abs(G @ G - full).max() < 1e-5 * np.abs(full).max()
    assert np.abs(half[:, X] - np.eye(18)[X]).max() < 1e-9  # a shift in x stays a shift


def _as_written_before(e):
    """The dict the version before LocusEvent wrote for an event (its words in English)."""
    d = {"p": e.p, "gains": list(e.gains), "kind": e.kind, "detail": e.detail()}
    if e.collided:
        d["collided"] = True
    if e.kind in floquet.UNIT_KINDS:
        d["parity"] = None if e.parity is None else [e.parity.real, e.parity.imag]
        d["mode"] = e.mode_text()
    return d


def test_a_result_file_keeps_every_field_of_the_events(walking_locus, tmp_path):
    locus = walking_locus
    assert {e.kind for e in locus.events} == {"collision", "transcritical"}  # a partner, a parity: every field set
    path = results.save(results.root_locus_dataset(locus, 10.0), tmp_path / "l.nc")
    back = results.root_locus_from(fg.load(path))
    assert back.events == locus.events  # every field, exactly
    for a, b in zip(back.events, locus.events):
        for f in dataclasses.fields(a):
            assert type(getattr(a, f.name)) is type(getattr(b, f.name)), f.name
    np.testing.assert_array_equal(back.multipliers, locus.multipliers)
    # a file of the version before (dicts with English words): its events found again in its
    # multipliers, each +1 crossing keeping the classification the file holds
    ds = fg.load(path)
    ds.attrs["events"] = json.dumps([_as_written_before(e) for e in locus.events])
    old = results.root_locus_from(results.load(results.save(ds, tmp_path / "old.nc")))
    assert len(old.events) == len(locus.events)
    for a, b in zip(old.events, locus.events):
        assert dataclasses.replace(a, residual=b.residual) == b  # the residual was kept to 2 digits
        assert a.residual == pytest.approx(b.residual, rel=0.05, abs=0) if b.residual else a.residual is None
    # one whose events do not match its multipliers is refused, naming the file
    ds.attrs["events"] = json.dumps([_as_written_before(e) for e in locus.events if e.kind == "collision"])
    bad = str(results.save(ds, tmp_path / "stale.nc"))
    with pytest.raises(ValueError, match=f"{bad}: its root-locus events, written by an older flexgait, do not match"):
        results.root_locus_from(fg.load(bad))
    ds.attrs["events"] = json.dumps([{"p": 1.0, "colour": "red"}])
    with pytest.raises(ValueError, match="a root-locus event this flexgait cannot read"):
        results.root_locus_from(fg.load(results.save(ds, tmp_path / "odd.nc")))


def test_an_event_is_a_record_read_by_the_old_keys_with_a_warning(walking_locus):
    e = next(e for e in walking_locus.events if e.kind == "transcritical")
    with pytest.raises(dataclasses.FrozenInstanceError):
        e.kind = "pitchfork"
    # the keys of the dicts root_locus returned before, for callers not yet moved to the fields
    assert "mode" in e and "detail" in e and "collided" not in e and "direction" not in e
    with pytest.warns(DeprecationWarning, match="LocusEvent"):
        assert e["detail"] == "leaves the unit circle" and e["mode"] == e.mode_text()
    with pytest.warns(DeprecationWarning), pytest.raises(KeyError):
        e["collided"]
    with pytest.raises(TypeError):
        iter(e)
    c = next(e for e in walking_locus.events if e.kind == "collision")
    assert c.direction is None and c.mode_text() is None and c.multiplier.imag == 0 and c.partner.imag == 0
    assert c.describe() == f"collision, complex pair turns real near {c.multiplier.real:+.3f}"


def test_transient_growth_of_a_jordan_block():
    # S = a Jordan block (lambda, 1; 0, lambda) in two states, the rest 0.1: ||S^n||_2 is the
    # largest singular value of (l^n, n l^(n-1); 0, l^n), (sqrt(c^2 + 4 a^2) + c) / 2 — it rises
    # for several cycles though the multipliers are all 0.9; x's row and column do not count
    lam, M = 0.9, np.diag(np.full(18, 0.1))
    M[1, 1] = 1.0
    M[1, 5] = 250.0  # the x row: where x goes is not a perturbation that grows
    M[3, 3] = M[4, 4] = lam
    M[3, 4] = 1.0
    g = floquet.transient_growth(M, 12)
    n = np.arange(1, 13)
    a, c = lam ** n, n * lam ** (n - 1)
    assert g == pytest.approx((np.sqrt(c * c + 4 * a * a) + c) / 2, rel=1e-12)
    assert g.argmax() > 4 and g.max() > 3.0
    # a stack, and a FloquetAnalysis
    assert floquet.transient_growth(np.stack([M, M]), 12) == pytest.approx(np.stack([g, g]), rel=1e-15)
    fa = floquet.analyze_monodromy(M)
    assert floquet.transient_growth(fa, 3) == pytest.approx(g[:3], rel=1e-15)
    for bad, err, match in ((np.zeros((17, 18)), ValueError, r"shape \(\.\.\., 18, 18\)"),
                            (np.full((18, 18), np.nan), ValueError, "finite"),
                            ("M", TypeError, "array")):
        with pytest.raises(err, match=match):
            floquet.transient_growth(bad)
    for cycles in (0, 1001, 2.5, True):
        with pytest.raises((TypeError, ValueError), match="cycles"):
            floquet.transient_growth(M, cycles)


def test_stable_band_is_the_run_that_holds_the_start():
    # P = 1500 - p on the diagonal: stable around the start and on an island further down
    p = np.arange(-3.0, 8.0) * 100.0
    mod = np.array([1.2, 0.9, 0.8, 0.7, 0.8, 0.95, 1.1, 0.9, 0.9, 1.3, 1.4])  # start: p = 0, index 3
    M = np.stack([np.ones(len(p)), mod], axis=1).astype(complex)
    gains = 1500.0 - p[:, None] * np.ones(3)
    locus = floquet.RootLocus(p, gains, M, 0, [])
    assert locus.stable_band() == (1300.0, 1700.0)  # not the island at 1000-1100
    M[3, 1] = 1.05
    assert floquet.RootLocus(p, gains, M, 0, []).stable_band() is None
