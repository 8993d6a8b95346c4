"""The intermittent-control study through ``flexgait intermittent`` and ``flexgait report``, its
figures, the impact-landing gait and the P analogue."""

import os
import re

import numpy as np
import pytest

from flexgait import experiments, protocol
from flexgait import cli, gait, plots
from flexgait.experiments import study


@pytest.fixture(scope="module")
def cycle(model):
    return gait.reference_cycle(model, gait.designed_gait())


def test_the_analogue_is_the_documented_p_and_follows_its_rule(model, cycle):
    assert protocol.p_analogue("designed") == 200.0
    assert protocol.p_analogue() == protocol.p_analogue("default") == protocol.p_analogue(None) == protocol.p_analogue(gait.DEFAULT_GAIT_NAME)
    assert protocol.p_analogue("impact-landing") == 220.0
    with pytest.raises(ValueError, match="no documented P analogue"):
        protocol.p_analogue("knee-bend")
    # the rule on the two P around it: 210 falls after 5 T, 200 before
    scan = experiments.scan_p_analogue(model, cycle, [210.0, 200.0], cycles=protocol.P_ANALOGUE_WITHIN + 1)
    assert scan.analogue == 200.0
    assert scan.fall_time[0] > protocol.P_ANALOGUE_WITHIN > scan.fall_time[1]
    assert np.all(scan.max_multiplier > 1.0) and len(scan.settled) == 0


def test_the_normative_gaits_analogue_follows_the_rule(model):
    # the shipped normative gait (docs/optimize.md): 200 falls after 5 T (5.17), 190 before (4.63)
    assert protocol.p_analogue("normative") == 190.0
    ref = gait.gait_from_argument(model, "normative")
    cycle = gait.reference_cycle(model, ref, gait.constraint_orbit(model, ref))
    scan = experiments.scan_p_analogue(model, cycle, [200.0, 190.0], cycles=protocol.P_ANALOGUE_WITHIN + 1)
    assert scan.analogue == 190.0
    assert scan.fall_time[0] > protocol.P_ANALOGUE_WITHIN > scan.fall_time[1]


def test_impact_landing_loads_by_name_and_is_on_its_orbit(model):
    ref = gait.gait_from_argument(model, "impact-landing")
    assert ref.period == pytest.approx(1.135)
    assert gait.impact_landing_gait().hat_start is not None
    orbit = gait.constraint_orbit(model, ref)
    assert orbit.converged and "after 0 Newton iterations" in orbit.message
    assert gait.gait_from_argument(model, "default").to_json() == gait.default_gait().to_json()


def test_the_study_and_the_gait_measures_count_double_support_by_one_rule(model):
    # measures.feet_loaded: the study's double-support phases of x_r and measure_walking's share
    # on the constraint-model orbit agree on every shipped walking gait (the same motion)
    from flexgait.gait import measures

    for name in ("designed", "impact-landing", "normative"):
        ref = gait.gait_from_argument(model, name)
        orbit = gait.constraint_orbit(model, ref)
        _, _, share = study.double_support(model, gait.reference_cycle(model, ref, orbit))
        assert share == pytest.approx(measures.measure_walking(model, ref, orbit).double_support, abs=1e-3), name
    # and the figures' grey bands turn loaded samples into intervals by the same rule as the study
    t = np.arange(6) / 6
    assert measures.mask_intervals(t, [1, 1, 0, 0, 1, 1], end=1.0) == [(0.0, t[2]), (t[4], 1.0)]
    assert measures.mask_intervals(t, [0, 1, 0, 1, 0, 1]) == [(t[1], t[2]), (t[3], t[4]), (t[5], t[5])]
    assert measures.mask_intervals(t, np.zeros(6, bool)) == []
    q = np.zeros(9)
    with pytest.raises(ValueError, match="non-finite entry 0"):
        measures.feet_loaded(model, np.full(9, np.nan), q)
    with pytest.raises(ValueError, match=r"shape \(9,\) or \(N, 9\)"):
        measures.feet_loaded(model, np.zeros(5), q)
    with pytest.raises(TypeError, match="q and qd must be arrays of numbers"):
        measures.feet_loaded(model, "abc", q)


