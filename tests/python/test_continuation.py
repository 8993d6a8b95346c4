"""flexgait.floquet.continuation and ``flexgait continuation``: periodic orbits of the full model
followed in the gains, their crossings, branch switching and criticality (docs/floquet.md,
"Continuation")."""

import numpy as np
import pytest

from flexgait import cli, gait, results
from flexgait.core.names import NOT_X
from flexgait.core.simulate import simulate
from flexgait.experiments import below_edge_run
from flexgait.floquet.continuation import continuation, periodic_orbit
from flexgait.floquet.locus import root_locus
from flexgait.gait import TrackingLaw

pytestmark = pytest.mark.xdist_group("continuation")


@pytest.fixture(scope="module")
def default_cycle(model):
    return gait.reference_cycle(model, gait.default_gait())


@pytest.fixture(scope="module")
def designed_cycle(model):
    ref = gait.designed_gait()
    return gait.reference_cycle(model, ref, gait.constraint_orbit(model, ref))


def _matched(a: np.ndarray, b: np.ndarray) -> float:
    """Largest distance from a multiplier of ``a`` to the nearest of ``b``."""
    return float(np.abs(a[:, None] - b[None, :]).min(axis=1).max())


def test_x_r_branch_retraces_the_root_locus(model, default_cycle):
    """From x_r the branch stays on x_r (x_r is a periodic orbit at every gain set) and its 17
    multipliers are the root locus's (unit one aside) to 1e-6 (the locus on a 16000-step grid:
    within 7e-8 of the CVODES route at rtol 1e-12 on every multiplier; 8000 steps: 4e-6)."""
    c = continuation(model, default_cycle, p_to=150.0, step=50.0, max_step=50.0, max_points=10, switch=False)
    b = c.branches[0]
    assert len(c.branches) == 1 and b.p[0] == 0.0 and b.p[-1] == pytest.approx(150.0)
    assert len(b.p) >= 4 and b.stop.startswith("reached p = 150")
    assert b.distance.max() < 1e-6 and b.stable.all() and not b.events
    loc = root_locus(model, default_cycle, p=b.p, steps=16000)
    for i in range(len(b.p)):
        others = np.delete(loc.multipliers[i], loc.unit_column)
        assert _matched(b.multipliers[i], others) < 1e-6
        assert _matched(others, b.multipliers[i]) < 1e-6


def test_the_default_gaits_flip_is_subcritical_with_a_fold(model, default_cycle):
    """The flip at P = 1010.1 (the root locus's) sends out a period-2T branch on the stable side
    (P > P*): subcritical, amplitude^2 / (P - P*) tending to a positive limit; the branch folds at
    P = 1044.7 and comes back stable — and there, at P = 1041 where x_r is stable too, a run
    from the branch's state stays on it: x_r and a period-2T cycle coexist."""
    c = continuation(model, default_cycle, p_to=492.0, p_from=450.0, step=5.0, max_step=10.0, max_points=18)
    flips = [e for e in c.branches[0].events if e.kind == "flip"]
    assert len(flips) == 1
    e = flips[0]
    assert c.first_loss() is e and c.first_loss(("flip",)) is e and c.first_loss(("branch_point",)) is None
    loc = root_locus(model, default_cycle, p=np.linspace(480.0, 500.0, 201), steps=16000)
    (le,) = [x for x in loc.events if x.kind == "flip"]
    assert e.p == pytest.approx(le.p, abs=0.02) and e.direction == "out"
    # p - p* = coefficient * amplitude^2 < 0: the branch lies at p < p*, P > P*, where x_r is stable
    assert e.criticality == "subcritical" and e.coefficient < 0 and e.child == 1
    two = c.branches[1]
    assert two.period == 2 and two.parent == 0
    P_star = e.gains[0]
    near = two.amplitude < 0.012
    assert near.sum() >= 4
    dP = two.gains[near, 0] - P_star
    ratio = two.amplitude[near] ** 2 / dP
    r1, r0 = np.polyfit(dP, ratio, 1)  # amplitude^2 / (P - P*) -> r0 > 0 as P -> P*: born at P*
    assert np.all(dP > 0) and r0 > 0 and abs(ratio[0] - r0) < 0.05 * r0
    (fold,) = [x for x in two.events if x.kind == "fold"]
    assert fold.gains[0] == pytest.approx(1044.69, abs=0.05) and fold.direction == "in"
    after = np.flatnonzero(two.stable & (two.gains[:, 0] < fold.gains[0] - 2))
    assert len(after)
    j = after[0]
    law = TrackingLaw(model, default_cycle, tuple(two.gains[j]), c.D)
    T = default_cycle.period
    r = simulate(model, two.states[j, 0], (0.0, 10 * T), law, "cvode", rtol=1e-10, atol=1e-12,
                 t_eval=np.arange(1, 11) * T)
    assert r.status == "success"
    drift = np.abs(r.x[1::2][:, NOT_X] - two.states[j, 0][NOT_X]).max()
    assert drift < 1e-5  # periodic with period 2T
    assert np.abs(r.x[0][NOT_X] - two.states[j, 1][NOT_X]).max() < 1e-5
    assert np.abs(r.x[0][NOT_X] - two.states[j, 0][NOT_X]).max() > 0.01  # and not period T


