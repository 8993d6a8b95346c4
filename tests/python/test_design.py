"""The ground-frame gait design (flexgait.design), its command (``flexgait design-gait``), the
walking measures (flexgait.gait.measures), and the shipped designed gait (the default until the
optimised one, docs/optimize.md): every criterion of its acceptance (docs/designed_gait.md) checked
on the file itself."""

import json
import pathlib
import subprocess
import sys

import numpy as np
import pytest

import flexgait as fg
from flexgait import cli
from flexgait.design import ground_frame as D
from flexgait import gait
from flexgait.gait.measures import measure_walking
from flexgait.floquet import analyze_monodromy, monodromy_affine, variational_grid

NORMATIVE = pathlib.Path(__file__).resolve().parents[2].parent / "shared" / "data" / "normative-sagittal-gait.csv"


@pytest.fixture(scope="module")
def designed(model):
    return D.design_reference(model, D.GaitDesign(), name="flexgait walking (ground-frame design)")


@pytest.fixture(scope="module")
def shipped(model):
    """The shipped designed gait, its constraint-model orbit from the file's hat_start, x_r."""
    ref = gait.designed_gait()
    orbit = gait.constraint_orbit(model, ref)
    assert orbit.converged, orbit.message
    return ref, orbit, gait.reference_cycle(model, ref, orbit)


def test_design_inputs_are_checked():
    with pytest.raises(ValueError, match="unknown GaitDesign key"):
        D.GaitDesign.from_dict({"step_lenght": 0.6})
    with pytest.raises(ValueError, match="finite"):
        D.GaitDesign(step_length=float("nan"))
    with pytest.raises(ValueError, match="phases must satisfy"):
        D.GaitDesign(heel_off=0.05)
    with pytest.raises(ValueError, match="phases must satisfy"):
        D.GaitDesign(heel_off=0.55)  # three loaded points in double support
    with pytest.raises(ValueError, match="double_support"):
        D.GaitDesign(double_support=0.3)
    with pytest.raises(ValueError, match="load_passes"):
        D.GaitDesign(load_passes=-1)


def test_designed_stance_feet_stay_put_and_load_without_impact(model, designed):
    _, _, g = designed
    d = g.design
    pts = [fg.body_points(model, q) for q in g.q]
    heel = np.array([p["heel_left"] for p in pts])
    toe = np.array([p["toe_left"] for p in pts])
    u = g.phase
    heel_on = u < d.heel_off  # heel rocker and flat foot: the heel is still
    toe_rock = (u >= d.heel_off) & (u < d.toe_off)  # toe rocker: the toe is still
    flat = (u >= d.foot_flat) & (u < d.heel_off)
    assert np.ptp(heel[heel_on, 0]) < 1e-9
    assert np.ptp(toe[toe_rock, 0]) < 1e-9
    assert np.ptp(toe[flat | toe_rock, 0]) < 5e-4  # the flat sole tilts by the depth difference
    # Loaded points sit in the ground by mm (the depth that carries their load) ...
    assert heel[heel_on, 1].max() < 1e-6 and heel[heel_on, 1].min() > -0.015
    assert toe[flat | toe_rock, 1].max() < 1e-3 and toe[flat | toe_rock, 1].min() > -0.015
    # ... and touch down unloaded: the heel at heel contact, the toe at foot flat.
    assert abs(heel[0, 1]) < 1e-6
    i = np.searchsorted(u, d.foot_flat)
    assert abs(toe[i, 1]) < 2e-4
    # one stride between consecutive left heel contacts, one step to the right one
    right = np.array([p["heel_right"] for p in pts])
    j = np.searchsorted(u, 0.5 + 0.05)
    assert right[j, 0] - heel[0, 0] == pytest.approx(d.step_length, abs=1e-9)
    # the HAT path puts the whole-body ZMP where designed, single and double support (m)
    assert np.abs(g.zmp - g.zmp_desired).max() < 1e-4


def test_swing_foot_clears_the_ground_in_the_design(model, designed):
    _, _, g = designed
    d = g.design
    pts = [fg.body_points(model, q) for q in g.q]
    low = np.array([min(p["heel_left"][1], p["toe_left"][1]) for p in pts])
    mid = (g.phase > d.toe_off + 0.05) & (g.phase < 0.95)
    assert low[mid].min() > 0.0


def test_fit_reproduces_the_design(designed):
    ref, _, g = designed
    q, _, _ = ref.evaluate(g.phase * g.design.period)
    assert np.sqrt(np.mean((q - g.q[:, 3:]) ** 2, axis=0)).max() < np.deg2rad(0.1)


