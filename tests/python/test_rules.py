"""Rules written once and what their copies used to get wrong: the orbit's start, cycle indices
from the law's period, eq. (2.8) through the period seam, the option classes, Python torque
laws and Ctrl-C."""

import os
import pickle
import signal
import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest

import flexgait as fg
from flexgait import protocol
from flexgait import floquet, gait

from conftest import default_sigint


@pytest.fixture(scope="module")
def default_cycle(model):
    return gait.reference_cycle(model, gait.default_gait())


def test_the_one_liner_finds_the_default_orbit(model, default_cycle):
    # Passing options no longer drops the "hat_start: no transient cycles" rule.
    orbit = gait.constraint_orbit(model, gait.default_gait(), options=fg.OrbitOptions(rtol=1e-12, tolerance=1e-9))
    assert orbit.converged and orbit.newton_iterations == 0
    assert default_cycle.speed == pytest.approx(1.120, abs=1e-3)  # the normative gait (docs/optimize.md)
    with pytest.raises(TypeError, match="unknown option 'speed'"):
        gait.constraint_orbit(model, gait.default_gait(), speed=1.0)


def test_cycle_indices_use_the_laws_period(model):
    ref = gait.knee_bend_reference(model, 0.8)
    cycle = gait.reference_cycle(model, ref)
    law = gait.TrackingLaw(model, cycle, 100.0, 10.0)
    assert law.period == 0.8
    x0 = protocol.papers_start(cycle)
    r = fg.simulate(model, x0, (0, 5), law, "cvode")
    assert r.status == "fall" and 2.4 < r.t_final < 3.2
    assert r.fall_cycle == int(np.floor(r.t_final / 0.8)) == 3  # the paper's T would say 2
    assert all(e.cycle == int(np.floor(e.t / 0.8 + 1e-12)) for e in r.events)
    # A law with no cycle: no cycle index unless one is asked for.
    x = fg.standing_state(model)
    x[2] += 0.01
    hold = fg.PDControl(x[:9], 1500.0, 10.0)
    r = fg.simulate(model, x, (0, 0.2), hold, "cvode")
    assert r.events and all(e.cycle == -1 for e in r.events)
    r = fg.simulate(model, x, (0, 0.2), hold, "cvode", cycle_period=0.05, phase0=0.5)
    assert [e.cycle for e in r.events] == [int(np.floor(0.5 + e.t / 0.05 + 1e-12)) for e in r.events]


@pytest.mark.parametrize("samples", [4096, 8192])
def test_eq_2_8_through_the_seam(model, default_cycle, samples):
    cycle = default_cycle if samples == 4096 else gait.reference_cycle(model, gait.default_gait(), samples=samples)
    T = cycle.period
    t = np.concatenate([np.linspace(0.998 * T, 1.002 * T, 40001), np.linspace(0.0, T, 20001), [T, 2 * T, -1e-9]])
    u = np.abs(cycle.feedforward(model, t)[:, :3]).max(axis=1) / model.body_weight
    assert u.max() < 1e-6, f"max |U_ff HAT| {u.max():.3g} BW at phase {t[u.argmax()] / T:.6f}"


def test_option_classes_carry_one_set_of_defaults():
    info = {i["name"]: i for i in fg.SimulationOptions.info()}
    o = fg.SimulationOptions()
    for name, i in info.items():
        assert getattr(o, name) == i["default"], name
        assert f"{name} :" in fg.simulate.__doc__
    assert o.method == "euler" and o.dt == 1e-5 and o.cycle_period == 0.0
    assert fg.MonodromyOptions().rtol == 1e-10 and fg.OrbitOptions().transient_cycles == -1
    with pytest.raises(TypeError, match="unknown simulation option 'dtt'; known: dt, rtol"):
        fg.SimulationOptions(dtt=1e-4)
    with pytest.raises(TypeError, match="dt must be a number, got str"):
        fg.SimulationOptions(dt="1e-4")
    with pytest.raises(TypeError, match="record_events must be True or False, got int"):
        fg.SimulationOptions(record_events=1)
    with pytest.raises(TypeError, match="max_steps must be an integer, got float"):
        fg.SimulationOptions(max_steps=1.5)
    with pytest.raises(ValueError, match=r"dt must be finite and > 0, got -1e-05"):
        fg.SimulationOptions(dt=-1e-5)
    with pytest.raises(ValueError, match="rtol must be finite and > 0, got 0"):
        fg.MonodromyOptions(rtol=0.0)
    with pytest.raises(ValueError, match="method must be 'euler', 'rk4' or 'cvode', got 'rk45'"):
        fg.SimulationOptions(method="rk45")
    with pytest.raises(TypeError, match="simulate: unknown option 'dtt'"):
        fg.simulate(fg.make_model(), np.zeros(18), (0, 1), fg.PDControl(np.zeros(9), 0.0, 0.0), dtt=1.0)
    o = fg.SimulationOptions(method="cvode", rtol=1e-9, t_eval=[0.0, 0.5], fall=fg.FallCriteria(max_tilt=0.5))
    back = pickle.loads(pickle.dumps(o))
    assert repr(back) == repr(o) and back.t_eval == [0.0, 0.5] and back.fall.max_tilt == 0.5
    orbit_opt = pickle.loads(pickle.dumps(fg.OrbitOptions(start_speed=1.2)))
    assert orbit_opt.start_speed == 1.2


