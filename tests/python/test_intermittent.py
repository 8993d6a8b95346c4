"""flexgait.intermittent: SMC and LCC (paper §5) on the designed walking gait (the numbers were
measured on it; docs/intermittent.md has the default gait's report)."""

import numpy as np
import pytest

import flexgait as fg
from flexgait import protocol
from flexgait import floquet, gait
from flexgait import intermittent as it

P_LOW = protocol.p_analogue("designed")  # 200: continuous PD is unstable here on the designed gait and falls in its 5th cycle


@pytest.fixture(scope="module")
def cycle(model):
    return gait.reference_cycle(model, gait.designed_gait())


def _paper(model, cycle, name, P=P_LOW, **kw):
    s = dict(protocol.PAPER_SETTINGS, **kw)
    if name == "LCC":
        return it.LCC(model, cycle, P, 10.0, s["P_plus"], s["D_plus"], s["phi_on"], s["w"])
    return it.SMC(model, cycle, P, 10.0, s["P_plus"], s["D_plus"], s["phi_on"], s["w"], basis=name.split("-")[1])


def test_continuous_pd_falls_and_the_controllers_verdicts(model, cycle):
    pd = it.run(model, cycle, gait.TrackingLaw(model, cycle, P_LOW, 10.0), 10)
    assert not pd.survived and pd.n_fall == pd.result.fall_cycle == 4 and np.isnan(pd.dist)
    lcc = it.run(model, cycle, _paper(model, cycle, "LCC"), 10)
    phase = it.run(model, cycle, _paper(model, cycle, "SMC-phase"), 10)
    onset = it.run(model, cycle, _paper(model, cycle, "SMC-onset"), 10)
    assert lcc.survived and lcc.dist < 1e-3
    assert phase.survived and phase.dist < lcc.dist
    assert not onset.survived and onset.n_fall == onset.result.fall_cycle
    # SMC spends less feedback on the same perturbation than LCC.
    assert phase.effort < 0.2 * lcc.effort


def test_linear_prediction_matches_the_runs_and_the_variational_route(model, cycle):
    grid = fg._core.variational_grid(model, cycle, 0.0, floquet.VARIATIONAL_GRID_STEPS)
    expect = {"LCC": (0.708, True), "SMC-phase": (0.615, True), "SMC-onset": (5.006, False)}
    for name, (m, stable) in expect.items():
        law = _paper(model, cycle, name)
        fast = it.linear_monodromy(model, cycle, law, grid=grid)
        assert fast.max_multiplier == pytest.approx(m, abs=2e-3) and fast.stable == stable
    var = it.linear_monodromy(model, cycle, _paper(model, cycle, "LCC"), method="variational")
    assert var.max_multiplier == pytest.approx(0.708, abs=2e-3) and var.info["n_segments"] == 5


def test_a_short_smc_run_reproduces_its_stored_result(model, cycle):
    # Euler over one cycle is deterministic; 1e-9 leaves room for libm and compiler differences
    # in the last bits, amplified by the unstable mode (|lambda| 6.7 without the windows). The
    # stored numbers move when x_r does: CVODE's Newton coefficient 0.1 -> 0.003 (the orbit
    # search) moved x_r by ~1e-10 and these by up to 3e-10, and they were stored again.
    law = _paper(model, cycle, "SMC-phase")
    x0 = protocol.papers_start(cycle)
    r = fg.simulate(model, x0, (0, cycle.period), law, "euler", sample_dt=0)
    assert r.success and r.n_switches == 18  # 2 windows x 8 pieces: 9 boundaries each
    stored = [-2.1968153193577968e-04, 1.1227114824122819e+00, 1.3841894930061194e-01, 5.8955179059551081e-03,
              7.4590981620939567e-01]
    np.testing.assert_allclose(r.x_final[[0, 2, 4, 9, 13]], stored, rtol=1e-9, atol=1e-12)


def test_usable_wherever_a_law_is(model, cycle):
    law = _paper(model, cycle, "LCC")
    x = cycle.state(0.01)  # on x_r, U_int = 0: the Jacobians differ by the window gains alone
    assert law.in_window(np.array([0.01, 0.5]))[0] and not law.in_window(np.array([0.5]))[0]
    J = fg.rhs_jacobian(model, law, x, 0.01)
    base = fg.rhs_jacobian(model, law.base, x, 0.01)
    Minv = np.linalg.inv(fg.mass_matrix(model, x[:9]))
    np.testing.assert_allclose((base - J)[9:, :9], Minv @ np.diag(law.P_plus), atol=1e-9 * np.abs(J).max())
    assert law.period == cycle.period and law.target == "limit_cycle"
    smc = _paper(model, cycle, "SMC-onset")
    assert smc.target == "stable_manifold" and smc.basis == "onset" and len(smc.projector) == 2
    assert smc.n_unstable == [1, 1] and smc.max_multiplier[0] == pytest.approx(6.658, abs=0.01)


