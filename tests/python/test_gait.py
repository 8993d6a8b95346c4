"""The desired-gait machinery from Python: fitting, gait files, the fit command, the
constraint-model orbit, x_r and its checks, figures."""

import json
import pathlib
import types

import numpy as np
import pytest

import flexgait as fg
from flexgait import experiments, protocol
from flexgait import floquet, gait, plots
from flexgait import cli

NORMATIVE = pathlib.Path(gait.NORMATIVE_DATA)  # shipped with the package


@pytest.fixture(scope="module")
def knee_bend(model):
    ref = gait.knee_bend_reference(model)
    orbit = gait.constraint_orbit(model, ref)
    return ref, orbit, gait.reference_cycle(model, ref, orbit)


def test_fit_reference_recovers_a_series():
    phase = np.linspace(0, 1, 60, endpoint=False)
    T = 1.135
    angles = {"ankle_left": 0.1 * np.sin(2 * np.pi * phase), "knee_left": 0.5 + 0.3 * np.cos(4 * np.pi * phase),
              "hip_left": 0.2 * np.sin(2 * np.pi * phase + 0.3)}
    ref = gait.fit_reference(phase, angles, T, order=8)
    q, qd, qdd = ref.evaluate(phase * T)
    assert q.shape == (60, 6)
    np.testing.assert_allclose(q[:, 1], angles["knee_left"], atol=1e-12)
    # Right limb = left half a period later; exact derivatives.
    np.testing.assert_allclose(ref.evaluate(np.array(0.3 + T / 2))[0][3:], ref.evaluate(np.array(0.3))[0][:3], atol=1e-12)
    np.testing.assert_allclose(qd[:, 1], -0.3 * 4 * np.pi / T * np.sin(4 * np.pi * phase), atol=1e-10)
    with pytest.raises(ValueError, match="missing joint 'hip_left'"):
        gait.fit_reference(phase, {"ankle_left": angles["ankle_left"], "knee_left": angles["knee_left"]})
    with pytest.raises(ValueError, match="unknown joint"):
        gait.fit_reference(phase, dict(angles, elbow=angles["knee_left"]))


def test_fit_gait_command_and_files(tmp_path):
    phase = np.linspace(0, 100, 51)
    lines = ["percent_cycle,ankle_left_deg,knee_left_deg,hip_left_deg"]
    for p in phase:
        lines.append(f"{p},{5 * np.sin(2 * np.pi * p / 100)},{30 + 25 * np.cos(2 * np.pi * p / 100)},{20 * np.cos(2 * np.pi * p / 100)}")
    src = tmp_path / "lab.csv"
    src.write_text("\n".join(lines) + "\n")
    out = tmp_path / "gait.json"
    assert cli.main(["fit-gait", str(src), "-o", str(out), "--order", "4"]) == 0
    ref = gait.load_gait(out)
    assert ref.period == 1.135 and ref.joints[1].order == 4
    assert ref.joints[1].a0 == pytest.approx(np.radians(30), abs=1e-12)
    assert ref.joints[1].a[0] == pytest.approx(np.radians(25), abs=1e-12)
    # Round trip through the file keeps every coefficient.
    again = gait.JointReference.from_json_text(ref.to_json())
    for a, b in zip(again.joints, ref.joints):
        assert a.a == b.a and a.b == b.b and a.a0 == b.a0
    bad = tmp_path / "bad.csv"
    bad.write_text("percent_cycle,knee_left_deg\n0,abc\n")
    assert cli.main(["fit-gait", str(bad), "-o", str(tmp_path / "x.json")]) == 2
    with pytest.raises(ValueError, match="non-number 'abc'"):
        gait.read_gait_csv(bad)
    with pytest.raises(FileNotFoundError):
        gait.load_gait(tmp_path / "missing.json")
    doc = json.loads(ref.to_json())
    doc["period"] = 0
    (tmp_path / "p.json").write_text(json.dumps(doc))
    with pytest.raises(ValueError, match="'period' must be > 0"):
        gait.load_gait(tmp_path / "p.json")
    del doc["joints"]["knee_left"]
    doc["period"] = 1.135
    (tmp_path / "m.json").write_text(json.dumps(doc))
    with pytest.raises(ValueError, match="missing joint 'knee_left'"):
        gait.load_gait(tmp_path / "m.json")


def test_gait_file_hat_start(tmp_path):
    ref = gait.default_gait()
    h = ref.hat_start
    assert h is not None and h.shape == (6,) and 0.9 < h[2] < 1.3 and 1.0 < h[4] < 1.5  # y (m), x' (m/s)
    ref.hat_start = h + 1.0
    again = gait.JointReference.from_json_text(ref.to_json())
    np.testing.assert_array_equal(again.hat_start, h + 1.0)
    ref.hat_start = None
    assert gait.JointReference.from_json_text(ref.to_json()).hat_start is None
    with pytest.raises(ValueError, match="hat_start"):
        ref.hat_start = [0.0, np.nan, 1.0, 0.0, 1.0, 0.0]
    doc = json.loads(gait.default_gait().to_json())
    doc["hat_start"] = [0.0, 1.0]
    with pytest.raises(ValueError, match="'hat_start' must be 6 numbers"):
        gait.JointReference.from_json_text(json.dumps(doc))
    doc["hat_start"] = [0.0, 0.0, "high", 0.0, 1.0, 0.0]
    with pytest.raises(ValueError, match=r"'hat_start'\[2\] must be a number"):
        gait.JointReference.from_json_text(json.dumps(doc))


