"""Results after a fault (issue 31): a swapped input file, a killed driver, a damaged result or
cell file, two runs into one folder, a result redrawn from elsewhere. Each test failed before
the fix it names."""

from __future__ import annotations

import json
import shutil
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

import flexgait as fg
from flexgait import floquet, gait, results
from flexgait.results import sweeps
from flexgait.results.locks import FolderInUse, FolderLock

from conftest import default_sigint

CMD = [sys.executable, "-m", "flexgait"]


def flexgait(*args, cwd=None, timeout=300):
    return subprocess.run(CMD + [str(a) for a in args], capture_output=True, text=True, cwd=cwd, timeout=timeout)


def _map_command(folder, points, gait_name="default", workers=2):
    return CMD + ["stability-map", "--set", f"stability_map.points={points}", "--set", "floquet.steps=400", "--set",
                  f"gait.name={json.dumps(str(gait_name))}", "--out", str(folder), "--quiet", "--workers", str(workers)]


def _wait_for_cells(proc, cells, n):
    t0 = time.time()
    while time.time() - t0 < 120:
        if cells.is_dir() and len(list(cells.glob("*.cell"))) >= n:
            return
        if proc.poll() is not None:
            break
        time.sleep(0.02)
    proc.kill()
    raise AssertionError(f"no {n} cells stored: {proc.communicate()}")


def _library_map(points, gait_file):
    model = fg.make_model()
    ref = gait.load_gait(gait_file)
    cyc = gait.reference_cycle(model, ref, gait.constraint_orbit(model, ref))
    a = np.linspace(0.0, 1500.0, points)
    return floquet.stability_map(model, cyc, a, a, a, steps=400).max_multiplier


# --- item 1: content, not names ----------------------------------------------------------------------

