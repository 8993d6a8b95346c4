"""What the old report commands printed, through the study commands: ``flexgait
check-reference`` (the reference machinery's checks and figures) and the Floquet commands'
summaries; their inputs checked before any work, one-line errors, exit 2."""

import pathlib

import pytest

from flexgait import cli


def flexgait(capsys, *args):
    """cli.main in this process: (exit code, stdout, stderr); argparse's own errors exit too."""
    try:
        code = cli.main([str(a) for a in args])
    except SystemExit as e:
        code = e.code
    cap = capsys.readouterr()
    return code, cap.out, cap.err


def test_check_reference(tmp_path, capsys):
    code, out, err = flexgait(capsys, "check-reference", "--set", 'check_reference.methods=["cvode"]', "--out", tmp_path)
    assert code == 0, err
    assert "eq. (2.8)" in out and "returns to x_r" in out and "euler" not in out
    assert len(list(pathlib.Path(tmp_path, "figures").glob("*.png"))) == 4


def test_floquet_report_lines_are_in_the_floquet_commands(tmp_path, capsys):
    code, out, err = flexgait(capsys, "floquet", "--out", tmp_path)
    assert code == 0, err
    assert "P = [1500.0, 1500.0, 1500.0], D = 10: stable" in out and "left-right symmetry: none" in out
    code, out, err = flexgait(capsys, "floquet", "--set", "gait.name=knee-bend", "--out", tmp_path)
    assert code == 0 and "left-right symmetry: x_r(t + 0 T) = S x_r(t)" in out, err
    code, out, err = flexgait(capsys, "stability-map", "--set", "stability_map.points=2", "--set", "floquet.steps=500",
                              "--workers", "1", "--quiet", "--out", tmp_path)
    assert code == 0, err
    assert "% stable; most stable at" in out and "stable share of (Pa, Pk) at each Ph: 0: " in out
    assert "stable share of (Pa, Ph) at each Pk: 0: " in out
    assert (tmp_path / "stability_map.nc").exists() and (tmp_path / "figures" / "fig3_stability_map.png").exists()
    code, out, err = flexgait(capsys, "root-locus", "--set", "root_locus.points=11", "--set", "floquet.steps=500",
                              "--out", tmp_path)
    assert code == 0 and (tmp_path / "root_locus.nc").exists(), err


def test_reports_refuse_bad_input(tmp_path, capsys):
    code, out, err = flexgait(capsys, "check-reference", "--set", f"gait.name={tmp_path / 'missing.json'}",
                              "--out", tmp_path)
    assert code == 2 and "gait file not found" in err
    (tmp_path / "bad.json").write_text('{"period": 1.0, "joints": {}}')
    code, out, err = flexgait(capsys, "floquet", "--set", f"gait.name={tmp_path / 'bad.json'}", "--out", tmp_path)
    assert code == 2 and "missing joint 'ankle_left'" in err


@pytest.mark.parametrize("argv, want", [
    (["check-reference", "--set", "gait.speed=nan"], "gait.speed must be finite"),
    (["check-reference", "--set", "gait.hat_samples=0"], "gait.hat_samples must be between 16"),
    (["check-reference", "--set", "compare.normative=/nonexistent.csv"], "compare.normative: file not found"),
    (["check-reference", "--out", "/proc/flexgait/figures"], "output.folder: cannot create"),
    (["check-reference", "--set", "compare.gaits=['/nonexistent.json']"], "compare.gaits: '/nonexistent.json'"),
    (["check-reference", "--set", "compare.gaits=['a', 'b', 'c', 'd', 'e']"], "compare.gaits must be a list of at most 4"),
    (["check-reference", "--set", "check_reference.methods=['heun']"], "check_reference.methods must be one of"),
    (["stability-map", "--set", "floquet.steps=1"], "floquet.steps must be between 100"),
    (["stability-map", "--set", "floquet.steps=1001"], "floquet.steps is refused by the core: steps must be even"),
    (["stability-map", "--set", "stability_map.points=0"], "stability_map.points must be between 1 and 200"),
    (["floquet", "--set", "gait.speed=inf"], "gait.speed must be finite"),
    (["floquet", "--out", "/proc/flexgait/figures"], "output.folder: cannot create"),
    (["stability-map", "--workers", "x"], "argument --workers: invalid int value"),
])
def test_report_commands_check_inputs_first(argv, want, capsys):
    code, out, err = flexgait(capsys, *argv)
    assert code == 2
    assert err.startswith(f"flexgait {argv[0]}: error: ") and want in err and err.count("\n") == 1, err
    assert "reference:" not in out and "stability map" not in out  # nothing was computed


def test_compare_draws_the_gaits_side_by_side(tmp_path, capsys):
    code, out, err = flexgait(capsys, "check-reference", "--set", "check_reference.P=1500",
                              "--set", 'check_reference.methods=["cvode"]', "--set", 'compare.gaits=["designed"]',
                              "--out", tmp_path)
    assert code == 0, err
    assert (tmp_path / "figures" / "compare.png").stat().st_size > 1000 and "P = 700" not in out