def test_figure_functions_write_files(model, cycle, tmp_path):
    plt = plots.style.pyplot()
    tr = study.trace(model, cycle, "LCC", protocol.p_analogue("designed"), cycles=2, samples_per_cycle=50)
    assert not tr.fell and tr.on.any() and tr.c.shape == (len(tr.t), 3) and tr.grf.shape == (len(tr.t), 2)
    pd = study.trace(model, cycle, "PD", 150.0, cycles=5, samples_per_cycle=50)
    assert pd.fell and pd.t[-1] <= pd.fall_time < pd.t[-1] + cycle.period / 50  # the trace ends at the fall
    ws = study.window_study(model, cycle, protocol.p_analogue("designed"), phi_on=[0.003, 0.5], w=[0.05, 0.1], controllers=("LCC",),
                            cycles=2)
    # the gait's own double support (measures.feet_loaded: docs/designed_gait.md's 9.0 %)
    assert ws.ds_share == pytest.approx(0.090, abs=0.002) and ws.map.dist["LCC"].shape == (2, 2)
    figs = {"f8.png": plots.figure8_smc(tr), "f9.png": plots.figure9_lcc(pd), "f10.png": plots.figure10_window_map(ws)}
    for name, fig in figs.items():
        fig.savefig(tmp_path / name, dpi=40)
        plt.close(fig)
        assert (tmp_path / name).stat().st_size > 1000


def _flexgait(capsys, *args):
    assert cli.main([str(a) for a in args]) == 0
    return capsys.readouterr().out


def test_the_study_at_a_tiny_size(tmp_path, capsys):
    """Every experiment of §5 on the designed gait at a tiny size, into one folder, and claims
    5-7 read back from its files (what python -m flexgait.intermittent_report printed)."""
    res = tmp_path / "results"
    common = ["--set", "gait.name=designed", "--set", "intermittent.cycles=6", "--workers", "1", "--quiet",
              "--out", res, "--set", "output.figures=false"]
    out = _flexgait(capsys, "intermittent", "--experiment", "analogue", "--set", "gait.name=designed",
                    "--set", "analogue.cycles=6", "--workers", "2")
    assert "documented P = 200" in out and "-> analogue by the rule: 200 (matches)" in out
    out = _flexgait(capsys, "intermittent", *common)
    assert out.startswith("P = [200.0, 200.0, 200.0], D = 10; U_int: P+ = 500, D+ = 10, phi_on = 0.003, w = 0.1 s")
    assert re.search(r"SMC-onset: falls at 5\.\d\d T; effort [\d.e+]+ N\^2 m\^2 s/cycle, power [\d.]+ W; linear max", out)
    assert re.search(r"SMC-phase: walks 6 cycles \(dist \d\.\de-0\d\)", out)
    assert re.search(r"LCC      : walks 6 cycles", out)
    assert not re.search(r"\bnan\b.*linear max", out)
    out = _flexgait(capsys, "intermittent", *common, "--experiment", "window-map", "--set", "window_map.phi_points=2",
                    "--set", "window_map.w_points=2")
    assert "double support of x_r 9.0 % T per step" in out  # measures.feet_loaded, the gait measure's 9.0 %
    assert re.search(r"SMC-phase: min stabilizing w [\d.]+ % T .* walking cells with phi_on in double support", out)
    assert "linear prediction: " in out
    out = _flexgait(capsys, "intermittent", *common, "--experiment", "gain-map", "--set", "gain_map.points=2")
    assert re.search(r"\d+ cells of 2\^3 where continuous PD is unstable", out)
    assert re.search(r"SMC-phase: walks \d+/\d+ .*; linear: ", out) and "medians over the" in out
    out = _flexgait(capsys, "report", tmp_path)
    text = (tmp_path / "report.md").read_text()
    for item in (5, 6, 7):
        assert f"\n| {item} |" in text
    assert re.search(r"\n\| 5 \|[^\n]*SMC-phase: walks 6 cycles[^\n]*\| partly \|", text)
    for f in ("fig8_smc_onset.png", "fig8_smc_phase.png", "fig9_lcc.png", "fig10_window_map.png",
              "fig11_gain_map.png"):
        assert os.path.getsize(tmp_path / "figures" / f) > 1000


def test_a_gait_of_ones_own_needs_its_analogue(tmp_path, capsys):
    """intermittent.P = "analogue" is documented for the shipped gaits only: another gait is told
    which command finds one, before any run."""
    assert cli.main(["intermittent", "--set", "gait.name=knee-bend", "--out", str(tmp_path)]) == 2
    cap = capsys.readouterr()
    assert "intermittent.P = \"analogue\"" in cap.err and "flexgait intermittent --experiment analogue" in cap.err
    assert cap.err.count("\n") == 1 and not list(tmp_path.glob("*.nc"))