def test_a_resume_after_swapping_the_gait_files_contents_recomputes(tmp_path):
    g = tmp_path / "g.json"
    shutil.copy(gait.NORMATIVE_GAIT, g)
    points = 10
    proc = subprocess.Popen(_map_command(tmp_path / "out", points, g), stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, preexec_fn=default_sigint)
    _wait_for_cells(proc, tmp_path / "out" / "stability_map.cells", 2)
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    assert "Traceback" not in err, err  # item 12: no InvalidStateError after the message
    shutil.copy(gait.DESIGNED_GAIT, g)  # the same name, another gait
    r = subprocess.run(_map_command(tmp_path / "out", points, g), capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    assert "computed for other inputs" in r.stderr and "the contents of gait.name" in r.stderr, r.stderr
    ds = fg.load(tmp_path / "out" / "stability_map.nc")
    np.testing.assert_array_equal(ds["max_multiplier"].values, _library_map(points, gait.DESIGNED_GAIT))
    assert json.loads(ds.attrs["inputs"])["gait.name"]["sha256"] == results.file_sha256(gait.DESIGNED_GAIT)


def test_a_cell_store_of_other_inputs_is_discarded_not_mixed(tmp_path):
    said = []
    store = sweeps.CellStore(tmp_path / "c", {"a": 1, "inputs": {"gait.name": {"path": "/g", "sha256": "1"}}})
    store.write("x", {"v": np.array([1.0])})
    store.lock.release()
    again = sweeps.CellStore(tmp_path / "c", {"a": 1, "inputs": {"gait.name": {"path": "/g", "sha256": "2"}}},
                             log=said.append)
    assert again.done() == set() and "the contents of gait.name = /g" in said[0]


def test_a_changed_gait_file_gives_a_fresh_study_context(tmp_path):
    g = tmp_path / "g.json"
    shutil.copy(gait.NORMATIVE_GAIT, g)
    spec = {"parameters": "", "gait": str(g), "speed": 0.0, "hat_samples": 256, "phi0": 0.0, "steps": 400}
    first = sweeps.context(spec)
    shutil.copy(gait.DESIGNED_GAIT, g)
    second = sweeps.context(spec)
    assert second is not first and second.cycle.period == pytest.approx(gait.designed_gait().period)


# --- item 2: no orphans ------------------------------------------------------------------------------

def _descendants(pid):
    out, todo = [], [pid]
    while todo:
        p = todo.pop()
        try:
            with open(f"/proc/{p}/task/{p}/children") as fh:
                kids = [int(k) for k in fh.read().split()]
        except OSError:
            kids = []
        out += kids
        todo += kids
    return out


def _alive(pid):
    try:
        with open(f"/proc/{pid}/stat") as fh:
            return fh.read().rsplit(")", 1)[1].split()[0] != "Z"  # a zombie has ended
    except OSError:
        return False


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")
@pytest.mark.parametrize("sig", [signal.SIGKILL, signal.SIGTERM])
def test_killing_the_sweeps_driver_leaves_no_process(tmp_path, sig):
    proc = subprocess.Popen(_map_command(tmp_path / "out", 14), stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, preexec_fn=default_sigint)
    _wait_for_cells(proc, tmp_path / "out" / "stability_map.cells", 1)
    kids = _descendants(proc.pid)
    assert len(kids) >= 2, kids  # two workers (and the resource tracker)
    proc.send_signal(sig)
    proc.communicate(timeout=30)
    t0 = time.time()
    while time.time() - t0 < 5.0 and any(_alive(k) for k in kids):
        time.sleep(0.05)
    assert not [k for k in kids if _alive(k)], f"still running {time.time() - t0:.1f} s after the driver's {sig!r}"


# --- items 3 and 4: checked files --------------------------------------------------------------------

def _small_result(tmp_path):
    import xarray as xr

    ds = xr.Dataset({"x": (("time", "state"), np.arange(60.0).reshape(20, 3))},
                    coords={"time": ("time", np.linspace(0, 1, 20), {"units": "s"})},
                    attrs={"kind": "simulation", "status": "success"})
    return results.save(ds, tmp_path / "r.nc", **results.provenance("a = 1", 1.0, "test"))


def test_a_flipped_bit_anywhere_in_a_result_file_is_reported_on_load(tmp_path):
    path = _small_result(tmp_path)
    data = open(path, "rb").read()
    results.load(path)  # whole: loads
    accepted = []
    for pos in range(0, len(data), 3):
        bad = bytearray(data)
        bad[pos] ^= 1 << (pos % 8)
        (tmp_path / "f.nc").write_bytes(bytes(bad))
        try:
            results.load(tmp_path / "f.nc")
            accepted.append(pos)
        except ValueError as err:
            assert "f.nc" in str(err)
    assert not accepted, f"flips read without complaint at bytes {accepted[:10]}"
    (tmp_path / "t.nc").write_bytes(data[:len(data) // 2])
    with pytest.raises(results.DamagedFile, match="t.nc"):
        results.load(tmp_path / "t.nc")


def test_a_result_without_a_checksum_is_refused_unless_asked(tmp_path):
    import xarray as xr

    ds = xr.Dataset({"x": ("t", np.arange(3.0))}, attrs={"kind": "simulation"})
    ds.to_netcdf(tmp_path / "plain.nc", engine="h5netcdf")
    with pytest.raises(results.DamagedFile, match="no checksum"):
        results.load(tmp_path / "plain.nc")
    assert results.load(tmp_path / "plain.nc", verify=False)["x"].values.tolist() == [0.0, 1.0, 2.0]
    with pytest.raises(ValueError, match="is a folder"):
        results.load(tmp_path)


def test_report_and_animate_refuse_a_damaged_simulation(tmp_path):
    r = flexgait("simulate", "--set", "simulate.cycles=1", "--set", "output.figures=false", "--out", tmp_path / "s",
                 "--quiet")
    assert r.returncode == 0, r.stderr
    path = tmp_path / "s" / "simulation.nc"
    data = bytearray(path.read_bytes())
    data[len(data) // 2: len(data) // 2 + 4096] = bytes(b ^ 0xFF for b in data[len(data) // 2: len(data) // 2 + 4096])
    path.write_bytes(bytes(data))
    for args in (("report", path, "--out", tmp_path / "fig"), ("animate", path, "-o", tmp_path / "a.gif")):
        r = flexgait(*args)
        assert r.returncode == 2 and "damaged" in r.stderr and "simulation.nc" in r.stderr, r.stderr
        assert r.stderr.count("\n") == 1, r.stderr


def _cells(store, n=4):
    return sweeps.run_cells(lambda i: {"v": np.array([float(i)])}, [(f"c{i}", (i,)) for i in range(n)], store,
                            sweeps.Executor(1), progress=False)


@pytest.mark.parametrize("damage", ["truncate", "flip", "foreign"])
def test_a_damaged_cell_is_reported_set_aside_and_computed_again(tmp_path, damage):
    said = []
    store = sweeps.CellStore(tmp_path / "c", {"t": 1}, log=said.append)
    _cells(store)
    cell = tmp_path / "c" / "c2.cell"
    data = cell.read_bytes()
    if damage == "truncate":
        cell.write_bytes(data[: len(data) // 2])
    elif damage == "flip":
        bad = bytearray(data)
        bad[len(data) // 3] ^= 0x04
        cell.write_bytes(bytes(bad))
    else:
        other = sweeps.CellStore(tmp_path / "o", {"t": 2})
        other.write("c2", {"v": np.array([99.0])})
        shutil.copy(tmp_path / "o" / "c2.cell", cell)
    out = _cells(store)
    assert [float(out[f"c{i}"]["v"][0]) for i in range(4)] == [0.0, 1.0, 2.0, 3.0]
    assert (tmp_path / "c" / "c2.cell.damaged").is_file()
    assert len(said) == 1 and "c2.cell" in said[0] and "computed again" in said[0], said


# --- item 7: results redrawn anywhere ----------------------------------------------------------------

def test_a_result_made_with_a_relative_body_file_redraws_from_another_folder(tmp_path):
    run_dir, other = tmp_path / "run", tmp_path / "elsewhere"
    run_dir.mkdir()
    other.mkdir()
    (run_dir / "body_rel.json").write_text(json.dumps({"mass_hat": 45.0}))
    r = flexgait("simulate", "--set", "body.parameters=\"body_rel.json\"", "--set", "simulate.cycles=1", "--set",
                 "output.figures=false", "--out", "o", "--quiet", cwd=run_dir)
    assert r.returncode == 0, r.stderr
    path = run_dir / "o" / "simulation.nc"
    from flexgait.report.figures import model_of

    assert model_of(fg.load(path)).parameters.to_dict()["mass_hat"] == 45.0
    r = flexgait("report", path, "--out", "figs", cwd=other)
    assert r.returncode == 0 and (other / "figs").is_dir(), r.stderr
    r = flexgait("animate", path, "-o", "walk.gif", "--fps", "5", cwd=other)
    assert r.returncode == 0 and (other / "walk.gif").is_file(), r.stderr


def test_report_of_a_malformed_result_names_the_file(tmp_path):
    import xarray as xr

    results.save(xr.Dataset({"y": ("a", np.arange(3.0))}, attrs={"kind": "stability_map"}), tmp_path / "odd.nc")
    r = flexgait("report", tmp_path / "odd.nc", "--out", tmp_path / "f")
    assert r.returncode == 2 and "odd.nc" in r.stderr and "cannot draw" in r.stderr, r.stderr


# --- item 10: one run per output folder --------------------------------------------------------------

def test_a_second_run_into_a_folder_in_use_is_refused_naming_the_first(tmp_path):
    folder = tmp_path / "out"
    holder = subprocess.Popen([sys.executable, "-c", "import sys, time; sys.path[:0] = sys.argv[2:]; "
                               "from flexgait.results.locks import FolderLock; FolderLock(sys.argv[1], 'the holder'); "
                               "print('held', flush=True); time.sleep(60)", str(folder), *sys.path],
                              stdout=subprocess.PIPE, text=True)
    assert holder.stdout.readline().strip() == "held"
    try:
        r = flexgait("simulate", "--set", "simulate.cycles=1", "--out", folder, "--quiet")
        assert r.returncode == 2 and "in use" in r.stderr and f"pid {holder.pid}" in r.stderr, r.stderr
        with pytest.raises(FolderInUse, match=f"pid {holder.pid}, the holder"):
            FolderLock(folder)
    finally:
        holder.kill()
        holder.wait()
    FolderLock(folder).release()  # a killed holder leaves no lock behind


def test_a_store_in_use_is_neither_opened_nor_discarded_by_another_run(tmp_path):
    mine = sweeps.CellStore(tmp_path / "c", {"a": 1})
    mine.write("x", {"v": np.array([1.0])})
    mine.lock.release()  # a store holds its folder until released or removed (or this process ends)
    holder = subprocess.Popen([sys.executable, "-c", "import sys, time; sys.path[:0] = sys.argv[2:]; "
                               "from flexgait.results import sweeps; s = sweeps.CellStore(sys.argv[1], {'a': 1}); "
                               "print('held', flush=True); time.sleep(60)", str(tmp_path / "c"), *sys.path],
                              stdout=subprocess.PIPE, text=True)
    assert holder.stdout.readline().strip() == "held"
    try:
        with pytest.raises(FolderInUse, match=f"pid {holder.pid}"):
            sweeps.CellStore(tmp_path / "c", {"a": 2})  # another study's key: it would discard the cells
        assert (tmp_path / "c" / "x.cell").is_file()
    finally:
        holder.kill()
        holder.wait()
