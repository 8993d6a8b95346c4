"""Floquet analysis from Python: both monodromy routes, the unit multiplier, classification."""

import numpy as np
import pytest

import flexgait as fg
from flexgait import floquet, gait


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
    u = f.analysis.unit_index
    assert abs(f.multipliers[u] - 1) < 1e-8
    assert abs(f.vectors[1, u]) == pytest.approx(1.0, abs=1e-8)
    assert f.stable and f.max_multiplier < 0.97
    np.testing.assert_allclose(f.monodromy, A, rtol=0, atol=1e-12 * np.abs(A).max())


def test_classification_and_phase_independence(model, cycle):
    weak = floquet.floquet(model, cycle, 50.0)
    assert not weak.stable and weak.analysis.n_unstable >= 1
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
    lost = [e for e in locus.events if e["detail"] == "leaves the unit circle"]
    assert lost and 0 < lost[0]["p"] < 1500
    from flexgait import plots

    for fig in (plots.stability_map_sections(smap), plots.root_locus_plot(locus)):
        fig.savefig(tmp_path / "f.png")
    phases, vecs, mult = floquet.eigenvector_phase_scan(model, cycle, 1500.0, phases=[0.0, 0.5], steps=1000)
    assert vecs.shape == (2, 3, 18)
    plots.eigenvector_phase_plot(phases, vecs).savefig(tmp_path / "v.png")
    t, c, strobe, fl = floquet.coefficient_traces(model, cycle, 1500.0, cycles=2)
    assert c.shape == (len(t), 18) and abs(c[strobe[-1], 0]) < abs(c[0, :3]).max() + 1e-3
    plots.coefficient_trace_plot(t, c, strobe).savefig(tmp_path / "c.png")
