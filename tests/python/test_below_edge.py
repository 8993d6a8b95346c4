"""flexgait.experiments.below_edge and ``flexgait below-edge``: the full model from the paper's
start just below the stability edge (docs/floquet.md, "Below the edge")."""

import pytest

from flexgait import cli, gait
from flexgait.experiments import below_edge_run


@pytest.fixture(scope="module")
def cycle(model):
    ref = gait.designed_gait()
    return gait.reference_cycle(model, ref, gait.constraint_orbit(model, ref))


def test_settles_onto_a_symmetric_cycle_just_below_the_edge(model, cycle):
    """P = 300 (x_r unstable, multiplier 2.31): the run leaves x_r and settles within 16 cycles
    onto another period-T cycle, 0.0455 from x_r, itself left-right symmetric, the HAT tilted
    back by 0.0053 rad at heel contact (docs/floquet.md)."""
    run = below_edge_run(model, cycle, 300.0, cycles=16)
    assert run.outcome == "settled" and run.settled_cycle <= 13
    assert run.distance == pytest.approx(0.0455, abs=1e-3)
    assert run.strobe_distance[0] == pytest.approx(0.001, rel=1e-9)  # the start: x_r(0) + 0.001 on theta
    assert run.symmetric and run.asymmetry < 1e-4 < run.offset_range
    assert run.tilt_offset == pytest.approx(-0.00525, abs=3e-4)
    assert 0.0 < run.heel_contact_phase < 0.05  # later than x_r's (+0.0007)


def test_falls_further_below(model, cycle, capsys):
    run = below_edge_run(model, cycle, 150.0, cycles=6)
    assert run.outcome == "fall" and 3.0 < run.fall_cycle < 4.0
    assert run.distance is None and run.symmetric is None
    assert cli.main(["below-edge", "--set", "gait.name=designed", "--set", "below_edge.P=150",
                     "--set", "below_edge.cycles=6"]) == 0
    assert "P = 150: falls at t = 3.41 T, in cycle 4 (HAT tilt beyond max_tilt)" in capsys.readouterr().out
    for setting, want in (("below_edge.cycles=3", "below_edge.cycles must be between 6"),
                          ("below_edge.P=[300, -1]", "below_edge.P entry 1: must be >= 0"),
                          ("gains.D=nan", "gains.D must be finite"),
                          ("simulate.perturbation=1", "simulate.perturbation must be <= 0.5")):
        assert cli.main(["below-edge", "--set", setting]) == 2
        cap = capsys.readouterr()
        assert cap.out == "" and cap.err.startswith("flexgait below-edge: error: ") and want in cap.err, cap.err
        assert cap.err.count("\n") == 1


def test_below_a_flip_it_settles_onto_a_period_two_cycle(model):
    """The default gait loses stability at P ~ 1010 by a flip (a multiplier through -1,
    docs/floquet.md): at P = 800 the run from the paper's start settles onto a cycle of period
    2T, its stroboscopic samples alternating between two distances from x_r."""
    ref = gait.default_gait()
    run = below_edge_run(model, gait.reference_cycle(model, ref, gait.constraint_orbit(model, ref)), 800.0)
    assert run.outcome == "period-2" and run.settled_cycle <= 24
    assert sorted([run.distance, run.other_distance]) == pytest.approx([0.0917, 0.1796], abs=2e-3)
    assert "period-2T cycle" in run.line() and run.symmetric is None
