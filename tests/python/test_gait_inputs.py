"""The gait tools refuse nonsense inputs before any work, naming the file, column, row and value
(issue 31, items 8, 9 and 11): gait CSVs and normative curves (flexgait.gait.files), gait files'
format version (load_gait), the fit's RMS error (fit_reference), the optimiser's settings whose
0 or negative values mean nothing (design/optimize/options.py) and design-gait's inputs."""

import json
import os
import pathlib

import numpy as np
import pytest

from flexgait import cli, gait
from flexgait.cli.commands import design_gait
from flexgait.design import optimize

PHASE = np.linspace(0.0, 100.0, 21)  # percent, 0 and 100 both: the closing row repeats the first


def _csv(tmp_path, name, rows, header="percent_cycle,ankle_left_deg,knee_left_deg,hip_left_deg"):
    path = tmp_path / name
    path.write_text(header + "\n" + "".join(",".join(f"{v!r}" if isinstance(v, float) else str(v) for v in r) + "\n"
                                            for r in rows))
    return path


def _good_rows():
    c = np.cos(2 * np.pi * PHASE / 100)
    return [[float(p), float(5 * s), float(30 + 25 * k), float(20 * k)]
            for p, s, k in zip(PHASE, np.sin(2 * np.pi * PHASE / 100), c)]


def _refused(tmp_path, capsys, path, *words):
    """The file is refused by the API (ValueError) and by fit-gait (exit 2, one line), each naming ``words``."""
    with pytest.raises(ValueError) as err:
        gait.read_gait_csv(path)
    for w in (str(path),) + words:
        assert w in str(err.value), (w, str(err.value))
    out = tmp_path / "out.json"
    assert cli.main(["fit-gait", str(path), "-o", str(out)]) == 2
    cap = capsys.readouterr()
    lines = cap.err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("flexgait fit-gait: error: "), cap.err
    for w in words:
        assert w in lines[0], (w, lines[0])
    assert not out.exists()
    return str(err.value)


def test_a_good_file_still_fits(tmp_path):
    path = _csv(tmp_path, "good.csv", _good_rows())
    phase, angles = gait.read_gait_csv(path)
    assert len(phase) == 20 and set(angles) == {"ankle_left", "knee_left", "hip_left"}
    assert cli.main(["fit-gait", str(path), "-o", str(tmp_path / "g.json"), "--order", "4"]) == 0


def test_degrees_in_a_rad_column_is_refused_naming_the_column_row_and_cause(tmp_path, capsys):
    path = _csv(tmp_path, "deg_as_rad.csv", _good_rows(),
                header="percent_cycle,ankle_left_deg,knee_left_rad,hip_left_deg")
    msg = _refused(tmp_path, capsys, path, "knee_left_rad", "line 2", "55", "pi rad", "degrees")
    assert "likely" in msg


def test_an_absurd_value_is_refused(tmp_path, capsys):
    rows = _good_rows()
    rows[4][2] = 1e300
    _refused(tmp_path, capsys, _csv(tmp_path, "huge.csv", rows), "knee_left_deg", "line 6", "1e+300", "180 deg")


def test_a_series_that_is_not_periodic_is_refused_with_the_tolerance(tmp_path, capsys):
    rows = _good_rows()
    for r in rows:
        r[2] = 0.6 * r[0]  # the knee ramps 0 -> 60 deg over the cycle
    msg = _refused(tmp_path, capsys, _csv(tmp_path, "ramp.csv", rows), "knee_left_deg", "not periodic", "line 2",
                   "line 22", "60")
    assert f"{np.degrees(gait.files.PERIODIC_TOLERANCE):g} deg" in msg


def test_duplicate_phases_with_different_values_are_refused(tmp_path, capsys):
    rows = _good_rows()
    dup = list(rows[5])
    dup[3] += 4.0  # the hip at 25 % given twice, 4 deg apart
    rows.insert(6, dup)
    _refused(tmp_path, capsys, _csv(tmp_path, "dup.csv", rows), "hip_left_deg", "lines 7 and 8", "duplicate",
             "0 and 4 deg")
    # the same sample twice is harmless
    rows[6] = list(rows[5])
    assert len(gait.read_gait_csv(_csv(tmp_path, "same.csv", rows))[0]) == 21


