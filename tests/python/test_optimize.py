"""flexgait.design.optimize: dynamically consistent gaits by collocation of eq. (2.8)
(docs/optimize.md), its one declaration of settings (Options) and the fit-gait command.

Small problems only (CI time): the knee-bend reference at low order, where the HAT motion is
smooth; the full solve from the normative curves is bench/bench_optimize.py.
"""

import json
import os
import pathlib
import re

import numpy as np
import pytest

import flexgait as fg
from flexgait import experiments
from flexgait import _core, cli, gait

casadi = pytest.importorskip("casadi")
from flexgait.design import optimize  # noqa: E402
from flexgait.design.optimize import options, recipe, stability, terms, transcription  # noqa: E402
from flexgait.protocol.paper import PAPER_D, STABLE_P  # noqa: E402

NORMATIVE = gait.NORMATIVE_DATA  # shipped with the package (data/README.md)


@pytest.fixture(scope="module")
def model():
    return fg.make_model()


def _knee_bend_target(model):
    """The knee bends and a target they do not meet: 3 deg more knee flexion in both limbs
    (which bend in phase); the optimiser must move the HAT so that it stays unactuated."""
    kb = gait.knee_bend_reference(model)
    j = kb.joints
    knee = [gait.FourierSeries(kb.period, s.a0 + np.radians(3.0), list(s.a), list(s.b)) for s in (j[1], j[4])]
    return kb, gait.JointReference(kb.period, [j[0], knee[0], j[2], j[3], knee[1], j[5]])


@pytest.fixture(scope="module")
def knee_bend_solution(model):
    kb, target = _knee_bend_target(model)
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
    A, _, _ = optimize.Basis(r.period, r.order, r.hat_order).matrices(t)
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
    assert cli.main(["fit-gait", str(wrong), "--optimize", "-o", str(out)]) == 2
    assert "elbow_deg" in capsys.readouterr().err
    nan = tmp_path / "nan.csv"
    rows = ["phase,ankle_left_deg,knee_left_deg,hip_left_deg"] + [
        f"{p:.3f},{5 * np.sin(2 * np.pi * p):.3f},{'nan' if i == 7 else 20 + 10 * np.cos(2 * np.pi * p)},"
        f"{15 * np.cos(2 * np.pi * p):.3f}" for i, p in enumerate(np.linspace(0, 1, 40, endpoint=False))]
    nan.write_text("\n".join(rows) + "\n")
    assert cli.main(["fit-gait", str(nan), "--optimize", "-o", str(out)]) == 2
    assert "knee_left_deg" in capsys.readouterr().err
    assert cli.main(["fit-gait", str(nan), "--optimize", "--period", "0", "-o", str(out)]) == 2
    assert "--period" in capsys.readouterr().err
    assert not out.exists()


def test_fit_gait_optimize_writes_a_consistent_gait_and_the_departure_table(tmp_path, capsys, model, monkeypatch):
    # one column per joint with a phase column: the knee bends (both limbs in phase), small orders
    kb = gait.knee_bend_reference(model)
    ph = np.linspace(0.0, 1.0, 60, endpoint=False)
    q = np.degrees(kb.evaluate(ph * kb.period)[0])
    src = tmp_path / "bends.csv"
    lines = ["phase," + ",".join(f"{j}_deg" for j in gait.JOINTS)]
    lines += [f"{p:.6f}," + ",".join(f"{v:.6f}" for v in row) for p, row in zip(ph, q)]
    src.write_text("\n".join(lines) + "\n")
    out = tmp_path / "bends.json"
    assert cli.main(["fit-gait", str(src), "--optimize", "--order", "6", "--hat-order", "8", "--warm-start", "knee-bend",
                          "--period", str(kb.period), "-o", str(out)]) == 0
    text = capsys.readouterr().out
    assert "departure of the consistent gait from the data" in text and "knee_right" in text
    # the measures follow (knee bends do not walk: speed 0, so that target is missed)
    assert "MISS  speed" in text and "realism targets met" in text and "P = 1500" in text
    assert "from the paper's start (theta + 0.001 rad), P = 1500: " in text  # the knee bends fall: not walking
    assert f"largest growth ||S^n||_2 over n = 1..{optimize.GROWTH_CYCLES} " in text
    ref = gait.load_gait(out)
    orbit = gait.constraint_orbit(model, ref)
    assert orbit.converged and orbit.newton_iterations == 0
    # a recipe through the same command: each stage from the one before, its flags changing every
    # stage (a two-stage stand-in for the normative recipe's nine, small orders)
    small = optimize.Stage(optimize.Options(order=6, hat_order=8, max_iter=3), target_order=6)
    monkeypatch.setitem(optimize.RECIPES, "normative", (small, small.replace(max_iter=40, from_orbit=True)))
    out = tmp_path / "recipe.json"
    assert cli.main(["fit-gait", str(src), "--recipe", "normative", "--warm-start", "knee-bend", "--period", str(kb.period),
                          "--slip-weight", "1", "-o", str(out)]) == 0
    text = capsys.readouterr().out
    assert "stage 1/2: gauss-newton: Maximum_Iterations_Exceeded after 3 iterations" in text and "stage 2/2" in text
    assert "knee_right" in text and f"wrote {out}" in text
    ref = gait.load_gait(out)
    assert ref.name == "normative" and "stage 2: " in ref.source and "slip_weight=1.0" in ref.source
    assert gait.constraint_orbit(model, ref).converged
    # without the orbit search the file takes the series' HAT state, and nothing is measured
    out = tmp_path / "series.json"
    assert cli.main(["fit-gait", str(src), "--optimize", "--order", "6", "--hat-order", "8", "--warm-start", "knee-bend",
                          "--period", str(kb.period), "--no-find-orbit", "-o", str(out)]) == 0
    text = capsys.readouterr().out
    assert "--no-find-orbit" in text and "realism targets" not in text
    assert gait.load_gait(out).hat_start is not None