def test_regeneration_reproduces_the_shipped_designed_gait(designed):
    ref, _, _ = designed
    with open(gait.DESIGNED_GAIT) as fh:
        shipped = json.load(fh)
    mine = json.loads(ref.to_json())
    # the design inputs are recorded in the file, and they are GaitDesign's defaults
    assert shipped["source"] == mine["source"]
    assert D.GaitDesign.from_dict(json.loads(shipped["source"].split(": ", 1)[1])) == D.GaitDesign()
    # 2e-8 rad: the design's iterated ZMP correction reproduces the file to 6.4e-9 with the NumPy and
    # BLAS builds PyPI serves today (the file was written with others; 1e-9 held there)
    for joint, s in shipped["joints"].items():
        m = mine["joints"][joint]
        assert m["a0"] == pytest.approx(s["a0"], abs=2e-8)
        np.testing.assert_allclose(m["a"], s["a"], atol=2e-8)
        np.testing.assert_allclose(m["b"], s["b"], atol=2e-8)


def test_design_command_writes_a_gait_with_its_orbit(tmp_path, capsys):
    out = tmp_path / "g.json"
    assert cli.main(["design-gait", "-o", str(out), "--set", "design_gait.P=1500"]) == 0
    text = capsys.readouterr().out
    assert "full model, P = 1500, D = 10" in text and "stable" in text and f"wrote {out}" in text
    ref = gait.load_gait(out)
    np.testing.assert_allclose(ref.hat_start, gait.designed_gait().hat_start, atol=1e-7)


def test_design_settings_are_gait_designs_fields():
    """One declaration: design.<name> for every GaitDesign field, its default and unit from there."""
    from dataclasses import fields

    from flexgait.cli import study

    mine = {s.key: s for s in study.settings() if s.key.startswith("design.")}
    assert list(mine) == [f"design.{f.name}" for f in fields(D.GaitDesign)]
    for f in fields(D.GaitDesign):
        s = mine[f"design.{f.name}"]
        assert s.default == f.default and s.unit == f.metadata["unit"] and s.doc == f.metadata["doc"]
    assert D.GaitDesign(**study.defaults()["design"]) == D.GaitDesign()


def _parameters(tmp_path, text):
    path = tmp_path / "p.toml"
    path.write_text(text + "\n")
    return ["--set", f"body.parameters={path}"]


@pytest.mark.parametrize("args, message", [
    (["--set", "design.order=abc"], "--set: design.order must be an integer, got the string 'abc'"),
    (["--set", "design.order=8.5"], "--set: design.order must be an integer, got 8.5"),
    (["--set", "design.step_length=abc"], "--set: design.step_length must be a number, got the string 'abc'"),
    (["--set", "design.step_length"], "--set 'design.step_length': expected section.key=value"),
    (["--set", "design.no_such_key=1"], "--set: unknown study key 'design.no_such_key'"),
    (["--set", "design.double_support=0.3"], "--set: design.double_support = 0.3: GaitDesign: need"),
    (["--set", "design.step_length=0.6", "--set", "design.heel_off=0.55"],
     "--set: design.heel_off = 0.55: GaitDesign: phases must satisfy"),
    (["--set", "design_gait.P=[1500, -1]"], "--set: design_gait.P entry 1: must be >= 0 (a gain), got -1"),
    (["-o", "/nonexistent/folder/g.json"], "-o: the folder of '/nonexistent/folder/g.json' does not exist"),
    (["--set", "compare.normative=/nonexistent.csv"], "compare.normative: file not found: '/nonexistent.csv'"),
    ('contact_damping = "abc"', "parameter 'contact_damping' must be a number, got str"),
    ("contact_dampign = 3", "unknown parameter 'contact_dampign'"),
    ("contact_damping = -1", "parameter 'contact_damping' must be finite and >= 0"),
])
def test_design_command_names_the_bad_key_and_value(tmp_path, capsys, args, message):
    """Bad inputs stop before any design work, with exit code 2 and one line naming them."""
    if isinstance(args, str):  # a line of a body parameter file
        args = _parameters(tmp_path, args)
        message = "body.parameters = '" + str(tmp_path / "p.toml") + "': " + str(tmp_path / "p.toml") + ": " + message
    assert cli.main(["design-gait", *args]) == 2
    cap = capsys.readouterr()
    assert cap.out == ""
    lines = cap.err.splitlines()
    assert len(lines) == 1 and lines[0].startswith("flexgait design-gait: error: " + message), cap.err


