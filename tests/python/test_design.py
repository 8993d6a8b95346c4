"""The ground-frame gait design (flexgait.design) and its walking measures."""

import json
import os

import numpy as np
import pytest

import flexgait as fg
from flexgait import design as D
from flexgait import gait

HERE = os.path.dirname(__file__)
CANDIDATE = os.path.join(HERE, "..", "..", "data", "gaits", "walking_candidate.json")


@pytest.fixture(scope="module")
def model():
    return fg.make_model()


@pytest.fixture(scope="module")
def designed(model):
    return D.design_reference(model, D.GaitDesign(), name="flexgait walking (ground-frame design)")


def test_design_inputs_are_checked():
    with pytest.raises(ValueError, match="unknown GaitDesign key"):
        D.GaitDesign.from_dict({"step_lenght": 0.6})
    with pytest.raises(ValueError, match="finite"):
        D.GaitDesign(step_length=float("nan"))
    with pytest.raises(ValueError, match="phases must satisfy"):
        D.GaitDesign(heel_off=0.05)
    with pytest.raises(ValueError, match="double_support"):
        D.GaitDesign(double_support=0.3)


def test_designed_stance_feet_stay_put(model, designed):
    _, _, g = designed
    d = g.design
    sink = (model.body_weight / (2 * model.parameters.contact_stiffness)) ** (1 / 3)
    pts = [fg.body_points(model, q) for q in g.q]
    heel = np.array([p["heel_left"] for p in pts])
    toe = np.array([p["toe_left"] for p in pts])
    u = g.phase
    heel_on = u < d.heel_off  # heel rocker and flat foot: the heel is the pivot
    toe_on = (u >= d.foot_flat) & (u < d.toe_off)  # flat foot and toe rocker
    assert np.ptp(heel[heel_on, 0]) < 1e-9 and np.allclose(heel[heel_on, 1], -sink, atol=1e-9)
    assert np.ptp(toe[toe_on, 0]) < 1e-9 and np.allclose(toe[toe_on, 1], -sink, atol=1e-9)
    # one stride between consecutive left heel contacts, one step to the right one
    right = np.array([p["heel_right"] for p in pts])
    i = np.searchsorted(u, 0.5 + 0.05)
    assert right[i, 0] - heel[0, 0] == pytest.approx(d.step_length, abs=1e-9)
    assert g.zmp_error < 2e-3  # the HAT path puts the ZMP where designed (m)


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


def test_regeneration_reproduces_the_shipped_candidate(designed):
    ref, _, _ = designed
    with open(CANDIDATE) as fh:
        shipped = json.load(fh)
    mine = json.loads(ref.to_json())
    assert shipped["source"] == mine["source"]  # the design inputs are recorded in the file
    for joint, s in shipped["joints"].items():
        m = mine["joints"][joint]
        assert m["a0"] == pytest.approx(s["a0"], abs=1e-9)
        np.testing.assert_allclose(m["a"], s["a"], atol=1e-9)
        np.testing.assert_allclose(m["b"], s["b"], atol=1e-9)


def test_constraint_model_walks_the_designed_stride(model, designed):
    ref, hat, _ = designed
    opt = gait.OrbitOptions()
    opt.transient_cycles = 0
    orbit = gait.constraint_orbit(model, ref, hat_guess=hat, options=opt)
    assert orbit.converged, orbit.message
    # no shuffling: the orbit's stride is the designed one within 2 % (slip would shorten it)
    assert orbit.stride == pytest.approx(2 * D.GaitDesign().step_length, rel=0.02)
    m = D.measure_walking(model, ref, orbit)
    assert 1.1 <= m.speed <= 1.4
    assert m.stance_slip < 5e-3
    assert abs(m.left_heel_contact_phase) < 0.05
    assert 0.05 < m.double_support < 0.15
    assert all(np.isfinite(v) for v in (m.min_swing_clearance, m.max_grf, *m.grf_peaks))
    assert any("speed" in line for line in m.lines())


def test_measure_walking_refuses_an_unconverged_orbit(model, designed):
    ref, hat, _ = designed
    fallen = gait.constraint_orbit(model, ref, hat_guess=hat + np.r_[0.0, 0.0, -0.3, 0.0, 0.0, 0.0])
    assert not fallen.converged
    with pytest.raises(ValueError, match="converged orbit"):
        D.measure_walking(model, ref, fallen)
