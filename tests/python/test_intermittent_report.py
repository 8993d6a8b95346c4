"""The intermittent-control report, its figures, the impact-landing gait and the P analogue."""

import os
import re

import numpy as np
import pytest

import flexgait as fg
from flexgait import experiments, protocol
from flexgait import gait, plots
from flexgait.cli.commands import intermittent_report
from flexgait import intermittent as it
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


def test_report_at_a_tiny_size(tmp_path, capsys):
    args = ["--quick", "--gait", "designed", "--phi", "2", "--w", "2", "--cycles", "6", "--gain-axis", "2", "--gain-cycles", "6",
            "--trace-cycles", "6", "--figures", str(tmp_path)]
    assert intermittent_report.main(args) == 0
    out = capsys.readouterr().out
    assert "documented P = 200" in out and "-> analogue by the rule: 200 (matches)" in out
    assert re.search(r"SMC-onset: falls at 5\.\d\d T", out)
    assert re.search(r"SMC-phase: walks 6 cycles \(dist \d\.\de-0\d\)", out)
    assert re.search(r"LCC      : walks 6 cycles", out)
    assert "double support of x_r 9.0 % T per step" in out  # measures.feet_loaded, the gait measure's 9.0 %
    for item in ("[5]", "[6]", "[7]"):
        assert item in out
    assert re.search(r"\[5\].*\n.*\n.*SMC-phase: walks 6 cycles.*\n\s+holds: partly", out)
    assert not re.search(r"\bnan\b.*linear max", out)
    for f in ("fig8_smc_onset.png", "fig8_smc_phase.png", "fig9_lcc.png", "fig10_window_map.png",
              "fig11_gain_map.png"):
        assert os.path.getsize(tmp_path / f) > 1000