def test_gait_from_argument(model):
    assert gait.gait_from_argument(model, None).name == gait.default_gait().name
    kb = gait.gait_from_argument(model, "knee-bend")
    assert kb.hat_start is None and "knee" in kb.name.lower()
    assert gait.gait_from_argument(model, "designed").to_json() == gait.designed_gait().to_json()
    assert gait.gait_from_argument(model, "normative").name == "normative"
    for name in gait.NAMED_GAITS:  # every listed name loads
        assert gait.gait_from_argument(model, name).period > 0


def test_normative_curves_fit(tmp_path):
    phase, angles = gait.read_normative_csv(NORMATIVE)
    assert len(phase) == 50 and phase[0] == 0.0  # the 100 % row repeats 0 %
    # Hip relative to the HAT: hip flexion minus pelvic tilt (33.5 - 10.9 deg at heel contact).
    assert np.degrees(angles["hip_left"][0]) == pytest.approx(33.546 - 10.891, abs=1e-9)
    ref = gait.fit_reference(phase, angles, 1.135, 8)
    q, _, _ = ref.evaluate(phase * 1.135)
    for k, j in enumerate(("ankle_left", "knee_left", "hip_left")):
        assert np.degrees(np.sqrt(np.mean((q[:, k] - angles[j]) ** 2))) < 1.0
    out = tmp_path / "normative.json"
    assert cli.main(["fit-gait", str(NORMATIVE), "--normative", "-o", str(out)]) == 0
    assert gait.load_gait(out).joints[0].order == 8


def test_knee_bend_orbit_and_reference_checks(model, knee_bend):
    ref, orbit, cycle = knee_bend
    assert orbit.converged and orbit.residual <= 1e-10
    mult = np.abs(orbit.multipliers)
    assert np.sum(np.abs(orbit.multipliers - 1) < 1e-6) == 1
    assert np.sort(mult)[-2] < 0.95  # stable apart from the unit multiplier
    checks = experiments.check_reference(model, cycle, orbit, gains=(1500.0,), cycles=3, methods=("cvode",))
    assert checks.max_hat_feedforward_rel < 1e-6
    assert checks.max_residual_rel < 1e-4  # the unactuated HAT: the table round-off of eq. (2.8)
    assert checks.on_cycle_deviation[1500.0] < 1e-6
    assert "returns to x_r" in checks.perturbed[(1500.0, "cvode")]
    assert any("eq. (2.8)" in line for line in checks.lines())