def test_options_object_and_keywords(model):
    x = fg.standing_state(model)
    x[2] += 0.01
    hold = fg.PDControl(x[:9], 1500.0, 10.0)
    opt = fg.SimulationOptions(method="rk4", dt=1e-4, sample_dt=0.0)
    a = fg.simulate(model, x, (0, 0.1), hold, options=opt)
    b = fg.simulate(model, x, (0, 0.1), hold, "rk4", dt=1e-4, sample_dt=0.0)
    np.testing.assert_array_equal(a.x_final, b.x_final)
    assert a.n_steps == 1000 and opt.method == "rk4"  # the options object is not changed by keywords
    c = fg.simulate(model, x, (0, 0.1), hold, options=opt, dt=2e-4)
    assert c.n_steps == 500 and opt.dt == 1e-4


def _python_pd(q_ref, P, D):
    P, D = np.asarray(P, float), np.asarray(D, float)

    def torque(q, w, t):
        return P * (q_ref - q) + D * (0.0 - w)

    def jacobian(q, w, t):
        return np.hstack([-np.diag(P), -np.diag(D)])

    return torque, jacobian


def test_python_law_matches_the_cpp_law(model):
    x = fg.standing_state(model)
    x[2] += 0.01
    hold = fg.PDControl(x[:9], 1500.0, 10.0)
    torque, jacobian = _python_pd(x[:9], hold.P, hold.D)
    with_jac = fg.PythonLaw(torque, jacobian)
    fd = fg.PythonLaw(torque)
    np.testing.assert_allclose(fg.rhs(model, with_jac, x), fg.rhs(model, hold, x), rtol=1e-13, atol=1e-9)
    J = fg.rhs_jacobian(model, hold, x)
    np.testing.assert_allclose(fg.rhs_jacobian(model, with_jac, x), J, rtol=0, atol=1e-9 * np.abs(J).max())
    np.testing.assert_allclose(fg.rhs_jacobian(model, fd, x), J, rtol=0, atol=1e-6 * np.abs(J).max())
    ref = fg.simulate(model, x, (0, 0.05), hold, "euler", sample_dt=0)
    r = fg.simulate(model, x, (0, 0.05), with_jac, "euler", sample_dt=0)
    np.testing.assert_allclose(r.x_final, ref.x_final, rtol=0, atol=1e-10)
    ref = fg.simulate(model, x, (0, 0.05), hold, "cvode", sample_dt=0)
    for law in (with_jac, fd):
        r = fg.simulate(model, x, (0, 0.05), law, "cvode", sample_dt=0)
        assert r.success and r.n_jacobian > 0
        np.testing.assert_allclose(r.x_final, ref.x_final, rtol=0, atol=1e-7)
    Phi, info = floquet.monodromy(model, with_jac, x, 0.0, 0.02, "variational")
    Phi_ref, _ = floquet.monodromy(model, hold, x, 0.0, 0.02, "variational")
    np.testing.assert_allclose(Phi, Phi_ref, rtol=0, atol=1e-7 * np.abs(Phi_ref).max())


def test_python_law_errors_reach_the_caller(model):
    x = fg.standing_state(model)

    def broken(q, w, t):
        if t > 0.01:
            raise ZeroDivisionError("the law failed at t > 0.01")
        return np.zeros(9)

    for method in ("euler", "cvode"):
        with pytest.raises(ZeroDivisionError, match="the law failed"):
            fg.simulate(model, x, (0, 0.1), fg.PythonLaw(broken), method)
    with pytest.raises(ValueError, match=r"must return shape \(9,\), got \(3,\)"):
        fg.rhs(model, fg.PythonLaw(lambda q, w, t: np.zeros(3)), x)
    with pytest.raises(ValueError, match="non-finite entry 4 \\(knee_left\\)"):
        fg.rhs(model, fg.PythonLaw(lambda q, w, t: np.where(np.arange(9) == 4, np.nan, 0.0)), x)
    with pytest.raises(TypeError, match="torque must be callable"):
        fg.PythonLaw(3.0)
    law = fg.PythonLaw(lambda q, w, t: np.zeros(9), period=0.5)
    assert law.period == 0.5