def test_shipped_normative_gait_walks_meets_every_target_and_has_the_papers_stability_pattern(model):
    """The gait optimised from the normative curves (flexgait fit-gait --recipe normative, docs/optimize.md):
    every realism target of issue 15, measured here; stable at P = 1500 and unstable at 700
    (D = 10), the paper's pattern, with stability inside the optimisation; the transient growth
    bounded there too; and back on x_r from the paper's start."""
    from flexgait import floquet
    from flexgait.gait import measures

    ref = gait.gait_from_argument(model, "normative")
    assert ref.hat_start is not None and ref.period == fg.PAPER_PERIOD
    orbit = gait.constraint_orbit(model, ref)
    assert orbit.converged and orbit.newton_iterations == 0
    cycle = gait.reference_cycle(model, ref, orbit)
    t = np.linspace(0.0, ref.period, 1000, endpoint=False)
    assert np.abs(cycle.feedforward(model, t)[:, :3]).max() / model.body_weight < 1e-6  # eq. (2.8)
    m = measures.measure_walking(model, ref, orbit, NORMATIVE)
    checks = measures.realism_checks(m)
    assert len(checks) == len(measures.REALISM_TARGETS)  # one check per target
    assert [(target, value) for target, value, met in checks if not met] == []
    lines = measures.realism_lines(m)
    assert lines[-1] == f"{len(checks)} of {len(checks)} realism targets met"
    assert not any(line.startswith("MISS") for line in lines)
    stable = floquet.floquet(model, cycle, 1500.0)
    assert stable.max_multiplier <= 0.9
    assert floquet.floquet(model, cycle, 700.0).max_multiplier > 1.0
    # the recipe's last stages bound ||S^n||_2 <= 60 on the series; the orbit is within 0.02 of it
    assert floquet.transient_growth(stable, optimize.GROWTH_CYCLES).max() <= 60.0 * 1.02
    # and it returns from the paper's start (theta + 0.001 rad) at P = 1500: a multiplier within
    # 0.9 is not enough — a 12-of-12 candidate at 0.89 did not (docs/optimize.md). The return
    # rule's verdict over ten cycles (what walking_report and the reference report print), and
    # the distance falling on: 1/100 of the first cycle's within twenty cycles, 1e-4 within thirty
    # (the rule compares single cycles with the linearisation's, and on this gait's oscillating
    # decay its verdict flickers between 13 and 20 cycles: docs/gait.md)
    back = experiments.return_from_papers_start(model, cycle, 1500.0, 10.0, 30, rtol=1e-10, atol=1e-12)
    d = back.distances
    assert len(d) == 30 and (d[:20] < 1e-2 * d[0]).any() and d[-1] < 1e-4 * d[0], back.summary()
    assert experiments.return_from_papers_start(model, cycle, 1500.0, 10.0, 10, rtol=1e-10, atol=1e-12).returns


class _Stop(Exception):
    pass


def _stubbed_fit_gait(monkeypatch, *flags) -> dict:
    """What fit-gait --optimize hands optimize for these flags: the options, warm start, name and
    source (optimize stubbed; --debug lets the stub's exception through the command's handler)."""
    seen = {}

    def stub(model, target, opts=None, *, warm_start=None, name="", source="", **settings):
        seen.update(options=optimize.Options.of(opts, settings), target=target, warm_start=warm_start, name=name)
        raise _Stop

    monkeypatch.setattr(optimize, "optimize", stub)
    with pytest.raises(_Stop):
        cli.main(["fit-gait", str(NORMATIVE), "--normative", "--optimize", "--debug", *flags, "-o", "/tmp/never-written.json"])
    return seen


def test_fit_gait_optimize_passes_the_stability_and_growth_bounds(monkeypatch):
    # a bound given by its height alone is one bound at (STABLE_P, PAPER_D), the growth's over GROWTH_CYCLES
    o = _stubbed_fit_gait(monkeypatch, "--multiplier-bound", "0.85", "--growth-bound", "40")["options"]
    assert o.multiplier_bounds == (((STABLE_P,) * 3, PAPER_D, None, 0.85),)
    assert o.growth_bounds == (((STABLE_P,) * 3, PAPER_D, optimize.GROWTH_CYCLES, 40.0),)
    assert o.fore_aft_peak_min is None and o.fore_aft_peak_weight == 0.0
    # four words: P (one gain or ankle,knee,hip), D, low or cycles, high; - for no side; repeated: more bounds
    o = _stubbed_fit_gait(monkeypatch, "--multiplier-bound", "1500", "10", "-", "0.8", "--multiplier-bound",
                          "700,650,600", "10", "1.02", "-", "--growth-bound", "1700", "10", "4", "50")["options"]
    assert o.multiplier_bounds == (((1500.0,) * 3, 10.0, None, 0.8), ((700.0, 650.0, 600.0), 10.0, 1.02, None))
    assert o.growth_bounds == (((1700.0,) * 3, 10.0, 4, 50.0),)
    # the peak floor has the fore-aft template (its windows) even at weight 0
    o = _stubbed_fit_gait(monkeypatch, "--fore-aft-peak-min", "0.12", "--fore-aft-peak-weight", "1e4")["options"]
    assert o.fore_aft_peak_min == 0.12 and o.fore_aft_peak_weight == 1e4
    assert o.fore_aft_template is optimize.typical_fore_aft_grf
    o = _stubbed_fit_gait(monkeypatch)["options"]
    assert o.growth_bounds is None and o.multiplier_bounds is None


def test_fit_gait_optimize_defaults_are_the_normative_recipes_first_stage(monkeypatch):
    # fit-gait --optimize --normative on the shipped curves is the recipe's first stage: its
    # defaults are that stage's settings (and the fore-aft template, inert at weight 0), its
    # target the samples at the stage's target order, from the designed gait
    seen = _stubbed_fit_gait(monkeypatch)
    assert optimize.ONE_STAGE == optimize.NORMATIVE_RECIPE.options.replace(fore_aft_template=optimize.typical_fore_aft_grf)
    assert seen["options"] == optimize.ONE_STAGE and seen["warm_start"] is None
    assert seen["target"].joints[0].order == optimize.NORMATIVE_RECIPE.target_order == 12
    assert seen["target"].period == fg.PAPER_PERIOD
    # the flags' values reach the settings, converted by their rules
    o = _stubbed_fit_gait(monkeypatch, "--weights", "1", "2", "3", "--speed", "1.1", "1.3", "--clearance", "0.01",
                          "0.6", "0.9", "--grf-template", "none", "--grf-weight", "0", "--method", "ipopt",
                          "--no-find-orbit", "--max-time", "50", "--collocation", "101", "--order", "10")["options"]
    assert o.weights == (1.0, 2.0, 3.0, 1.0, 2.0, 3.0) and o.speed == (1.1, 1.3) and o.clearance == (0.01, 0.6, 0.9)
    assert o.grf_template is None and o.method == "ipopt" and o.find_orbit is False
    assert o.max_wall_time == 50.0 and o.collocation == 101 and o.order == 10


def test_from_the_designed_gait_to_its_own_curves_converges_to_a_stationary_point(model):
    # the designed gait as warm start and target: Gauss-Newton reaches a KKT point
    r = optimize.optimize(model, gait.designed_gait(), order=16, hat_order=60)
    assert r.success and r.iterations <= 30, r.lines()
    assert r.kkt_residual < 1e-4, r.kkt_residual
    assert r.max_hat_residual <= 1e-9 and r.max_hat_residual_fine < 1e-2
    assert r.orbit.converged and r.orbit.newton_iterations <= 3