def test_python_m_flexgait_design_gait_runs_the_command():
    """scripts/main.sh and the docs call ``python -m flexgait design-gait``."""
    r = subprocess.run([sys.executable, "-m", "flexgait", "design-gait", "--set", "design.order=abc"],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 2, r.stderr
    assert r.stderr.strip() == "flexgait design-gait: error: --set: design.order must be an integer, got the string 'abc'"
    r = subprocess.run([sys.executable, "-m", "flexgait", "design-gait", "--help"], capture_output=True, text=True,
                       timeout=120)
    assert r.returncode == 0 and "usage: flexgait design-gait" in r.stdout and "-o OUTPUT" in r.stdout
    assert "design.step_length [m] = 0.63" in r.stdout and "design.order = 24" in r.stdout


def test_measures_do_not_depend_on_the_designer():
    """flexgait.gait.measures measures any gait: importing it must not load the designer."""
    code = ("import sys, flexgait.gait.measures; "
            "bad = [m for m in ('flexgait.design', 'flexgait.cli') if m in sys.modules]; "
            "print(bad); sys.exit(1 if bad else 0)")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stdout + r.stderr


def test_designed_gait_meets_the_walking_criteria(model, shipped):
    ref, orbit, _ = shipped
    # the file's hat_start is a point of the orbit: no Newton step needed
    assert orbit.newton_iterations <= 1
    # no shuffling: the orbit's stride is the designed one within 2 % (slip would shorten it)
    assert orbit.stride == pytest.approx(2 * D.GaitDesign().step_length, rel=0.02)
    m = measure_walking(model, ref, orbit, str(NORMATIVE) if NORMATIVE.exists() else None)
    assert 1.1 <= m.speed <= 1.4
    assert abs(m.left_heel_contact_phase) < 0.01  # the paper's phase origin
    assert 0.07 < m.double_support < 0.13  # ~10 % per step
    assert m.min_swing_clearance > 5e-3
    assert m.stance_slip < 3e-3
    first, valley, second = m.grf_peaks
    # double-humped, peaks ~1-1.25 body weight (measured 1.07 and 1.24)
    assert 0.95 < first < 1.25 and 0.95 < second < 1.25 and valley < 0.9 and m.max_grf < 1.3
    if m.rms_vs_normative_deg:  # measured 10.0, 21.8, 13.5 deg (docs/designed_gait.md)
        r = m.rms_vs_normative_deg
        assert r["ankle_left"] < 11 and r["knee_left"] < 23 and r["hip_left"] < 15


def test_designed_gait_stability_structure(model, shipped):
    """Item 2 of the acceptance, D = 10 on every joint: stable at P = 1500 (every multiplier but
    the unit one inside the unit circle). The paper's cycle is unstable at 700; ours is stable
    from P ~ 340 to ~ 2180 on the diagonal (docs/designed_gait.md), so 700 is stable and 300 and
    3000 are not."""
    _, _, cycle = shipped
    grid = variational_grid(model, cycle, 0.0, 2000)
    result = {P: analyze_monodromy(monodromy_affine(grid, P, 10.0)) for P in (3000.0, 1500.0, 700.0, 300.0)}
    assert result[1500.0].stable and result[1500.0].max_multiplier < 0.9
    assert result[700.0].stable
    assert not result[300.0].stable and not result[3000.0].stable
    # the fast path agrees with the CVODES variational route on this walking cycle
    from flexgait.floquet import floquet

    exact = floquet(model, cycle, 1500.0, 10.0)
    assert exact.max_multiplier == pytest.approx(result[1500.0].max_multiplier, rel=1e-5)


def test_growth_along_the_cycle_multiplies_to_the_multiplier(model, shipped):
    """The pieces' growth factors of a real mode multiply to its multiplier."""
    from flexgait.floquet import growth_along_cycle

    _, _, cycle = shipped
    g = growth_along_cycle(model, cycle, 300.0, 10.0, pieces=20)
    assert abs(g.multiplier.imag) < 1e-9 and abs(g.multiplier) > 1.0  # the real unstable one
    assert np.prod(g.growth) == pytest.approx(abs(g.multiplier), rel=1e-5)
    assert np.all(g.stretch >= g.growth * (1 - 1e-9)) and len(g.phase) == 20


def test_measure_walking_refuses_an_unconverged_orbit(model, designed):
    ref, hat, _ = designed
    fallen = gait.constraint_orbit(model, ref, hat_guess=hat + np.r_[0.0, 0.0, -0.3, 0.0, 0.0, 0.0])
    assert not fallen.converged
    with pytest.raises(ValueError, match="converged orbit"):
        measure_walking(model, ref, fallen)
