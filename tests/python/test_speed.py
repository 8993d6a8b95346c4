"""TrackingLaw's time-only part from the cycle's feed-forward table against the direct evaluation
(tests/cpp/test_speed_equivalence.cpp has the 10-cycle runs)."""

import numpy as np
import pytest

import flexgait as fg
from flexgait import protocol
from flexgait import _core, gait


@pytest.fixture(scope="module")
def default_cycle(model):
    return gait.reference_cycle(model, gait.default_gait())


# The table's U_ff error (feedforward_table.hpp): 7e-11 of its largest value on the designed gait,
# 9e-10 on the optimised one (the default: its HAT series of order 60 bends faster).
@pytest.mark.parametrize("name, relative, torque", [("designed", 1e-10, 2e-11), ("default", 2e-9, 5e-10)])
def test_table_agrees_with_direct_evaluation_through_the_seam(model, default_cycle, name, relative, torque):
    cycle = default_cycle if name == "default" else gait.reference_cycle(model, gait.designed_gait())
    err = cycle.feedforward_table_error
    assert err is not None and err["relative"] < relative and err["q"] < 1e-13
    fast = gait.TrackingLaw(model, cycle, 1500.0, 10.0, table=True)
    direct = gait.TrackingLaw(model, cycle, 1500.0, 10.0, table=False)
    assert fast.tabulated and not direct.tabulated
    assert gait.TrackingLaw(model, cycle, 1500.0, 10.0).tabulated  # the default: the table when there is one
    T = cycle.period
    t = np.concatenate([np.linspace(0.998 * T, 1.002 * T, 2001), np.linspace(0.0, T, 2001)])
    x = cycle.state(t)
    worst = 0.0
    for ti, xi in zip(t, x):
        uf, ud = _core.torque(fast, xi, ti), _core.torque(direct, xi, ti)
        assert not uf[:3].any()
        worst = max(worst, np.abs(uf - ud).max())
    assert worst < torque * model.body_weight
    # eq. (2.8) on the same grid
    assert np.abs(cycle.feedforward(model, t)[:, :3]).max() < 1e-6 * model.body_weight


def test_two_walking_cycles_table_vs_direct(model, default_cycle):
    cycle = default_cycle
    x0 = protocol.papers_start(cycle)
    runs = [fg.simulate(model, x0, (0, 2 * cycle.period), gait.TrackingLaw(model, cycle, 1500.0, 10.0, table=e), "euler")
            for e in (True, False)]
    assert all(r.success for r in runs)
    a, b = (np.asarray(r.x) for r in runs)
    scale = np.maximum(np.abs(b).max(axis=0), 1.0)
    # 4.7e-11 on the default gait (a hip rate; the table's U_ff error above, carried over two cycles)
    assert (np.abs(a - b).max(axis=0) / scale).max() <= 1e-10


def test_table_argument(model, default_cycle):
    with pytest.raises(TypeError, match="table must be True, False or None"):
        gait.TrackingLaw(model, default_cycle, 1500.0, 10.0, table=1)
    other = fg.make_model(mass_hat=model.parameters.mass_hat + 1.0)
    assert not gait.TrackingLaw(other, default_cycle, 1500.0, 10.0).tabulated  # built for another model: direct
    with pytest.raises(ValueError, match="no feed-forward table for this model"):
        gait.TrackingLaw(other, default_cycle, 1500.0, 10.0, table=True)
    assert not gait.TrackingLaw(model, default_cycle, 1500.0, 10.0, table=False).tabulated


def test_a_pickled_cycle_keeps_its_table(model, default_cycle):
    """Sweep workers receive x_r pickled: without the table their laws would run direct."""
    import pickle

    c2 = pickle.loads(pickle.dumps(default_cycle))
    assert c2.feedforward_table_error == default_cycle.feedforward_table_error
    a, b = gait.TrackingLaw(model, default_cycle, 1500.0, 10.0), gait.TrackingLaw(model, c2, 1500.0, 10.0)
    assert b.tabulated
    for t in (0.0, 0.3, default_cycle.period * 0.999):
        x = default_cycle.state(t)
        assert np.array_equal(_core.torque(a, x, t), _core.torque(b, x, t))
    state = list(default_cycle.__getstate__())
    ff = list(state[8])
    ff[3] = ff[3][:-8]  # a truncated coefficient block
    state[8] = tuple(ff)
    with pytest.raises(ValueError, match="feed-forward table"):
        gait.ReferenceCycle.__new__(gait.ReferenceCycle).__setstate__(tuple(state))