def test_ipopt_route_and_the_contact_terms_on_the_knee_bends(model):
    kb, target = _knee_bend_target(model)
    r = optimize.optimize(model, target, warm_start=kb, order=6, hat_order=8, method="ipopt", max_iter=200, tol=1e-6,
                          between_weight=0.0)  # IPOPT's quasi-Newton Hessian does not resolve that stiff penalty
    assert r.success and r.method == "ipopt", r.lines()
    assert r.max_hat_residual <= 1e-8 and r.orbit.converged
    # the contact terms through Gauss-Newton: the knee bends' feet stay put under a no-slip term
    r = optimize.optimize(model, kb, warm_start=kb, order=6, hat_order=8, slip_weight=1.0, grf_weight=1.0,
                          grf_template=lambda phase: 0.5 + 0.0 * phase)
    assert r.success and r.max_hat_residual <= 1e-9, r.lines()
    with pytest.raises(ValueError, match="clearance_weight"):
        optimize.optimize(model, kb, warm_start=kb, order=6, hat_order=8, clearance=(0.01, 0.7, 0.9),
                          clearance_weight=-1.0)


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


def test_sampled_monodromies_are_the_fast_path_along_the_cycle(model):
    # x_r of the default gait sampled with qdd from the full model under U_ff: its monodromies are
    # the fast path's on the cycle's own grid (the HAT rows of U differ by round-off only), and
    # multiplier_moduli gives their non-unit moduli, decreasing
    ref = gait.default_gait()
    cyc = gait.reference_cycle(model, ref, gait.constraint_orbit(model, ref))
    steps = 400
    t = np.arange(steps + 1) * (cyc.period / steps)
    q, qd, qdd = cyc.evaluate(t)
    samples = np.hstack([q, qd, qdd])
    none = np.zeros((0, steps + 1, 3))
    out = _core.sampled_monodromies(model, cyc.period, samples, [(1500.0, 10.0), (700.0, 10.0)], none, [])
    assert out.shape == (1, 2, 18, 18)
    moduli = _core.multiplier_moduli(out)
    assert moduli.shape == (1, 2, 17)
    for i, P in enumerate((1500.0, 700.0)):
        phi = _core.monodromy_affine(_core.variational_grid(model, cyc, 0.0, steps), P, 10.0)
        assert np.abs(out[0, i] - phi).max() <= 1e-8 * np.abs(phi).max()
        a = _core.analyze_monodromy(phi)
        assert abs(moduli[0, i, 0] - a.max_multiplier) < 1e-6 * a.max_multiplier
        assert np.all(np.diff(moduli[0, i]) <= 0)  # decreasing
    # bad input names what is wrong
    with pytest.raises(ValueError, match=r"samples must have shape \(steps \+ 1, 27\)"):
        _core.sampled_monodromies(model, cyc.period, samples[:, :18], [(1500.0, 10.0)], none, [])
    with pytest.raises(ValueError, match="steps even"):
        _core.sampled_monodromies(model, cyc.period, samples[:-1], [(1500.0, 10.0)], np.zeros((0, steps, 3)), [])
    with pytest.raises(ValueError, match=r"directions must have shape \(n, 401, 3\)"):
        _core.sampled_monodromies(model, cyc.period, samples, [(1500.0, 10.0)], np.zeros((1, 5, 3)), [0])
    bad = samples.copy()
    bad[7, 3] = np.inf
    with pytest.raises(ValueError, match=r"samples\[7, 3\] \(q ankle_left\) is not finite"):
        _core.sampled_monodromies(model, cyc.period, bad, [(1500.0, 10.0)], none, [])
    with pytest.raises(ValueError, match="period"):
        _core.sampled_monodromies(model, float("nan"), samples, [(1500.0, 10.0)], none, [])
    with pytest.raises(ValueError, match="P"):
        _core.sampled_monodromies(model, cyc.period, samples, [(-1.0, 10.0)], none, [])
    with pytest.raises(ValueError, match="pair"):
        _core.sampled_monodromies(model, cyc.period, samples, [(1500.0,)], none, [])
    with pytest.raises(ValueError, match=r"monodromies must have shape \(\.\.\., 18, 18\), got \(2, 18, 17\)"):
        _core.multiplier_moduli(np.zeros((2, 18, 17)))
    with pytest.raises(RuntimeError, match="x column is not e_x"):
        _core.multiplier_moduli(np.full((18, 18), np.nan))


def test_stability_term_gradient_is_the_moduli_derivative(model):
    # the finite-difference Jacobian of the stability hinges against central differences of
    # the moduli themselves, in a joint and a HAT coefficient
    kb, _ = _knee_bend_target(model)
    basis = optimize.Basis(kb.period, 6, 8)
    tw, qw, vw = transcription.warm_samples(model, kb, kb.period)
    p = basis.fit(tw, qw, vw)
    p[basis.layout[1].start] = 0.0
    free = np.flatnonzero(np.arange(basis.n) != basis.layout[1].start)
    st = stability.Stability(model, basis, [(np.full(3, 1500.0), 10.0, None, 0.9)], 1.0, 200, free)
    c = st.constraint_values(p)
    assert c[0] > 0  # the knee bends' leading pair, 0.96 > 0.9: the hinge is active
    J = st.jacobian(p, basis.n)
    assert st.gradients == 1
    for j in (basis.layout[4].start + 1, basis.layout[2].start + 2):
        h = 1e-7
        e = np.zeros(basis.n)
        e[j] = h
        dc = (st.constraints(st.monodromies(p + e)[0]) - st.constraints(st.monodromies(p - e)[0])) / (2 * h)
        ds = 0.5 * (1 + c[0] / np.hypot(c[0], stability.SMOOTHING))
        assert J[0, j] == pytest.approx(ds * dc[0], rel=1e-3, abs=1e-6)
    # far below its bound (10 eps) no differences are taken
    loose = stability.Stability(model, basis, [(np.full(3, 1500.0), 10.0, None, 2.0)], 1.0, 200, free)
    assert not np.any(loose.jacobian(p, basis.n)) and loose.gradients == 0