def test_own_samples_given_as_normative_curves_say_which_layout(tmp_path, capsys):
    """A file in flexgait's own layout given with --normative: the error lists every missing
    column, the file's own, and that its layout is read without --normative."""
    path = _csv(tmp_path, "mine.csv", _good_rows())
    with pytest.raises(ValueError) as err:
        gait.read_normative_csv(path)
    text = str(err.value)
    assert "not in the normative curves' layout" in text and "'hip_flexion_mean_deg'" in text
    assert "'pelvic_tilt_anterior_mean_deg'" in text and "'ankle_left_deg'" in text and "without --normative" in text
    assert "'percent_cycle'" not in text.split("; it has")[0]  # the file has that one
    assert cli.main(["fit-gait", str(path), "--normative", "-o", str(tmp_path / "n.json")]) == 2
    assert "without --normative" in capsys.readouterr().err


def test_a_period_taken_from_the_default_is_said(tmp_path, capsys):
    """A percent file carries no period: fitted at the paper's 1.135 s with a warning naming the
    file and --period; with --period, or from a time_s file's last row, no warning."""
    path = _csv(tmp_path, "good.csv", _good_rows())
    assert cli.main(["fit-gait", str(path), "-o", str(tmp_path / "g.json"), "--order", "4"]) == 0
    err = capsys.readouterr().err
    assert f"warning: {path} gives no period" in err and "T = 1.135 s" in err and "--period" in err
    assert gait.load_gait(tmp_path / "g.json").period == 1.135
    assert cli.main(["fit-gait", str(path), "-o", str(tmp_path / "h.json"), "--order", "4", "--period", "1.0"]) == 0
    assert "warning" not in capsys.readouterr().err and gait.load_gait(tmp_path / "h.json").period == 1.0
    rows = [[float(t), float(5 * np.sin(2 * np.pi * t)), float(30 + 25 * np.cos(2 * np.pi * t)),
             float(20 * np.cos(2 * np.pi * t))] for t in np.linspace(0.0, 1.0, 21)]
    timed = _csv(tmp_path, "timed.csv", rows, header="time_s,ankle_left_deg,knee_left_deg,hip_left_deg")
    assert cli.main(["fit-gait", str(timed), "-o", str(tmp_path / "t.json"), "--order", "4"]) == 0
    assert "warning" not in capsys.readouterr().err and gait.load_gait(tmp_path / "t.json").period == 1.0


def test_a_contact_point_that_never_loads_is_warned():
    """WalkingMeasures.warnings: the default gait loads all four points; a cycle whose left toe
    never carries load is a walk on the heel alone, said with where to look."""
    from flexgait import make_model
    from flexgait.gait.measures import WalkingMeasures, measure_walking

    model = make_model()
    ref = gait.default_gait()
    m = measure_walking(model, ref, gait.constraint_orbit(model, ref))
    assert len(m.loaded_share) == 4 and min(m.loaded_share) > 0.1 and m.warnings() == []
    heel_walk = WalkingMeasures(1.0, 1.0, 0.0, 0.1, 0.01, 0.0, (1.1, 0.8, 1.1), 1.2, loaded_share=(0.6, 0.0, 0.6, 0.4))
    (w,) = heel_walk.warnings()
    assert w.startswith("the toe left never carries load over the cycle (a walk on the heel alone)")
    assert "ankle angles' sign and offset" in w


def test_time_s_files_get_the_same_rules(tmp_path):
    t = np.linspace(0.0, 1.2, 25)
    # not closed: 1.2 s is not one cycle of sin(2 pi t / 1 s)
    rows = [[float(ti), 0.0, float(30 * np.sin(2 * np.pi * ti)), 0.0] for ti in t]
    path = _csv(tmp_path, "timed.csv", rows, header="time_s,ankle_left_deg,knee_left_deg,hip_left_deg")
    with pytest.raises(ValueError, match="knee_left_deg.*not periodic"):
        gait.read_gait_csv(path)
    rows = [[0.0, 0.0, 10.0, 0.0], [0.5, 0.0, 20.0, 0.0], [0.5, 0.0, 25.0, 0.0], [1.0, 0.0, 10.0, 0.0]]
    with pytest.raises(ValueError, match="duplicate"):
        gait.read_gait_csv(_csv(tmp_path, "t_dup.csv", rows,
                                header="time_s,ankle_left_deg,knee_left_deg,hip_left_deg"))


def test_normative_curves_share_the_rules(tmp_path, capsys):
    header = ("percent_cycle,hip_flexion_mean_deg,knee_flexion_mean_deg,ankle_dorsiflexion_mean_deg,"
              "pelvic_tilt_anterior_mean_deg")
    c = np.cos(2 * np.pi * PHASE / 100)
    rows = [[float(p), float(30 * k), float(30 + 25 * k), 2.0, 10.0] for p, k in zip(PHASE, c)]
    gait.read_normative_csv(_csv(tmp_path, "n_ok.csv", rows, header))
    rows[3][2] = 400.0
    path = _csv(tmp_path, "n_bad.csv", rows, header)
    with pytest.raises(ValueError, match=r"line 5, column 'knee_flexion_mean_deg': 400 deg"):
        gait.read_normative_csv(path)
    assert cli.main(["fit-gait", str(path), "--normative", "-o", str(tmp_path / "n.json")]) == 2
    assert "knee_flexion_mean_deg" in capsys.readouterr().err