def test_the_designed_gaits_transcritical_branch_is_below_edges_cycle(model, designed_cycle):
    """At the designed gait's +1 crossing (P = 335.7) the crossing branch is found on both sides:
    the half that folds at P = 350.8 and comes back stable reaches P = 300 at the period-T cycle
    the run from the paper's start settles on (below_edge: 0.0455 from x_r)."""
    c = continuation(model, designed_cycle, p_to=1200.0, p_from=1146.0, step=10.0, max_step=40.0, max_points=24)
    (bp,) = [e for e in c.branches[0].events if e.kind == "branch_point"]
    assert bp.gains[0] == pytest.approx(335.71, abs=0.05) and bp.criticality == "transcritical"
    ends = [b for b in c.branches[1:] if b.p[-1] == pytest.approx(1200.0) and b.stable[-1]]
    assert len(ends) == 1
    b = ends[0]
    assert [x.kind for x in b.events] == ["fold"] and b.events[0].gains[0] == pytest.approx(350.83, abs=0.05)
    run = below_edge_run(model, designed_cycle, 300.0, cycles=16)
    assert run.outcome == "settled"
    assert b.distance[-1] == pytest.approx(run.distance, abs=2e-4)


def test_periodic_orbit_finds_x_r_and_refuses_a_start_that_falls(model, default_cycle):
    x, mu = periodic_orbit(model, default_cycle, 1500.0)
    assert np.abs(x - default_cycle.state(np.array(0.0)))[NOT_X].max() < 1e-6
    assert np.abs(mu).max() == pytest.approx(0.7199, abs=1e-3)
    bad = default_cycle.state(np.array(0.0))
    bad[0] += 0.6
    with pytest.raises(ValueError, match="x0 is not near a periodic orbit"):
        periodic_orbit(model, default_cycle, 1500.0, x0=bad)


@pytest.mark.parametrize("kwargs, message", [
    (dict(p_to=1600.0), r"leave \[0, 1e\+06\] at p = 1600 \(p_to\)"),
    (dict(p_from=-1e6), r"at p = -1e\+06 \(p_from\)"),
    (dict(step=0.0), "step"),
    (dict(step=float("nan")), "step"),
    (dict(step=-1.0), "step"),
    (dict(max_step=1.0), "max_step"),
    (dict(p_to=0.0), "p_to must differ from p_from"),
    (dict(p_to=float("inf")), "p_to"),
    (dict(direction=(0, 0, 0)), "direction must not be zero"),
    (dict(direction=(1, 1)), "direction"),
    (dict(max_points=1), "max_points"),
    (dict(period=0), "period"),
    (dict(phi0=1.0), "phi0"),
    (dict(D=-1.0), "D"),
    (dict(switch="yes"), "switch"),
    (dict(x0=np.full(18, np.nan)), "x0"),
    (dict(x0=np.zeros(17)), "x0"),
])
def test_bad_input_is_named(model, default_cycle, kwargs, message):
    with pytest.raises((ValueError, TypeError), match=message):
        continuation(model, default_cycle, **kwargs)


def test_a_start_that_is_not_a_periodic_orbit_is_named(model, default_cycle):
    x0 = default_cycle.state(np.array(0.0))
    x0[0] += 0.6  # the HAT far forward: the shooting run falls
    with pytest.raises(ValueError, match="x0 is not near a period-1T orbit at p = p_from = 0"):
        continuation(model, default_cycle, x0=x0)