def test_stability_term_on_a_gait_of_another_period(model):
    # the knee bends played at T = 0.9 s, not the paper's 1.135: the term's moduli along their
    # series are the Floquet multipliers of that cycle (which differ from the 1.135 s cycle's),
    # so no step of the term assumes the paper's period
    kb = gait.knee_bend_reference(model)
    T = 0.9
    ref = gait.JointReference(T, [gait.FourierSeries(T, s.a0, list(s.a), list(s.b)) for s in kb.joints])
    cyc = gait.reference_cycle(model, ref, gait.constraint_orbit(model, ref))
    basis = optimize.Basis(T, 6, 16)
    tw, qw, vw = transcription.warm_samples(model, ref, T)
    p = basis.fit(tw, qw, vw)
    p[basis.layout[1].start] = 0.0
    free = np.flatnonzero(np.arange(basis.n) != basis.layout[1].start)
    st = stability.Stability(model, basis, [(np.full(3, 1500.0), 10.0, None, 0.9)], 1.0, 200, free)
    assert st.period == T
    series = _core.multiplier_moduli(st.monodromies(p)[0])[0, 0]
    from flexgait import floquet
    exact = floquet.floquet(model, cyc, 1500.0).max_multiplier
    paper_period = floquet.floquet(model, gait.reference_cycle(model, kb, gait.constraint_orbit(model, kb)), 1500.0)
    assert abs(series - exact) < 1e-6 and abs(series - paper_period.max_multiplier) > 1e-3


def test_growth_term_is_the_norm_of_the_monodromys_powers(model):
    # the growth rows are ||S^n||_2 - high, S a monodromy without x's row and column: given the
    # knee bends' Floquet monodromy (CVODES route), powered and normed independently here; along
    # their series a row's Jacobian is its central difference
    kb = gait.knee_bend_reference(model)
    cyc = gait.reference_cycle(model, kb, gait.constraint_orbit(model, kb))
    basis = optimize.Basis(kb.period, 6, 16)
    tw, qw, vw = transcription.warm_samples(model, kb, kb.period)
    p = basis.fit(tw, qw, vw)
    p[basis.layout[1].start] = 0.0
    free = np.flatnonzero(np.arange(basis.n) != basis.layout[1].start)
    st = stability.Stability(model, basis, [], 1.0, 200, free, growth=[(np.full(3, 1500.0), 10.0, 4, 1.0)])
    assert st.rows == 4
    from flexgait import floquet
    M = np.asarray(floquet.floquet(model, cyc, 1500.0).monodromy)
    S = np.delete(np.delete(M, 1, 0), 1, 1)
    expected = np.array([np.linalg.svd(np.linalg.matrix_power(S, n), compute_uv=False)[0] for n in range(1, 5)])
    assert st.constraints(M[None, :, :]) == pytest.approx(expected - 1.0, rel=1e-12)
    c = st.constraint_values(p)
    assert np.all(c > 0)  # every row active: the gradient is formed
    J = st.jacobian(p, basis.n)
    j, h = basis.layout[4].start + 1, 1e-7
    e = np.zeros(basis.n)
    e[j] = h
    dc = (st.constraints(st.monodromies(p + e)[0]) - st.constraints(st.monodromies(p - e)[0])) / (2 * h)
    ds = 0.5 * (1 + c / np.hypot(c, stability.SMOOTHING))
    assert np.any(np.abs(dc) > 1e-3)
    assert J[:, j] == pytest.approx(ds * dc, rel=1e-3, abs=1e-6)
    (bound, worst), = st.report(p)[1]
    assert bound[2] == 4 and worst == pytest.approx(c.max() + 1.0, rel=1e-12)
    # with a multiplier bound beside it, its rows come first, then the growth rows
    both = stability.Stability(model, basis, [(np.full(3, 1500.0), 10.0, None, 0.9)], 1.0, 200, free,
                               growth=[(np.full(3, 1500.0), 10.0, 4, 1.0)])
    cb = both.constraint_values(p)
    assert both.rows == 21 and len(both.gains) == 1  # one fast path for the shared gain set
    assert cb[17:] == pytest.approx(c, rel=1e-12, abs=1e-12)
    assert cb[:17] == pytest.approx(_core.multiplier_moduli(st.monodromies(p)[0])[0] - 0.9, rel=1e-12)


def test_stability_inside_the_optimisation_moves_the_multiplier(model):
    # the knee bends + 3 deg knee: 0.964 at P = 1500 unconstrained; asked for <= 0.94, a few
    # Gauss-Newton steps bring the series' multiplier down, and the real one (constraint orbit,
    # x_r, variational route) follows the series'
    kb, target = _knee_bend_target(model)
    r = optimize.optimize(model, target, warm_start=kb, order=6, hat_order=8, max_iter=40,
                          multiplier_bounds=[(1500.0, 10.0, None, 0.94)], stability_steps=200)
    (bound, series_max), = r.stability
    assert bound[3] == 0.94 and r.stability_gradients >= 1 and r.stability_time > 0
    assert series_max < 0.95, r.lines()
    # 40 steps, not converged: the HAT rows are still falling (the gait file's own motion is its
    # constraint-model orbit, where eq. 2.8 holds whatever they are)
    assert r.max_hat_residual <= 1e-5 and r.orbit.converged
    cyc = gait.reference_cycle(model, r.reference, r.orbit)
    from flexgait import floquet
    assert abs(floquet.floquet(model, cyc, 1500.0).max_multiplier - series_max) < 0.01
    assert any("stability term" in line for line in r.lines())