def test_a_fit_with_a_non_finite_rms_error_is_refused():
    phase = np.linspace(0.0, 1.0, 30, endpoint=False)
    angles = {j: 1e300 * np.sin(2 * np.pi * phase + k) for k, j in enumerate(gait.JOINTS[:3])}
    with pytest.raises(ValueError, match="RMS"):
        gait.fit_reference(phase, angles, 1.0, 4)


def test_a_gait_file_of_an_unknown_format_version_is_refused(tmp_path):
    doc = json.loads(gait.designed_gait().to_json())
    doc["flexgait_gait"] = 99
    path = tmp_path / "v99.json"
    path.write_text(json.dumps(doc))
    with pytest.raises(ValueError) as err:
        gait.load_gait(path)
    for w in (str(path), "99", "1"):
        assert w in str(err.value)
    doc["flexgait_gait"] = 1
    path.write_text(json.dumps(doc))
    assert gait.load_gait(path).period == pytest.approx(doc["period"])


@pytest.mark.parametrize("kw, match", [
    (dict(max_iter=0), "max_iter"),
    (dict(max_iter=-1), "max_iter"),
    (dict(double_support=0.0, double_support_weight=1.0), "double_support must be > 0"),
    (dict(clearance=(0.0, 0.6, 0.9)), "clearance height must be > 0"),
    (dict(clearance=(-0.01, 0.6, 0.9)), "clearance height must be > 0"),
    (dict(speed=0.0), "speed"),
    (dict(speed=(-1.0, 1.2)), "speed"),
])
def test_optimiser_settings_that_mean_nothing_are_refused(kw, match):
    with pytest.raises(ValueError, match=match):
        optimize.Options(**kw)


def test_max_iter_zero_is_only_the_starts_objective():
    # no step: the warm start's objective, with no orbit search (what the terms' tests evaluate)
    assert optimize.Options(max_iter=0, find_orbit=False).max_iter == 0


def test_fit_gait_refuses_max_iter_zero_before_reading_anything(tmp_path, capsys):
    out = tmp_path / "g.json"
    path = _csv(tmp_path, "good.csv", _good_rows())
    assert cli.main(["fit-gait", str(path), "--optimize", "--max-iter", "0", "-o", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--max-iter" in err[0], err
    assert not out.exists()


@pytest.fixture
def no_design(monkeypatch):
    def never(*a, **k):
        raise AssertionError("design work began before the inputs were checked")

    monkeypatch.setattr(design_gait, "design_reference", never)


@pytest.mark.parametrize("case", ["bad_normative", "normative_is_a_folder", "no_folder", "output_is_a_folder",
                                  "read_only"])
def test_design_gait_checks_every_input_before_any_work(tmp_path, capsys, no_design, case):
    args = ["-o", str(tmp_path / "g.json")]
    if case == "bad_normative":
        bad = tmp_path / "bad.csv"
        bad.write_text("a,b\n1,2\n")
        args += ["--set", f"compare.normative={str(bad)!r}"]
        words = ("compare.normative", str(bad), "percent_cycle")
    elif case == "normative_is_a_folder":
        args += ["--set", f"compare.normative={str(tmp_path)!r}"]
        words = ("compare.normative",)
    elif case == "no_folder":
        args = ["-o", str(tmp_path / "nosuchdir" / "x.json")]
        words = ("-o", "does not exist")
    elif case == "output_is_a_folder":
        args = ["-o", str(tmp_path)]
        words = ("-o", "is a folder")
    else:
        if os.geteuid() == 0:
            pytest.skip("root writes anywhere")
        ro = tmp_path / "ro"
        ro.mkdir()
        ro.chmod(0o500)
        args = ["-o", str(ro / "x.json")]
        words = ("-o", "cannot write")
    assert cli.main(["design-gait", *args]) == 2
    cap = capsys.readouterr()
    lines = cap.err.strip().splitlines()
    assert cap.out == "" and len(lines) == 1 and lines[0].startswith("flexgait design-gait: error: "), cap
    for w in words:
        assert w in lines[0], (w, lines[0])


def test_docs_state_the_rules():
    text = (pathlib.Path(__file__).resolve().parents[2] / "docs" / "gait.md").read_text()
    assert "not periodic" in text and "format version" in text
