"""Every Python block of the README runs as written (in one namespace, in order)."""

import pathlib
import re

import pytest

README = pathlib.Path(__file__).resolve().parents[2] / "README.md"


def test_readme_python_blocks_run():
    blocks = re.findall(r"```python\n(.*?)```", README.read_text(), flags=re.S)
    assert len(blocks) >= 2
    namespace = {}
    for block in blocks:
        exec(compile(block, str(README), "exec"), namespace)
    assert namespace["res"].status == "success"
    ns = namespace
    assert ns["fl"].stable and ns["smc"].base.P[3] == ns["protocol"].p_analogue() == 190.0
    # the values the README's comments state
    assert ns["it"].linear_monodromy(ns["model"], ns["cycle"], ns["smc"]).max_multiplier == pytest.approx(0.279, abs=1e-3)


def test_readme_command_line_tour_runs(tmp_path):
    """Each line of the README's tour, as written, in a fresh folder (``flexgait`` is the
    installed console script or, from the source tree, python -m flexgait.cli)."""
    import shlex
    import shutil
    import subprocess
    import sys

    block = re.search(r"<!-- tour -->\n```bash\n(.*?)```", README.read_text(), flags=re.S).group(1)
    lines = [ln.strip() for ln in block.splitlines() if ln.strip()]
    assert len(lines) >= 5
    exe = shutil.which("flexgait", path=str(pathlib.Path(sys.executable).parent))
    for line in lines:
        argv = shlex.split(line, comments=True)
        if argv[0] == "flexgait":
            argv = ([exe] if exe else [sys.executable, "-m", "flexgait"]) + argv[1:]
        elif argv[0] == "python3":
            argv[0] = sys.executable
        r = subprocess.run(argv, cwd=tmp_path, capture_output=True, text=True, timeout=300)
        assert r.returncode == 0, (line, r.stderr)
    assert (tmp_path / "tour" / "walk.gif").is_file()
    assert (tmp_path / "tour" / "redrawn" / "fig3_stability_map.png").is_file()