def test_bad_settings_are_refused(model, cycle):
    T = cycle.period
    with pytest.raises(ValueError, match=r"w must lie in \(0, T/2\)"):
        it.LCC(model, cycle, P_LOW, 10.0, 500.0, 10.0, 0.003, 0.6 * T)
    with pytest.raises(ValueError, match=r"phi_on must lie in \[0, 1\)"):
        it.LCC(model, cycle, P_LOW, 10.0, 500.0, 10.0, 1.0, 0.1)
    with pytest.raises(ValueError, match="P_plus and D_plus must be >= 0"):
        it.SMC(model, cycle, P_LOW, 10.0, -500.0, 10.0, 0.003, 0.1)
    with pytest.raises(ValueError, match="no unstable Floquet mode"):
        it.SMC(model, cycle, 1500.0, 10.0, 500.0, 10.0, 0.003, 0.1)
    with pytest.raises(ValueError, match="basis must be 'onset'"):
        it.SMC(model, cycle, P_LOW, 10.0, 500.0, 10.0, 0.003, 0.1, basis="frozen")
    with pytest.raises(ValueError, match="cycles must be an integer >= 1"):
        it.run(model, cycle, _paper(model, cycle, "LCC"), 0)
    with pytest.raises(ValueError, match="controller must be 'SMC' or 'LCC'"):
        it.window_map(model, cycle, P_LOW, phi_on=[0.0], w=[0.1], controllers=("PID",), cycles=1)


def test_window_map_small(model, cycle):
    wm = it.window_map(model, cycle, P_LOW, phi_on=[0.003, 0.25], w=[0.05, 0.1], cycles=6, workers=2)
    assert wm.ratio["LCC"].shape == (2, 2) and wm.predicted["SMC"].shape == (2, 2)
    assert wm.ratio["LCC"][0, 1] == 1.0 and wm.predicted["LCC"][0, 1] == pytest.approx(0.708, abs=2e-3)
    assert np.all((wm.ratio["SMC"] >= 0) & (wm.ratio["SMC"] <= 1))
    # Linearly, LCC needs the long window at onset 0.003; 6 cycles are too few to see the short
    # one fall from 0.001 rad (it grows 3.3x a cycle).
    assert wm.predicted["LCC"][0, 0] > 1.0 > wm.predicted["LCC"][0, 1]
    made = it.WindowMap(np.array([0.0, 0.5]), np.array([0.02, 0.04, 0.08]),
                        ratio={"SMC": np.array([[0.1, 0.5, 1.0], [0.2, 1.0, 1.0]])})
    assert made.min_stabilizing_w("SMC") == 0.04


def test_linear_window_map_is_each_cells_linear_monodromy(model, cycle):
    # The map shares projectors and step products across cells; each value must be the cell's
    # own linear_monodromy to round-off (measured 1e-12; the unstable mode amplifies it).
    grid = fg._core.variational_grid(model, cycle, 0.0, floquet.VARIATIONAL_GRID_STEPS)
    cases = (("SMC", "onset", [0.003, 0.503, 0.95], [0.03, 0.1]), ("LCC", "onset", [0.003, 0.503, 0.95], [0.03, 0.1]),
             ("SMC", "phase", [0.003], [0.1]))
    for name, basis, phi, w in cases:
        m = it.linear_window_map(model, cycle, P_LOW, 10.0, phi, w, name, basis=basis, grid=grid)
        assert m.shape == (len(phi), len(w))
        for i, p in enumerate(phi):
            for j, ww in enumerate(w):
                law = _paper(model, cycle, name if name == "LCC" else f"SMC-{basis}", phi_on=p, w=ww)
                one = it.linear_monodromy(model, cycle, law, grid=grid).max_multiplier
                assert m[i, j] == pytest.approx(one, rel=1e-10), (name, basis, p, ww)
    # The paper's cell keeps the value the dense route gave (test above: 0.708, 0.615).
    assert m[0, 0] == pytest.approx(0.615, abs=2e-3)
    with pytest.raises(ValueError, match="controller must be 'SMC' or 'LCC'"):
        it.linear_window_map(model, cycle, P_LOW, phi_on=[0.0], w=[0.1], controller="PID")
    with pytest.raises(ValueError, match=r"w must lie in \(0, T/2\)"):
        it.linear_window_map(model, cycle, P_LOW, phi_on=[0.0], w=[cycle.period], controller="LCC", grid=grid)