def test_stability_speed_and_grf_terms_name_bad_arguments(model):
    kb = gait.knee_bend_reference(model)
    for bounds, match in (([(1500.0, 10.0, None, None)], "give low, high or both"),
                          ([(1500.0, 10.0, 1.2, 0.9)], "low 1.2 > high 0.9"),
                          ([(-1.0, 10.0, None, 0.9)], "P must be"),
                          ([(1500.0, float("nan"), None, 0.9)], "D"),
                          ([(1500.0, 10.0, None, float("inf"))], "high"),
                          ([(1500.0, 10.0)], r"must be \(P, D, low, high\)"), ([], "must not be empty")):
        with pytest.raises(ValueError, match=match):
            optimize.optimize(model, kb, order=6, hat_order=8, multiplier_bounds=bounds)
    with pytest.raises(TypeError, match="multiplier_bounds"):
        optimize.optimize(model, kb, order=6, hat_order=8, multiplier_bounds=0.9)
    for bounds, match in (([(1500.0, 10.0, 0, 50.0)], r"growth_bounds\[0\] cycles must be an integer in \[1, 1000\]"),
                          ([(1500.0, 10.0, 1001, 50.0)], r"in \[1, 1000\], got 1001"),
                          ([(1500.0, 10.0, 5, float("nan"))], r"growth_bounds\[0\] high"),
                          ([(1500.0, 10.0, 5, -1.0)], "high"), ([(np.inf, 10.0, 5, 50.0)], "P must be"),
                          ([(1500.0, 10.0, 5)], r"must be \(P, D, cycles, high\)"), ([], "must not be empty")):
        with pytest.raises(ValueError, match=match):
            optimize.optimize(model, kb, order=6, hat_order=8, growth_bounds=bounds)
    for n in (2.5, True):
        with pytest.raises(TypeError, match=r"growth_bounds\[0\] cycles must be an integer, got"):
            optimize.optimize(model, kb, order=6, hat_order=8, growth_bounds=[(1500.0, 10.0, n, 50.0)])
    with pytest.raises(TypeError, match="growth_bounds"):
        optimize.optimize(model, kb, order=6, hat_order=8, growth_bounds=50.0)
    with pytest.raises(ValueError, match="growth_bounds needs method='gauss-newton'"):
        optimize.optimize(model, kb, order=6, hat_order=8, method="ipopt", growth_bounds=[(1500.0, 10.0, 5, 50.0)])
    with pytest.raises(ValueError, match="stability_weight"):
        optimize.optimize(model, kb, order=6, hat_order=8, growth_bounds=[(1500.0, 10.0, 5, 50.0)], stability_weight=np.nan)
    with pytest.raises(ValueError, match="gauss-newton"):
        optimize.optimize(model, kb, order=6, hat_order=8, method="ipopt", multiplier_bounds=optimize.STABLE_AT_1500)
    with pytest.raises(ValueError, match="steps"):
        optimize.optimize(model, kb, order=6, hat_order=8, multiplier_bounds=optimize.STABLE_AT_1500, stability_steps=7)
    with pytest.raises(ValueError, match="stability_weight"):
        optimize.optimize(model, kb, order=6, hat_order=8, multiplier_bounds=optimize.STABLE_AT_1500,
                          stability_weight=-1.0)
    with pytest.raises(ValueError, match="touchdown_weight needs grf_template"):
        optimize.optimize(model, kb, order=6, hat_order=8, touchdown_weight=1.0)
    with pytest.raises(TypeError, match="fore_aft_template"):
        optimize.optimize(model, kb, order=6, hat_order=8, fore_aft_template=0.2)
    with pytest.raises(ValueError, match="fore_aft_template must return"):
        optimize.optimize(model, kb, order=6, hat_order=8, fore_aft_template=lambda ph: np.nan * ph, fore_aft_weight=1.0)
    for kw, match in ((dict(total_grf_max=0.0), "total_grf_max"), (dict(total_grf_weight=np.nan), "total_grf_weight"),
                      (dict(touchdown_weight=-2.0), "touchdown_weight"), (dict(fore_aft_weight=np.inf), "fore_aft_weight"),
                      (dict(liftoff_weight=1.0), "liftoff_weight needs grf_template"),
                      (dict(liftoff_weight=-1.0), "liftoff_weight"), (dict(liftoff_share=0.0), "liftoff_share"),
                      (dict(liftoff_share=1.5), r"liftoff_share must be <= 1, got 1.5"), (dict(foot_grf_max=0.0), "foot_grf_max"),
                      (dict(foot_grf_max=1.2, foot_grf_weight=np.nan), "foot_grf_weight")):
        with pytest.raises(ValueError, match=match):
            optimize.optimize(model, kb, order=6, hat_order=8, **kw)


def test_foot_grf_cap_is_the_mean_squared_excess_of_each_foot(model):
    # no step taken (max_iter=0): the objective with the cap minus the one without is the mean
    # over both feet and the 2M times of each foot's vertical GRF above the cap, squared — here
    # recomputed from the series by the core's contact law, not by the NLP's graph
    kb = gait.knee_bend_reference(model)
    kw = dict(warm_start=kb, order=6, hat_order=8, max_iter=0, find_orbit=False)
    base = optimize.optimize(model, kb, **kw)
    cap = 0.45
    capped = optimize.optimize(model, kb, foot_grf_max=cap, foot_grf_weight=2.0, **kw)
    np.testing.assert_array_equal(capped.coefficients, base.coefficients)
    basis = optimize.Basis(kb.period, 6, 8)
    M = 2 * 8 + 1
    tc = np.arange(M) * (kb.period / M)
    A, Ad, _ = basis.matrices(np.concatenate([tc, tc + 0.5 * kb.period / M]))
    p = base.coefficients
    F = np.array([_core.contact_forces(model, A[i] @ p, Ad[i] @ p)[:, 1] for i in range(len(A))]) / model.body_weight
    feet = np.stack([F[:, 0] + F[:, 1], F[:, 2] + F[:, 3]], axis=1)  # about 0.5 BW each
    assert feet.min() > cap
    expected = 2.0 * np.mean(np.maximum(0.0, feet - cap) ** 2)
    assert capped.objective - base.objective == pytest.approx(expected, rel=1e-9)


def test_fore_aft_peak_floor_is_the_mean_squared_shortfall_near_the_templates_peaks(model):
    # as the cap above: the objective's increase with no step taken is each foot's braking
    # (propulsion) shortfall from the floor where the template is within _PEAK_WINDOW of its
    # braking (propulsion) extreme, squared, over both feet and the 2M times; knee bends push
    # neither way, so the shortfall is the floor itself there
    kb = gait.knee_bend_reference(model)
    kw = dict(warm_start=kb, order=6, hat_order=8, max_iter=0, find_orbit=False)
    base = optimize.optimize(model, kb, **kw)
    floor, weight = 0.12, 3.0
    held = optimize.optimize(model, kb, fore_aft_template=optimize.typical_fore_aft_grf, fore_aft_peak_min=floor,
                             fore_aft_peak_weight=weight, **kw)
    np.testing.assert_array_equal(held.coefficients, base.coefficients)
    basis = optimize.Basis(kb.period, 6, 8)
    M = 2 * 8 + 1
    tc = np.arange(M) * (kb.period / M)
    t = np.concatenate([tc, tc + 0.5 * kb.period / M])
    A, Ad, _ = basis.matrices(t)
    p = base.coefficients
    F = np.array([_core.contact_forces(model, A[i] @ p, Ad[i] @ p)[:, 0] for i in range(len(A))]) / model.body_weight
    total = 0.0
    for foot, shift in ((0, 0.0), (1, 0.5)):
        templ = optimize.typical_fore_aft_grf(np.mod(t / kb.period - shift, 1.0))
        fx = F[:, 2 * foot] + F[:, 2 * foot + 1]
        for sign in (-1.0, 1.0):
            near = sign * templ >= terms.PEAK_WINDOW * 0.2
            assert 1 <= near.sum() < len(t) / 4  # a window around each peak, not the stance
            total += np.sum(np.maximum(0.0, floor - sign * fx[near]) ** 2)
    assert held.objective - base.objective == pytest.approx(weight * total / (2 * len(t)), rel=1e-9)
    assert total > 0
    with pytest.raises(ValueError, match="fore_aft_peak_min needs fore_aft_template"):
        optimize.optimize(model, kb, fore_aft_peak_min=0.1, fore_aft_peak_weight=1.0, **kw)
    for bad, match in ((dict(fore_aft_peak_min=0.0), "fore_aft_peak_min"), (dict(fore_aft_peak_min=np.nan), "fore_aft_peak_min"),
                       (dict(fore_aft_peak_min=0.1, fore_aft_peak_weight=-1.0), "fore_aft_peak_weight")):
        with pytest.raises(ValueError, match=match):
            optimize.optimize(model, kb, fore_aft_template=optimize.typical_fore_aft_grf, **bad, **kw)


