"""flexgait.simulate: the solve_ivp-like result, events, falls and errors from Python."""

import sys
import threading
import time

import numpy as np
import pytest

import flexgait as fg


@pytest.fixture(scope="module")
def drop(model):
    x0 = fg.standing_state(model)
    x0[2] += 0.02
    return x0, fg.PDControl(x0[:9], P=(1500, 1500, 1500), D=10.0)


@pytest.mark.parametrize("method", ["euler", "rk4", "cvode"])
def test_result_like_solve_ivp(model, drop, method):
    x0, law = drop
    t_eval = np.linspace(0.0, 0.5, 11)
    r = fg.simulate(model, x0, (0.0, 0.5), law, method, t_eval=t_eval)
    assert r.success and r.status == "success" and r.status_code == 0
    np.testing.assert_array_equal(r.t, t_eval)
    assert r.x.shape == (11, 18) and r.y.shape == (18, 11)
    np.testing.assert_array_equal(r.x[0], x0)
    assert r.t_final == 0.5
    np.testing.assert_allclose(r.x[-1], r.x_final, rtol=0, atol=1e-12)
    assert r.n_steps > 0 and r.n_rhs >= r.n_steps and r.wall_time > 0
    if method == "cvode":
        assert r.n_jacobian > 0
    # The soles start h above the ground and land at sqrt(2 h / g) (free fall, joints held).
    pos, _ = fg.contact_points(model, x0[:9], x0[9:])
    h = pos[:, 1].min()
    strikes = r.event_times("foot_strike")
    assert len(strikes) == 2
    assert strikes == pytest.approx(np.sqrt(2 * h / 9.8), abs={"euler": 1e-5, "rk4": 1e-9, "cvode": 1e-7}[method])
    kinds = {e.kind for e in r.events}
    assert {"touchdown", "foot_strike"} <= kinds


def test_methods_agree(model, drop):
    x0, law = drop
    ref = fg.simulate(model, x0, (0, 0.3), law, "cvode", rtol=1e-10, atol=1e-12, sample_dt=0)
    eu = fg.simulate(model, x0, (0, 0.3), law, "euler", dt=1e-5, sample_dt=0)
    rk = fg.simulate(model, x0, (0, 0.3), law, "rk4", dt=1e-5, sample_dt=0)
    assert np.abs(rk.x_final - ref.x_final).max() < 1e-6
    assert np.abs(eu.x_final - ref.x_final).max() < 1e-3


def test_fall_status_and_cycle(model):
    x0 = fg.standing_state(model)
    x0[[4, 7]] = 0.2
    limp = fg.PDControl(x0[:9], P=0.0, D=0.0)
    r = fg.simulate(model, x0, (0, 5), limp, "cvode", phase0=0.9, cycle_period=1.135)
    assert r.status == "fall" and not r.success
    assert r.fall_cycle == int(np.floor(0.9 + r.t_final / 1.135)) == 1
    assert r.events[-1].kind == "fall" and r.events[-1].cycle == r.fall_cycle
    assert "fall at t =" in r.message and r.t_final < 5
    assert r.t[-1] <= r.t_final
    # Criteria can be loosened: with no HAT-height criterion it goes on until a knee lands.
    r2 = fg.simulate(model, x0, (0, 5), limp, "cvode", fall=fg.FallCriteria(min_hat_height=-10.0))
    assert r2.status == "fall" and r2.t_final > r.t_final
    assert "knee touched the ground" in r2.message or "hip touched the ground" in r2.message, r2.message


def test_divergence_is_a_status(model, drop):
    x0, law = drop
    r = fg.simulate(model, x0, (0, 2), law, "euler", dt=5e-3, fall=fg.FallCriteria(enabled=False))
    assert r.status == "diverged" and "diverged at t =" in r.message
    assert np.all(np.isfinite(r.x_final)) and np.all(np.isfinite(r.x))


def test_bad_input(model, drop):
    x0, law = drop
    with pytest.raises(ValueError, match=r"x0 must have shape \(18,\), got \(17,\)"):
        fg.simulate(model, x0[:17], (0, 1), law)
    with pytest.raises(ValueError, match="method must be 'euler', 'rk4' or 'cvode', got 'rk45'"):
        fg.simulate(model, x0, (0, 1), law, "rk45")
    with pytest.raises(ValueError, match="dt must be finite and > 0"):
        fg.simulate(model, x0, (0, 1), law, dt=-1e-5)
    with pytest.raises(ValueError, match="must not be before t_start"):
        fg.simulate(model, x0, (1, 0), law)
    with pytest.raises(ValueError, match="rtol must be finite and > 0"):
        fg.simulate(model, x0, (0, 1), law, "cvode", rtol=0.0)
    with pytest.raises(ValueError, match="atol"):
        fg.simulate(model, x0, (0, 1), law, "cvode", atol=np.nan)
    with pytest.raises(ValueError, match="t_span must be"):
        fg.simulate(model, x0, (0, 1, 2), law)
    bad = x0.copy()
    bad[10] = np.inf
    with pytest.raises(ValueError, match=r"initial state x0 has a non-finite entry 10 \(dx\)"):
        fg.simulate(model, bad, (0, 1), law)


def _progress_during(call):
    """(ticks of a Python counting thread while ``call`` runs, ticks it makes in as long a time
    while this thread sleeps). Only ticks stamped strictly inside the call count: a call that
    holds the GIL leaves the counter none (it cannot run Python code at all), one that releases
    it lets the counter run on the other core at about its idle rate."""
    stamps = []
    done = threading.Event()

    def count():
        clock = time.perf_counter
        while not done.is_set():
            stamps.append(clock())

    th = threading.Thread(target=count)
    th.start()
    try:
        time.sleep(0.05)  # the counter is running
        t0 = time.perf_counter()
        call()
        t1 = time.perf_counter()
        time.sleep(t1 - t0)  # idle: the counter alone
        t2 = time.perf_counter()
    finally:
        done.set()
        th.join()
    # Leave out the ends of the call: between the stamp and the call (and between the call's
    # return and the next stamp) the interpreter may hand the GIL to the counter for a switch
    # interval or two.
    trim = 10 * sys.getswitchinterval()
    assert t1 - t0 > 4 * trim, f"the call took {t1 - t0:.3f} s: too short to probe"
    st = np.asarray(stamps)
    n_during = np.count_nonzero((st > t0 + trim) & (st < t1 - trim))
    n_idle = np.count_nonzero((st > t1 + trim) & (st < t2 - trim))
    return int(n_during), int(n_idle)


def test_gil_is_released(model, drop):
    x0, law = drop
    during, idle = _progress_during(lambda: fg.simulate(model, x0, (0, 8.0), law, "euler", sample_dt=0))  # 8e5 steps
    assert idle > 1000
    # with two cores the counter keeps most of its idle pace; held, it would make none
    assert during > 0.2 * idle, (during, idle)


def test_gil_probe_sees_a_held_gil():
    """The probe itself: sum over a range runs in C without ever releasing the GIL."""
    during, idle = _progress_during(lambda: sum(range(20_000_000)))
    assert idle > 1000 and during < 0.02 * idle, (during, idle)
