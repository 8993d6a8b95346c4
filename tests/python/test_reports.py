"""The report commands: output, figures, and exit codes on bad input."""

import pathlib

from flexgait.cli.commands import floquet_report, reference_report


def test_reference_report(tmp_path, capsys):
    assert reference_report.main(["--no-euler", "--figures", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "eq. (2.8)" in out and "returns to x_r" in out
    assert len(list(pathlib.Path(tmp_path).glob("*.png"))) == 4


def test_floquet_report(tmp_path, capsys):
    assert floquet_report.main(["--grid", "2", "--steps", "500", "--figures", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "P = 1500: stable" in out and "root locus" in out and "stability map 2^3" in out
    assert (tmp_path / "stability_map.npz").exists() and len(list(tmp_path.glob("fig*.png"))) == 4


def test_reports_refuse_bad_input(tmp_path, capsys):
    assert reference_report.main(["--gait", str(tmp_path / "missing.json")]) == 2
    (tmp_path / "bad.json").write_text('{"period": 1.0, "joints": {}}')
    assert floquet_report.main(["--gait", str(tmp_path / "bad.json")]) == 2
    err = capsys.readouterr().err
    assert "gait file not found" in err and "missing joint 'ankle_left'" in err