def test_typical_fore_aft_grf_brakes_then_propels_with_one_crossing():
    ph = np.linspace(0.0, 0.6, 601)
    f = optimize.typical_fore_aft_grf(ph)
    assert f.min() == pytest.approx(-0.2) and f.max() == pytest.approx(0.2)
    s = np.sign(f[np.abs(f) > 1e-12])
    assert np.count_nonzero(np.diff(s)) == 1
    assert optimize.typical_fore_aft_grf(1.1) == pytest.approx(optimize.typical_fore_aft_grf(0.1), abs=1e-12)  # periodic


def test_normative_gait_stages_start_from_the_series_or_from_the_orbit(model, monkeypatch):
    # the plumbing of the stages: each gets the one before as its warm start — the OptimizedGait
    # (its series) or, with from_orbit, its gait (JointReference, refitted from its orbit) — and
    # its own settings; the target fitted at the stage's order; changes reach every stage
    seen = []

    class Done:
        def __init__(self, k):
            self.reference, self.iterations, self.solve_time, self.log = f"gait {k}", 1, 0.5, []

        def lines(self):
            return [f"stage result {len(seen)}"]

    def fake(model, target, opts, *, warm_start=None, name="", source=""):
        seen.append((warm_start, opts, target.joints[0].order))
        return Done(len(seen))

    monkeypatch.setattr(recipe, "optimize", fake)
    base = optimize.Stage(optimize.Options(order=6, hat_order=8), target_order=6)
    r, _, _ = optimize.normative_gait(model, NORMATIVE, stages=[base, base.replace(max_iter=5),
                                                                base.replace(from_orbit=True, target_order=4)],
                                      warm_start="start", slip_weight=2.0)
    assert seen[0][0] == "start" and isinstance(seen[1][0], Done) and seen[2][0] == "gait 2"
    assert [o.max_iter for _, o, _ in seen] == [1000, 5, 1000] and all(o.slip_weight == 2.0 for _, o, _ in seen)
    assert [k for _, _, k in seen] == [6, 6, 4]
    assert r.iterations == 3 and r.solve_time == 1.5 and len(r.log) == 3
    # the stages before the last are kept, in order, each with its own counts
    assert [e.reference for e in r.earlier_stages] == ["gait 1", "gait 2"] and r.earlier_stages[0] is seen[1][0]
    assert all(e.iterations == 1 for e in r.earlier_stages)
    # a bad change is refused before the first stage runs
    seen.clear()
    with pytest.raises(ValueError, match="slip_weight"):
        optimize.normative_gait(model, NORMATIVE, stages=[base, base], slip_weight=-1.0)
    assert seen == []


def test_report_and_save_writes_nothing_without_an_orbit(model, tmp_path, capsys):
    class NoOrbit:
        orbit = None

    out = tmp_path / "g.json"
    assert optimize.report_and_save(model, NoOrbit(), NORMATIVE, str(out)) == 1
    assert "no constraint-model orbit" in capsys.readouterr().err and not out.exists()


def test_normative_gait_command_and_stages_name_bad_arguments(model, capsys, tmp_path):
    out = str(tmp_path / "normative.json")
    assert cli.main(["fit-gait", NORMATIVE, "--normative", "--recipe", "normative", "--stages", "0", "-o", out]) == 2
    assert "--stages must be in 1.." in capsys.readouterr().err
    assert cli.main(["fit-gait", "/nonexistent/normative.csv", "--normative", "--recipe", "normative", "-o", out]) == 2
    assert cli.main(["fit-gait", NORMATIVE, "--normative", "--stages", "2", "-o", out]) == 2
    assert "--stages needs --recipe" in capsys.readouterr().err
    # a change that a later stage refuses is refused before the first: stage 3's bounds need Gauss-Newton
    assert cli.main(["fit-gait", NORMATIVE, "--normative", "--recipe", "normative", "--method", "ipopt", "-o", out]) == 2
    assert "--multiplier-bound needs --method='gauss-newton'" in capsys.readouterr().err
    assert not os.path.exists(out)
    with pytest.raises(ValueError, match="stages must be a non-empty sequence"):
        optimize.normative_gait(model, NORMATIVE, stages=())
    with pytest.raises(ValueError, match="stages must be a non-empty sequence"):
        optimize.normative_gait(model, NORMATIVE, stages=[1500.0])
    # the shipped recipe: tracking first, stability last, the bound at 1500 within 0.9
    assert optimize.NORMATIVE_STAGES[0] is optimize.NORMATIVE_RECIPE
    last = optimize.NORMATIVE_STAGES[-1].options.multiplier_bounds
    assert any(P == (STABLE_P,) * 3 and hi is not None and hi <= 0.9 for P, _, _, hi in last)
    # each stage adds to the one it is built from (the recipe's data, not keywords retyped)
    st = optimize.NORMATIVE_STAGES
    assert st[1].options == st[0].options.replace(max_iter=60, **optimize.REALISM_TERMS)
    assert st[8].options == st[7].options.replace(slip_weight=1000.0) and st[8].from_orbit
    assert optimize.normative_stages() == st
    assert optimize.normative_stages("differences", 60)[7].options.max_iter == 60