def test_the_command_writes_the_branches_and_the_diagram(tmp_path, capsys):
    out = tmp_path / "c"
    assert cli.main(["continuation", "--set", "continuation.p_to=40", "--set", "continuation.step=20",
                     "--set", "continuation.max_step=20", "--set", "continuation.switch=false", "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "branch 0: period 1T, 3 points, p from 0 to 40 (from x_r)" in text
    ds = results.load(out / "continuation.nc")
    cont = results.continuation_from(ds)
    b = cont.branches[0]
    assert b.p.tolist() == pytest.approx([0.0, 20.0, 40.0])
    assert np.abs(b.multipliers[0]).max() == pytest.approx(0.7199, abs=1e-3)
    assert (out / "figures" / "bifurcation_diagram.png").stat().st_size > 10000
    for setting, key in (("continuation.step=0", "continuation.step"), ("continuation.p_to=2000", "continuation.p_to"),
                         ("continuation.max_step=1", "continuation.max_step"),
                         ("continuation.p_to=0", "continuation.p_to must differ")):
        assert cli.main(["continuation", "--set", setting, "--out", str(tmp_path / "x")]) == 2
        assert key in capsys.readouterr().err


def test_the_dataset_round_trips_every_branch_and_event(model, designed_cycle, tmp_path):
    c = continuation(model, designed_cycle, p_to=1170.0, p_from=1160.0, step=5.0, max_step=5.0, max_points=4)
    path = results.save(results.continuation_dataset(c), tmp_path / "c.nc")
    back = results.continuation_from(results.load(path))
    assert len(back.branches) == len(c.branches) >= 2
    for a, b in zip(c.branches, back.branches):
        assert (a.period, a.origin, a.parent, a.stop) == (b.period, b.origin, b.parent, b.stop)
        np.testing.assert_array_equal(a.p, b.p)
        np.testing.assert_array_equal(a.multipliers, b.multipliers)
        np.testing.assert_array_equal(a.states, b.states)
        assert [(e.kind, e.p, e.criticality, e.child) for e in a.events] == \
               [(e.kind, e.p, e.criticality, e.child) for e in b.events]


def test_ctrl_c_keeps_the_branch_found_so_far(model, designed_cycle, monkeypatch):
    """A Ctrl-C (here raised in the 12th stroboscopic flow) ends the continuation with
    ContinuationInterrupted, a KeyboardInterrupt carrying the branch up to where it was."""
    from flexgait.floquet import shooting
    from flexgait.floquet.continuation import ContinuationInterrupted

    real, calls = shooting.StroboscopicMap.flow, []

    def flow(self, *args, **kwargs):
        calls.append(1)
        if len(calls) == 12:
            raise KeyboardInterrupt
        return real(self, *args, **kwargs)

    monkeypatch.setattr(shooting.StroboscopicMap, "flow", flow)
    with pytest.raises(ContinuationInterrupted, match="continuation interrupted: [0-9]+ points on 1 branches kept") as info:
        continuation(model, designed_cycle, p_to=200.0, step=10.0, max_step=10.0, switch=False)
    assert isinstance(info.value, KeyboardInterrupt)
    b = info.value.continuation.branches[0]
    assert len(b.p) >= 2 and b.p[0] == 0.0 and np.all(np.diff(b.p) > 0)
    assert b.stop == f"interrupted (Ctrl-C) at p = {b.p[-1]:.6g}"


def test_ctrl_c_on_the_command_writes_what_was_found(tmp_path):
    """SIGINT to ``flexgait continuation`` after 15 s: exit 130, the branches so far in
    continuation.nc marked interrupted, and the message says where they are."""
    import signal
    import subprocess
    import sys
    import time

    out = tmp_path / "c"
    proc = subprocess.Popen([sys.executable, "-m", "flexgait", "continuation", "--set", "continuation.switch=false",
                             "--out", str(out)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    time.sleep(15)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 130, err
    assert "continuation interrupted" in err and "continuation.nc (attribute interrupted = 1)" in err, err
    ds = results.load(out / "continuation.nc")
    assert int(ds.attrs["interrupted"]) == 1
    b = results.continuation_from(ds).branches[0]
    assert len(b.p) >= 2 and b.stop.startswith("interrupted (Ctrl-C) at p = ")


def test_a_gait_of_another_period(model, tmp_path):
    """The designed gait played in T = 1.0 s instead of 1.135: the stroboscopic map's period is
    the gait's, x_r is retraced, and its multipliers at P = 1500 are floquet's for that cycle."""
    import json

    from flexgait.floquet import floquet

    doc = json.loads(open(gait.DESIGNED_GAIT).read())
    doc["period"] = 1.0
    path = tmp_path / "fast.json"
    path.write_text(json.dumps(doc))
    ref = gait.load_gait(path)
    cycle = gait.reference_cycle(model, ref, gait.constraint_orbit(model, ref))
    c = continuation(model, cycle, p_to=20.0, step=10.0, max_step=10.0, switch=False)
    b = c.branches[0]
    assert c.period_T == cycle.period == 1.0 and len(b.p) == 3 and b.distance.max() < 1e-7
    fl = floquet(model, cycle, 1500.0)
    assert _matched(b.multipliers[0], np.delete(fl.multipliers, fl.unit_index)) < 1e-5
