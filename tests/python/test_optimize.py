"""flexgait.optimize: dynamically consistent gaits by collocation of eq. (2.8) (docs/optimize.md).

Small problems only (CI time): the knee-bend reference at low order, where the HAT motion is
smooth; the full solve from the normative curves is bench/bench_optimize.py.
"""

import json
import os

import numpy as np
import pytest

import flexgait as fg
from flexgait import _core, fit_gait, gait

casadi = pytest.importorskip("casadi")
from flexgait import optimize  # noqa: E402

NORMATIVE = gait.NORMATIVE_DATA  # shipped with the package (data/README.md)


@pytest.fixture(scope="module")
def model():
    return fg.make_model()


@pytest.fixture(scope="module")
def knee_bend_solution(model):
    kb = gait.knee_bend_reference(model)
    # a target the knee bends do not meet: 3 deg more knee flexion in both limbs (which bend in
    # phase); the optimiser must move the HAT so that it stays unactuated
    j = kb.joints
    knee = [gait.FourierSeries(kb.period, s.a0 + np.radians(3.0), list(s.a), list(s.b)) for s in (j[1], j[4])]
    target = gait.JointReference(kb.period, [j[0], knee[0], j[2], j[3], knee[1], j[5]])
    return optimize.optimize(model, target, warm_start=kb, order=6, hat_order=8)


