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