def test_adjoint_stability_gradient_is_the_differences_limit(model):
    """The stability terms' adjoint gradient (one backward pass through the fast path and the
    grid's derivative in the samples) against forward differences in the coefficients: those
    of step 1e-8 agree to 1e-3 (the optimiser's old step 1e-6 is off by about 1 %: curvature),
    for multiplier moduli above and below, a lower bound and the transient growth."""
    ref = gait.default_gait()
    basis = optimize.Basis(ref.period, 16, 60)
    p = basis.fit(*transcription.warm_samples(model, ref, ref.period))
    free = np.arange(0, basis.n - 1, 23)  # a sample of the coefficients, the speed's included
    free = np.append(free[free != basis.layout[1].start], basis.layout["v"])
    bounds = [(np.full(3, 1500.0), 10.0, None, 0.8), (np.full(3, 700.0), 10.0, 1.02, None)]
    growth = [(np.full(3, 1500.0), 10.0, 3, 60.0)]
    h = 1e-8
    st = stability.Stability(model, basis, bounds, 1000.0, 400, free, step=h, growth=growth)
    rows = np.zeros(st.rows, bool)
    rows[[0, 2, 4, 17, 18, 19, 20]] = True  # 1500: largest, third, fifth; 700: lower bound; growth n = 1..3
    adj = st.adjoint_jacobian(p, rows)
    cc = st.constraints(st.monodromies(p, st.directions))
    fd = ((cc[1:] - cc[:1]) / h).T
    assert not adj[~rows].any()
    for r in np.flatnonzero(rows):
        scale = np.abs(fd[r]).max()
        assert scale > 0 and np.abs(adj[r] - fd[r]).max() < 1e-3 * scale, (r, np.abs(adj[r] - fd[r]).max() / scale)
    # the jet's bad input names what is wrong
    s = st.samples(p)
    with pytest.raises(ValueError, match=r"samples must have shape \(steps \+ 1, 27\)"):
        _core.sampled_grid_jet(model, ref.period, s[:, :18])
    with pytest.raises(ValueError, match="step"):
        _core.sampled_grid_jet(model, ref.period, s, -1.0)
    bad = s.copy()
    bad[3, 20] = np.nan
    with pytest.raises(ValueError, match=r"samples\[3, 20\] \(qdd y\) is not finite"):
        _core.sampled_grid_jet(model, ref.period, bad)
    with pytest.raises(ValueError, match="stability_gradient must be one of"):
        optimize.optimize(model, ref, order=4, hat_order=10, multiplier_bounds=optimize.STABLE_AT_1500,
                          stability_gradient="exact")


def test_trace_weights_rank_one_and_matrix_forms_agree_and_match_differences():
    """tr(Q dPhi) = sum_j tr(W_j dA_j) for the trapezoidal product: the rank-one pair (b, c) and
    the matrix outer(b, c) give the same weights, and both the change of tr(Q Phi) under a small
    change of one point's A."""
    rng = np.random.default_rng(1)
    A = rng.normal(size=(9, 18, 18)) * 0.3
    a = 0.01
    b, c = rng.normal(size=18) + 1j * rng.normal(size=18), rng.normal(size=18)
    steps = stability.trapezoidal_steps(A, a)
    W = stability.trace_weights(np.outer(b, c), *steps, a)
    np.testing.assert_allclose(stability.trace_weights((b, c), *steps, a), W, atol=1e-14)
    dA = np.zeros_like(A)
    dA[4] = rng.normal(size=(18, 18))
    h = 1e-7

    def phi(A_):
        M, _, pre, _ = stability.trapezoidal_steps(A_, a)
        return M[-1] @ pre[-1]

    fd = (np.trace(np.outer(b, c) @ phi(A + h * dA)) - np.trace(np.outer(b, c) @ phi(A))) / h
    assert abs(np.trace(W[4] @ dA[4]) - fd) < 1e-5 * abs(fd)


ROOT = pathlib.Path(__file__).resolve().parents[2]


def test_options_refuse_an_unknown_setting_a_wrong_type_and_a_wrong_value_naming_it(model):
    with pytest.raises(TypeError, match="unknown optimiser option 'grf_weigth' \\(did you mean 'grf_weight'\\?\\)"):
        optimize.Options(grf_weigth=1.0)
    kb = gait.knee_bend_reference(model)
    with pytest.raises(TypeError, match="unknown optimiser option 'stages'"):  # the continuation's, renamed
        optimize.optimize(model, kb, stages=2)
    # a wrong type is a TypeError naming the setting (a string for a number is not a wrong value)
    for kw, match in ((dict(effort="1"), "effort must be a number, got str"), (dict(order=12.0), "order must be an integer"),
                      (dict(max_iter=True), "max_iter must be an integer"), (dict(find_orbit=1), "find_orbit must be True"),
                      (dict(method=1), "method must be a string"), (dict(speed="fast"), "speed must be a number"),
                      (dict(grf_template=0.5), "grf_template must be a callable"), (dict(weights="1"), "weights"),
                      (dict(clearance=0.01), "clearance must be"), (dict(multiplier_bounds="0.9"), "multiplier_bounds")):
        with pytest.raises(TypeError, match=match):
            optimize.Options(**kw)
        with pytest.raises(TypeError, match=match):  # optimize's keywords are the same settings
            optimize.optimize(model, kb, **kw)
    # a wrong value a ValueError naming it
    for kw, match in ((dict(effort=-1.0), "effort must be >= 0, got -1.0"), (dict(order=0), "order must be an integer >= 1"),
                      (dict(tol=0.0), "tol must be > 0"), (dict(period=np.inf), "period must be finite"),
                      (dict(method="newton"), "method must be one of"), (dict(double_support=0.5), "double_support must be < 0.5"),
                      (dict(liftoff_share=0.0), "liftoff_share must be > 0"), (dict(stability_steps=7), "steps"),
                      (dict(weights=(1.0,) * 5), "weights must have 6 entries"), (dict(weights=(1, 1, 1, 1, 1, -1)), "weights"),
                      (dict(clearance=(0.01, 0.9, 0.6)), "clearance phases"), (dict(speed=(1.4, 1.1)), "speed"),
                      (dict(order=2, hat_order=2, collocation=200), "collocation: 3 M = 600")):
        with pytest.raises(ValueError, match=match):
            optimize.Options(**kw)
    # normalised and immutable; replace checks again
    o = optimize.Options(weights={"knee_left": 2}, speed=1.2, multiplier_bounds=[(1500, 10, None, 0.9)])
    assert o.weights == (1.0, 2.0, 1.0, 1.0, 1.0, 1.0) and o.speed == (1.2, 1.2)
    assert o.multiplier_bounds == (((1500.0,) * 3, 10.0, None, 0.9),)
    assert o.replace() == o and o.replace(order=14).order == 14 and o.order == 12
    with pytest.raises(AttributeError):
        o.order = 14
    with pytest.raises(ValueError, match="effort"):
        o.replace(effort=np.nan)
    assert set(o.changed()) == {"weights", "speed", "multiplier_bounds"}
    import pickle
    assert pickle.loads(pickle.dumps(optimize.ONE_STAGE)) == optimize.ONE_STAGE
    with pytest.raises(TypeError, match="options must be an optimize.Options"):
        optimize.Options.of(3)