def test_inverse_dynamics_jacobian_matches_the_core_and_finite_differences(model):
    cyc_ref = gait.knee_bend_reference(model)
    orbit = gait.constraint_orbit(model, cyc_ref)
    cycle = gait.reference_cycle(model, cyc_ref, orbit, samples=256)
    t = np.linspace(0.0, cyc_ref.period, 5, endpoint=False)
    q, qd, qdd = cycle.evaluate(t)
    U, dU = _core.inverse_dynamics_jacobian(model, q, qd, qdd)
    assert U.shape == (5, 9) and dU.shape == (5, 9, 27)
    for i in range(5):
        assert np.allclose(U[i], fg.inverse_dynamics(model, q[i], qd[i], qdd[i]), rtol=1e-12, atol=1e-9)
    # central differences in every input column of one sample
    h = 1e-6
    fd = np.zeros((9, 27))
    for c in range(27):
        args = [q[2:3].copy(), qd[2:3].copy(), qdd[2:3].copy()]
        args[c // 9][0, c % 9] += h
        up = _core.inverse_dynamics_jacobian(model, *args)[0][0]
        args[c // 9][0, c % 9] -= 2 * h
        down = _core.inverse_dynamics_jacobian(model, *args)[0][0]
        fd[:, c] = (up - down) / (2 * h)
    assert np.abs(fd - dU[2]).max() <= 1e-5 * max(1.0, np.abs(dU[2]).max())
    F, dF, P, dP, V, dV = _core.contact_jacobian(model, q, qd)
    assert np.allclose(F, fg.contact_forces(model, q, qd))
    assert dF.shape == (5, 4, 2, 18) and dP.shape == dV.shape == dF.shape


def test_optimiser_drives_the_hat_rows_to_zero_on_a_fine_grid(model, knee_bend_solution):
    r = knee_bend_solution
    assert r.success, r.status
    assert r.n_variables == 3 * 17 + 6 * 13 + 1 and r.n_constraints == 3 * 17
    assert r.max_hat_residual <= 1e-9
    assert r.max_hat_residual_fine <= 1e-6  # between collocation times, not only at them
    # the knee moved towards the target (3 deg more flexion) but the motion stays consistent
    kb = gait.knee_bend_reference(model)
    t = np.linspace(0.0, kb.period, 50, endpoint=False)
    dk = np.degrees(r.reference.evaluate(t)[0][:, 1] - kb.evaluate(t)[0][:, 1])
    assert 2.0 < dk.mean() < 3.5


def test_output_is_a_gait_file_whose_orbit_converges_from_hat_start(model, knee_bend_solution, tmp_path):
    r = knee_bend_solution
    assert r.orbit.converged, r.orbit.message
    path = tmp_path / "optimised.json"
    r.reference.save(str(path))
    data = json.loads(path.read_text())
    assert "hat_start" in data and len(data["joints"]["knee_left"]["a"]) == 6
    loaded = gait.load_gait(path)
    orbit = gait.constraint_orbit(model, loaded)
    assert orbit.converged and orbit.newton_iterations == 0
    cycle = gait.reference_cycle(model, loaded, orbit, samples=1024)
    t = np.linspace(0.0, loaded.period, 400, endpoint=False)
    # eq. (2.8) on the result through the downstream machinery
    assert np.abs(cycle.feedforward(model, t)[:, :3]).max() / model.body_weight < 1e-6
    # the series' HAT is the constraint model's own motion
    A, _, _ = optimize._Basis(r.period, r.order, r.hat_order).matrices(t)
    hat = (A @ r.coefficients)[:, [0, 2]]
    assert np.abs(cycle.evaluate(t)[0][:, [0, 2]] - hat).max() < 1e-6


def test_departure_table_names_joint_and_phase(knee_bend_solution, model):
    kb = gait.knee_bend_reference(model)
    ph = np.linspace(0.0, 1.0, 40, endpoint=False)
    q = kb.evaluate(ph * kb.period)[0]
    table = optimize.departure_table(knee_bend_solution.reference, ph, {"knee_left": q[:, 1], "hip_left": q[:, 2]})
    assert [row[0] for row in table] == ["knee_left", "hip_left"]
    assert 2.0 < table[0][1] < 3.5 and 0.0 <= table[0][3] < 1.0
    lines = optimize.departure_lines(table)
    assert len(lines) == 3 and optimize.gait_phase_name(table[0][3]) in lines[1]


def test_bad_input_gives_value_errors_naming_the_argument(model):
    ph = np.linspace(0.0, 1.0, 51)[:-1]
    ang = {"ankle_left": 0.1 * np.sin(2 * np.pi * ph), "knee_left": 0.3 + 0.2 * np.cos(2 * np.pi * ph),
           "hip_left": 0.2 * np.cos(2 * np.pi * ph)}
    bad = dict(ang, knee_left=np.where(ph == ph[10], np.nan, ang["knee_left"]))
    with pytest.raises(ValueError, match="knee_left.*non-finite"):
        optimize.target_from_samples(ph, bad, 1.135)
    ramp = dict(ang, hip_left=np.linspace(0.0, 0.5, len(ph)))
    with pytest.raises(ValueError, match="hip_left.*not periodic"):
        optimize.target_from_samples(ph, ramp, 1.135)
    with pytest.raises(ValueError, match="period"):
        optimize.target_from_samples(ph, ang, 0.0)
    with pytest.raises(ValueError, match="missing joint 'hip_left'"):
        optimize.target_from_samples(ph, {k: ang[k] for k in ("ankle_left", "knee_left")}, 1.135)
    kb = gait.knee_bend_reference(model)
    with pytest.raises(ValueError, match="period"):
        optimize.optimize(model, kb, period=-1.0)
    with pytest.raises(ValueError, match="collocation"):
        optimize.optimize(model, kb, order=2, hat_order=2, collocation=200)
    with pytest.raises(ValueError, match="speed"):
        optimize.optimize(model, kb, speed=(1.4, 1.1))
    with pytest.raises(ValueError, match="weights"):
        optimize.optimize(model, kb, weights={"elbow": 1.0})
    with pytest.raises(TypeError, match="target"):
        optimize.optimize(model, "normative")


def test_fit_gait_optimize_rejects_bad_csv(tmp_path, capsys):
    out = tmp_path / "g.json"
    wrong = tmp_path / "wrong.csv"
    wrong.write_text("phase,elbow_deg\n0,1\n0.5,2\n")
    assert fit_gait.main([str(wrong), "--optimize", "-o", str(out)]) == 2
    assert "elbow_deg" in capsys.readouterr().err
    nan = tmp_path / "nan.csv"
    rows = ["phase,ankle_left_deg,knee_left_deg,hip_left_deg"] + [
        f"{p:.3f},{5 * np.sin(2 * np.pi * p):.3f},{'nan' if i == 7 else 20 + 10 * np.cos(2 * np.pi * p)},"
        f"{15 * np.cos(2 * np.pi * p):.3f}" for i, p in enumerate(np.linspace(0, 1, 40, endpoint=False))]
    nan.write_text("\n".join(rows) + "\n")
    assert fit_gait.main([str(nan), "--optimize", "-o", str(out)]) == 2
    assert "knee_left_deg" in capsys.readouterr().err
    assert fit_gait.main([str(nan), "--optimize", "--period", "0", "-o", str(out)]) == 2
    assert "--period" in capsys.readouterr().err
    assert not out.exists()


def test_fit_gait_optimize_writes_a_consistent_gait_and_the_departure_table(tmp_path, capsys, model):
    # one column per joint with a phase column: the knee bends (both limbs in phase), small orders
    kb = gait.knee_bend_reference(model)
    ph = np.linspace(0.0, 1.0, 60, endpoint=False)
    q = np.degrees(kb.evaluate(ph * kb.period)[0])
    src = tmp_path / "bends.csv"
    lines = ["phase," + ",".join(f"{j}_deg" for j in gait.JOINTS)]
    lines += [f"{p:.6f}," + ",".join(f"{v:.6f}" for v in row) for p, row in zip(ph, q)]
    src.write_text("\n".join(lines) + "\n")
    out = tmp_path / "bends.json"
    assert fit_gait.main([str(src), "--optimize", "--order", "6", "--hat-order", "8", "--warm-start", "knee-bend",
                          "--period", str(kb.period), "-o", str(out)]) == 0
    text = capsys.readouterr().out
    assert "departure of the consistent gait from the data" in text and "knee_right" in text
    ref = gait.load_gait(out)
    orbit = gait.constraint_orbit(model, ref)
    assert orbit.converged and orbit.newton_iterations == 0


def test_shipped_normative_gait_walks_and_is_stable_at_1500(model):
    """The gait optimised from the normative curves (python -m flexgait.optimize, docs/optimize.md):
    the targets it meets are asserted; those it does not are stated in docs/optimize.md."""
    from flexgait import floquet, measures

    ref = gait.gait_from_argument(model, "normative")
    assert ref.hat_start is not None and ref.period == fg.PAPER_PERIOD
    orbit = gait.constraint_orbit(model, ref)
    assert orbit.converged and orbit.newton_iterations == 0
    cycle = gait.reference_cycle(model, ref, orbit)
    t = np.linspace(0.0, ref.period, 1000, endpoint=False)
    assert np.abs(cycle.feedforward(model, t)[:, :3]).max() / model.body_weight < 1e-6  # eq. (2.8)
    if os.path.isfile(NORMATIVE):
        m = measures.measure_walking(model, ref, orbit, NORMATIVE)
        assert all(v <= 5.0 for v in m.rms_vs_normative_deg.values()), m.rms_vs_normative_deg
        first, valley, second = m.grf_peaks
        assert 1.05 <= first <= 1.25 and 1.05 <= second <= 1.25 and 0.65 <= valley <= 0.85
        assert m.stance_slip <= 2e-3 and m.min_swing_clearance >= 1e-2
        q = cycle.evaluate(t)[0]
        u = t / ref.period
        assert np.degrees(q[(u >= 0.12) & (u <= 0.31), 4]).max() <= 20.0  # stance knee
        assert 0.025 <= np.ptp(q[:, 2]) <= 0.05  # HAT CoM vertical excursion
    mult = floquet.floquet(model, cycle, 1500.0).multipliers
    rest = np.delete(mult, np.argmin(np.abs(mult - 1.0)))  # without the x translation's unit multiplier
    assert np.abs(rest).max() <= 0.9


def test_fit_gait_optimize_defaults_are_the_normative_recipe():
    # fit_gait --optimize --normative reproduces the shipped gait: its defaults are the recipe
    assert fit_gait.NORMATIVE_RECIPE is optimize.NORMATIVE_RECIPE


def test_from_the_designed_gait_to_its_own_curves_converges_to_a_stationary_point(model):
    # the default (designed) gait as warm start and target: Gauss-Newton reaches a KKT point
    r = optimize.optimize(model, gait.default_gait(), order=16, hat_order=60)
    assert r.success and r.iterations <= 30, r.lines()
    assert r.kkt_residual < 1e-4, r.kkt_residual
    assert r.max_hat_residual <= 1e-9 and r.max_hat_residual_fine < 1e-2
    assert r.orbit.converged and r.orbit.newton_iterations <= 3


def test_ipopt_route_and_the_contact_terms_on_the_knee_bends(model):
    kb = gait.knee_bend_reference(model)
    j = kb.joints
    knee = [gait.FourierSeries(kb.period, s.a0 + np.radians(3.0), list(s.a), list(s.b)) for s in (j[1], j[4])]
    target = gait.JointReference(kb.period, [j[0], knee[0], j[2], j[3], knee[1], j[5]])
    r = optimize.optimize(model, target, warm_start=kb, order=6, hat_order=8, method="ipopt", max_iter=200, tol=1e-6,
                          between_weight=0.0)  # IPOPT's quasi-Newton Hessian does not resolve that stiff penalty
    assert r.success and r.method == "ipopt", r.lines()
    assert r.max_hat_residual <= 1e-8 and r.orbit.converged
    # the contact terms through Gauss-Newton: the knee bends' feet stay put under a no-slip term
    r = optimize.optimize(model, kb, warm_start=kb, order=6, hat_order=8, slip_weight=1.0, grf_weight=1.0,
                          grf_template=lambda phase: 0.5 + 0.0 * phase)
    assert r.success and r.max_hat_residual <= 1e-9, r.lines()
    with pytest.raises(ValueError, match="clearance"):
        optimize.optimize(model, kb, warm_start=kb, order=6, hat_order=8, clearance=(0.01, 0.7, 0.9))


def test_new_bindings_name_bad_arguments(model):
    q = np.zeros((2, 9))
    q[:, 2] = 1.0
    with pytest.raises(ValueError, match="qdd"):
        _core.inverse_dynamics_jacobian(model, q, q, np.zeros((3, 9)))
    bad = q.copy()
    bad[1, 4] = np.nan
    with pytest.raises(ValueError, match="q has a non-finite entry 4"):
        _core.inverse_dynamics_jacobian(model, bad, q, q)
    with pytest.raises(ValueError, match="omega"):
        _core.contact_jacobian(model, q, np.zeros((2, 8)))