_CTRL_C_CHILD = textwrap.dedent("""
    import sys, time
    import numpy as np
    import flexgait as fg
    from flexgait import gait
    model = fg.make_model()
    cycle = gait.reference_cycle(model, gait.default_gait())
    law = gait.TrackingLaw(model, cycle, 1500.0, 10.0)
    x0 = cycle.state(0.0)
    print("ready", flush=True)
    t0 = time.perf_counter()
    try:
        fg.simulate(model, x0, (0, 600 * cycle.period), law, sys.argv[1], sample_dt=0.01)
    except KeyboardInterrupt:
        print(f"interrupted after {time.perf_counter() - t0:.2f} s", flush=True)
        sys.exit(3)
    print("finished", flush=True)
""")


def _interrupt(code: str, *args: str, after: float) -> tuple[int, str, float]:
    """Runs ``code`` in a child Python, sends it SIGINT ``after`` seconds after it prints
    "ready", returns (exit code, its output, seconds from the signal to its exit)."""
    child = subprocess.Popen([sys.executable, "-c", code, *args], stdout=subprocess.PIPE, text=True, cwd="/tmp",
                             env=dict(os.environ), preexec_fn=default_sigint)
    try:
        assert child.stdout.readline().strip() == "ready"
        time.sleep(after)
        sent = time.perf_counter()
        child.send_signal(signal.SIGINT)
        out, _ = child.communicate(timeout=60)
        return child.returncode, out, time.perf_counter() - sent
    finally:
        child.kill()


@pytest.mark.parametrize("method", ["euler", "cvode"])
def test_ctrl_c_stops_a_long_run(method):
    code, out, waited = _interrupt(_CTRL_C_CHILD, method, after=1.0)
    assert code == 3, out
    assert "interrupted after" in out
    assert waited < 2.0  # the 600-cycle run itself takes 5-120 s


_CTRL_C_MAP_CHILD = textwrap.dedent("""
    import sys, time
    import numpy as np
    import flexgait as fg
    from flexgait import floquet, gait
    model = fg.make_model()
    cycle = gait.reference_cycle(model, gait.default_gait())
    grid = floquet.variational_grid(model, cycle)
    axis = np.linspace(0.0, 1500.0, 16)
    print("ready", flush=True)
    t0 = time.perf_counter()
    try:
        floquet.stability_map(model, cycle, axis, axis, axis, grid=grid)  # 4096 cells: ~15 s on 2 cores
    except KeyboardInterrupt as err:
        m = err.partial.max_multiplier
        done = np.isfinite(m)
        print(f"interrupted after {time.perf_counter() - t0:.2f} s with {done.sum()} cells", flush=True)
        # the kept cells are the map's own values
        a = floquet.stability_map(model, cycle, err.partial.Pa[[0]], err.partial.Pk[[0]], err.partial.Ph[[0]], grid=grid)
        ok = (not done[0, 0, 0]) or abs(a.max_multiplier[0, 0, 0] - m[0, 0, 0]) < 1e-12
        sys.exit(3 if ok and 0 < done.sum() < m.size else 4)
    print("finished", flush=True)
""")


def test_ctrl_c_keeps_the_finished_cells_of_a_stability_map():
    code, out, waited = _interrupt(_CTRL_C_MAP_CHILD, after=1.5)
    assert code == 3, out
    assert "interrupted after" in out and waited < 3.0


_CTRL_C_OPTIMIZE_CHILD = textwrap.dedent("""
    import numpy as np
    import flexgait as fg
    from flexgait import gait
    from flexgait.design import optimize
    model = fg.make_model()
    kb = gait.knee_bend_reference(model)
    print("ready", flush=True)
    # the stability term near its bound: every iteration forms a finite-difference gradient
    r = optimize.optimize(model, kb, warm_start=kb, order=6, hat_order=8, max_iter=100000, tol=1e-300,
                          multiplier_bounds=[(1500.0, 10.0, None, 0.5)], stability_steps=200, find_orbit=False)
    print(r.status, r.iterations, np.isfinite(r.coefficients).all(), flush=True)
""")


def test_ctrl_c_ends_an_optimisation_with_its_last_iterate():
    code, out, waited = _interrupt(_CTRL_C_OPTIMIZE_CHILD, after=3.0)
    assert code == 0, out
    status, iterations, finite = out.split()[-3:]
    assert status == "User_Interrupt" and int(iterations) >= 1 and finite == "True", out
    assert waited < 5.0