def test_every_setting_is_declared_once_with_a_default_that_keeps_its_own_rule():
    names = [o.name for o in optimize.OPTIONS]
    assert len(names) == len(set(names)) and len({o.flag for o in optimize.OPTIONS}) == len(names)
    for o in optimize.OPTIONS:
        assert o.rule.check(o.default, o.name) == o.default, o.name
        assert o.doc and o.group and o.rule.text, o.name
    # optimize takes exactly these settings (its signature holds no other), its defaults theirs
    assert optimize.Options().to_dict() == {o.name: o.default for o in optimize.OPTIONS}


def _fit_gait_parser():
    from flexgait import cli

    sub = next(a for a in cli.parser()._actions if a.dest == "command")
    return sub.choices["fit-gait"]


def test_fit_gait_has_a_flag_for_every_setting_and_its_help_every_default():
    p = _fit_gait_parser()
    flags = {s for a in p._actions for s in a.option_strings}
    missing = [o.name for o in optimize.OPTIONS if o.flag not in flags]
    assert not missing, f"settings without a fit-gait flag: {missing}"
    text = p.format_help()
    assert text.startswith("usage: flexgait fit-gait")
    for o in optimize.OPTIONS:
        own = next(a for a in p._actions if o.flag in a.option_strings)
        assert own.dest == "opt_" + o.name and own.help.startswith(o.doc.replace("%", "%%")), o.name
        shown = o.rule.show(getattr(optimize.ONE_STAGE, o.name))
        assert f"default {shown}" in " ".join(own.help.split()), (o.name, own.help)
        if o.unit:
            assert f"[{o.unit}]" in own.help, o.name
    flat = " ".join(text.split())
    # the samples' layout, the signs, the GRF weight's default with its unit, the solver of --max-time
    for needed in ("phase (0-1), percent_cycle (0-100) or time_s", "<joint>_deg or <joint>_rad",
                   "ankle dorsiflexion, knee flexion and hip flexion positive", "relative to the HAT",
                   "[per BW²]; number >= 0; default 300", "--recipe normative", "either solver's"):
        assert needed in flat, needed


def _exit_code(argv) -> int:
    try:
        return cli.main(["fit-gait", *argv])
    except SystemExit as stop:  # argparse's own errors
        return stop.code


def test_fit_gait_refuses_bad_flags_in_one_line_naming_the_flag_before_any_work(tmp_path, capsys, monkeypatch):
    def never(*args, **kwargs):
        raise AssertionError("the samples were read: the flags were not checked first")

    monkeypatch.setattr(gait, "read_normative_csv", never)
    out = tmp_path / "g.json"
    for flags, message in ((["--grf-weight", "-1"], "--grf-weight must be >= 0, got -1.0"),
                           (["--grf-weight", "abc"], "--grf-weight must be a number, got 'abc'"),
                           (["--hat-order", "2.5"], "--hat-order must be an integer, got '2.5'"),
                           (["--weights", "1", "2"], "--weights takes 3 numbers"),
                           (["--touchdown-weight", "5", "--grf-template", "none"],
                            "--touchdown-weight needs --grf-template"),
                           (["--multiplier-bound", "0.9", "--method", "ipopt"], "--multiplier-bound needs --method"),
                           (["--multiplier-bound", "1500", "10"], "--multiplier-bound takes HIGH or P D LOW HIGH"),
                           (["--growth-bound", "1500", "10", "0", "50"], "--growth-bound[0] cycles must be an integer in"),
                           (["--hat-order", "2", "--order", "2", "--collocation", "50"], "--collocation: 3 M = 150"),
                           (["--stability-gradient", "exact"], "invalid choice: 'exact'")):
        assert _exit_code([str(NORMATIVE), "--normative", "--optimize", *flags, "-o", str(out)]) == 2, flags
        err = capsys.readouterr()
        assert message in err.err and len(err.err.strip().splitlines()) == 1, (flags, err.err)
        assert err.err.startswith("flexgait fit-gait: error: ") and err.out == "", (flags, err)
    # an optimiser flag without --optimize or --recipe is refused rather than ignored
    assert _exit_code([str(NORMATIVE), "--normative", "--grf-weight", "3", "-o", str(out)]) == 2
    assert "--grf-weight needs --optimize or --recipe" in capsys.readouterr().err
    assert not out.exists()


def test_docs_options_table_is_the_rendered_one():
    table = optimize.options_table()
    assert table.count("\n") == len(optimize.OPTIONS) + 1
    assert table in (ROOT / "docs" / "optimize.md").read_text(), "docs/optimize.md: paste optimize.options_table()"


def test_errors_name_the_flags_on_the_command_line():
    assert options.with_flags("touchdown_weight needs grf_template") == "--touchdown-weight needs --grf-template"
    assert options.with_flags("max_wall_time must be > 0") == "--max-time must be > 0"
    assert re.fullmatch(r"--\w[\w-]*", options.BY_NAME["multiplier_bounds"].flag)


def test_fit_gait_takes_the_body_it_makes_the_gait_consistent_for(tmp_path, capsys, model):
    """--parameters: the body file the optimiser uses, named in the gait's source; a file that
    cannot be used, or the flag on the plain fit (which uses no body), is refused naming it."""
    kb = gait.knee_bend_reference(model)
    ph = np.linspace(0.0, 1.0, 60, endpoint=False)
    q = np.degrees(kb.evaluate(ph * kb.period)[0])
    src = tmp_path / "bends.csv"
    src.write_text("\n".join(["phase," + ",".join(f"{j}_deg" for j in gait.JOINTS)]
                             + [f"{p:.6f}," + ",".join(f"{v:.6f}" for v in row) for p, row in zip(ph, q)]) + "\n")
    body = tmp_path / "body.toml"
    body.write_text("gravity = 9.8\n")
    out = tmp_path / "bends.json"
    common = ["--order", "6", "--hat-order", "8", "--warm-start", "knee-bend", "--period", str(kb.period),
              "--no-find-orbit", "-o", str(out)]
    assert cli.main(["fit-gait", str(src), "--optimize", "--parameters", str(body), *common]) == 0
    assert f"consistent on the body of {body}" in gait.load_gait(out).source
    bad = tmp_path / "bad.toml"
    bad.write_text("mass_hat = -1\n")
    for args, words in ((["--optimize", "--parameters", str(bad), *common], "--parameters"),
                        (["--optimize", "--parameters", str(tmp_path / "none.toml"), *common], "--parameters"),
                        (["--parameters", str(body), "-o", str(tmp_path / "p.json")], "--parameters needs --optimize")):
        capsys.readouterr()
        assert cli.main(["fit-gait", str(src), *args]) == 2
        assert words in capsys.readouterr().err