def test_return_from_papers_start(model, knee_bend):
    # the paper's experiment in one place: per-cycle distances from x_r of the run from theta +
    # 0.001 rad, against the same run simulated and measured here; a fall is named as one
    ref, orbit, cycle = knee_bend
    x0 = protocol.papers_start(cycle)
    assert x0[0] - cycle.state(0.0)[0] == protocol.PAPERS_START_TILT and np.array_equal(x0[1:], cycle.state(0.0)[1:])
    assert np.allclose(protocol.papers_start(cycle, 0.3)[1:], cycle.state(0.0, 0.3)[1:])
    back = experiments.return_from_papers_start(model, cycle, 1500.0, 10.0, 3, samples_per_cycle=50)
    T = cycle.period
    r = fg.simulate(model, x0, (0.0, 3 * T), gait.TrackingLaw(model, cycle, 1500.0, 10.0), "cvode",
                    t_eval=np.linspace(0.0, 3 * T, 151))
    d = np.delete(np.abs(r.x - cycle.state(r.t)), 1, axis=1).max(axis=1)
    expected = [d[k * 50:(k + 1) * 50 + 1].max() for k in range(3)]
    assert np.allclose(back.distances, expected, rtol=1e-9, atol=1e-15)
    assert back.returns and not back.fell and "returns to x_r" in back.summary()
    # the linearised run: the same start 1000 times closer, its distances from the run started on
    # x_r scaled back up; and this run's from that one
    small = fg.simulate(model, protocol.papers_start(cycle, tilt=protocol.PAPERS_START_TILT * 1e-3), (0.0, 3 * T),
                        gait.TrackingLaw(model, cycle, 1500.0, 10.0), "cvode", t_eval=np.linspace(0.0, 3 * T, 151))
    on = fg.simulate(model, cycle.state(0.0), (0.0, 3 * T), gait.TrackingLaw(model, cycle, 1500.0, 10.0), "cvode",
                     t_eval=np.linspace(0.0, 3 * T, 151))
    d = np.delete(np.abs(small.x - on.x), 1, axis=1).max(axis=1) / 1e-3
    assert np.allclose(back.linear, [d[k * 50:(k + 1) * 50 + 1].max() for k in range(3)], rtol=1e-9, atol=1e-12)
    d = np.delete(np.abs(r.x - on.x), 1, axis=1).max(axis=1)
    assert np.allclose(back.from_on_cycle, [d[k * 50:(k + 1) * 50 + 1].max() for k in range(3)], rtol=1e-9, atol=1e-15)
    assert experiments.return_from_papers_start(model, cycle, 1500.0, 10.0, 3, samples_per_cycle=50, linear=False).linear is None
    # the verdict: halving is not returning while the linearisation has decayed far more
    ok = types.SimpleNamespace(status="success", wall_time=0.0)
    d = np.array([0.5, 0.3, 0.22])
    assert not protocol.ReturnRun(ok, T, d, np.array([0.4, 0.05, 0.0033]), d).returns
    assert protocol.ReturnRun(ok, T, d, np.array([0.4, 0.2, 0.15]), d).returns
    # measured from the integrator's own run on x_r, a run 0.22 from x_r can be back on that
    assert protocol.ReturnRun(ok, T, d, np.array([0.4, 0.05, 0.0033]), np.array([0.5, 0.01, 0.005])).returns
    assert protocol.ReturnRun(ok, T, d).returns  # no linearised run: the share alone
    assert not protocol.ReturnRun(ok, T, np.array([0.5, 0.3, 0.3]), np.array([0.4, 0.2, 0.15]), d).returns
    assert not protocol.ReturnRun(ok, T, d, np.zeros(0), np.zeros(0)).returns  # the linearised run fell
    assert "one cycle, no verdict" in protocol.ReturnRun(ok, T, np.array([0.5])).summary()
    # near an unstable x_r a run is not back, however close it came
    near = protocol.ReturnRun(ok, T, d, np.array([0.4, 0.2, 0.15]), d, max_multiplier=1.4)
    assert not near.returns and "x_r unstable here: max |multiplier| 1.400" in near.summary()
    assert protocol.ReturnRun(ok, T, d, np.array([0.4, 0.2, 0.15]), d, max_multiplier=0.72).returns
    assert back.max_multiplier == pytest.approx(floquet.floquet(model, cycle, 1500.0).max_multiplier, abs=1e-3)
    falls = experiments.return_from_papers_start(model, cycle, 100.0, 10.0, 5, method="euler")
    assert falls.fell and not falls.returns and falls.summary().startswith("falls at t = ")
    assert len(falls.distances) == int(falls.result.t_final // T)
    with pytest.raises(ValueError, match="cycles must be an integer >= 1, got 0"):
        experiments.return_from_papers_start(model, cycle, 1500.0, cycles=0)
    with pytest.raises(TypeError, match="samples_per_cycle must be an integer, got float"):
        experiments.return_from_papers_start(model, cycle, 1500.0, samples_per_cycle=1.5)
    with pytest.raises(TypeError, match="linear must be True or False"):
        experiments.return_from_papers_start(model, cycle, 1500.0, linear=np.nan)
    with pytest.raises(TypeError, match="ReferenceCycle"):
        protocol.papers_start(ref)
    assert protocol.papers_start(cycle, tilt=-0.01)[0] == pytest.approx(cycle.state(0.0)[0] - 0.01, abs=1e-15)
    for bad in (np.nan, np.inf):
        with pytest.raises(ValueError, match=r"tilt \(rad\) must be finite"):
            protocol.papers_start(cycle, tilt=bad)
    for bad in ("0.1", True):
        with pytest.raises(TypeError, match=r"tilt \(rad\) must be a number"):
            protocol.papers_start(cycle, tilt=bad)


def test_constraint_model_topples_on_the_normative_curves(model):
    # Textbook curves are not consistent with this body (docs/designed_gait.md).
    phase, angles = gait.read_normative_csv(NORMATIVE)
    ref = gait.fit_reference(phase, angles, 1.135, 8)
    q, qd, _ = ref.evaluate(np.array(0.0))
    stand = fg.standing_state(model, np.r_[0, 0, 0, q])
    x0 = np.r_[0.0, 0.0, stand[2], q, 0.0, 1.1, 0.0, qd]
    r = fg.simulate(model, x0, (0, 5 * 1.135), gait.ConstraintModelLaw(model, ref), "cvode", sample_dt=0)
    assert r.status == "fall" and r.fall_cycle <= 3


def test_figures(model, knee_bend, tmp_path):
    _, _, cycle = knee_bend
    paths = plots.save_reference_figures(model, cycle, tmp_path / "figs", samples=80)
    assert len(paths) == 4
    for p in paths:
        assert pathlib.Path(p).stat().st_size > 5000


def test_gait_file_is_the_file_a_gait_argument_reads(tmp_path):
    """One rule for what a --gait value reads (the inputs' records hash it): a shipped name its
    package file, None and "default" the default's, a path itself, the knee-bend reference none."""
    assert gait.gait_file(None) == gait.gait_file("default") == gait.DEFAULT_GAIT
    assert gait.gait_file("designed") == gait.DESIGNED_GAIT
    assert gait.gait_file(tmp_path / "g.json") == tmp_path / "g.json"
    assert gait.gait_file("knee-bend") is None
    with pytest.raises(TypeError, match="gait must be"):
        gait.gait_file(5)
