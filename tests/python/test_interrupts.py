"""Ctrl-C: every long computation of the core stops within a fraction of a second (the command
exits 130 soon after SIGINT), an interrupted simulation keeps what it computed (Python:
SimulationInterrupted; ``flexgait simulate``: simulation.nc marked partial), and the core's
bounds on work are refused up front with the numbers."""

import os
import pickle
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

import flexgait as fg

from conftest import default_sigint

CMD = [sys.executable, "-m", "flexgait"]
# Seconds of the child's CPU time before the signal: the imports (~0.7 s) and the default gait's
# orbit and x_r (~1.3 s) are behind it, so the signal lands in the long computation. CPU time,
# not wall time: on a loaded machine the child may still be importing after 3 s of wall time.
SIGNAL_AFTER = 3.0
# From SIGINT to exit: the core's polls answer within 10 ms; the rest is Python tearing down.
EXIT_WITHIN = 2.0


def _cpu_seconds(pid: int) -> float:
    with open(f"/proc/{pid}/stat") as fh:
        fields = fh.read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")  # utime + stime


def _interrupt(args, folder, after: float = SIGNAL_AFTER):
    """Starts ``flexgait args``, sends SIGINT once it has used ``after`` s of CPU time and
    returns (return code, seconds from the signal to the exit, stderr)."""
    proc = subprocess.Popen(CMD + list(args) + ["--out", str(folder), "--quiet"], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, preexec_fn=default_sigint)
    t0 = time.monotonic()
    while proc.poll() is None and _cpu_seconds(proc.pid) < after and time.monotonic() - t0 < 120:
        time.sleep(0.05)
    assert proc.poll() is None, f"finished before the signal: {proc.communicate()}"
    proc.send_signal(signal.SIGINT)
    t0 = time.monotonic()
    try:
        _, err = proc.communicate(timeout=30)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.communicate()
        raise AssertionError(f"flexgait {args[0]} ignored SIGINT for 30 s")
    return proc.returncode, time.monotonic() - t0, err


# Each runs for 30 s or more without the signal (the variational grid of a million steps; the
# orbit sampled at 2^21 points and tabulated). simulate loads the result writer first (~1.5 s).
@pytest.mark.parametrize("args, after", [
    (("floquet", "--set", "floquet.steps=1000000"), SIGNAL_AFTER),
    (("stability-map", "--set", "floquet.steps=1000000", "--workers", "1"), SIGNAL_AFTER),
    (("simulate", "--set", "gait.hat_samples=1048576", "--set", "simulate.cycles=1"), SIGNAL_AFTER + 2.0),
], ids=["floquet-grid", "stability-map-grid", "hat-table"])
def test_sigint_stops_a_long_core_computation(tmp_path, args, after):
    code, latency, err = _interrupt(args, tmp_path, after)
    assert code == 130, err
    assert latency < EXIT_WITHIN, f"exit {latency:.2f} s after SIGINT"
    assert "Traceback" not in err


def test_interrupted_simulate_command_writes_the_partial_run(tmp_path):
    # 6 s: the result writer's imports (~1.5 s) come before the run too; 200 Euler cycles take ~1 min.
    code, latency, err = _interrupt(("simulate", "--set", 'integrator.method="euler"', "--set", "simulate.cycles=200"),
                                    tmp_path, after=6.0)
    assert code == 130, err
    assert latency < EXIT_WITHIN
    assert "interrupted" in err and "simulation.nc" in err
    ds = fg.load(tmp_path / "simulation.nc")
    assert ds.attrs["status"] == "interrupted" and int(ds.attrs["partial"]) == 1
    t_final = float(ds.attrs["t_final"])
    t = ds["time"].values
    assert 0.0 < t_final < 200 * 1.2 and len(t) > 1 and t[-1] <= t_final
    assert np.isfinite(ds["x"].values).all()


def _standing():
    m = fg.make_model()
    x0 = fg.standing_state(m)
    return m, x0, fg.PDControl(x0[:9], 1500.0, 10.0)


def test_simulation_interrupted_is_a_keyboard_interrupt_with_the_result():
    assert issubclass(fg.SimulationInterrupted, KeyboardInterrupt)
    assert fg.core.SimulationInterrupted is fg.SimulationInterrupted
    m, x0, law = _standing()
    r = fg.simulate(m, x0, (0.0, 0.01), law, "euler")
    stop = fg.SimulationInterrupted(r)
    assert stop.result is r and "interrupted at t = 0.01" in str(stop)
    back = pickle.loads(pickle.dumps(stop))  # as from a worker process
    assert isinstance(back, fg.SimulationInterrupted) and back.result.t_final == r.t_final


def test_simulate_refuses_what_it_cannot_do():
    m, x0, law = _standing()
    with pytest.raises(ValueError, match="t_eval must not be empty"):
        fg.simulate(m, x0, (0.0, 0.01), law, t_eval=[])
    with pytest.raises(ValueError, match="t_eval must not be empty"):
        fg.simulate(m, x0, (0.0, 0.01), law, t_eval=np.array([]))
    with pytest.raises(TypeError, match="law must be a torque law .*got NoneType"):
        fg.simulate(m, x0, (0.0, 0.01), None)
    with pytest.raises(TypeError, match="model must be a flexgait.Model .*got NoneType"):
        fg.simulate(None, x0, (0.0, 0.01), law)
    with pytest.raises(ValueError, match=r"euler: \(t_end - t_start\) / dt = 1e\+06 steps exceeds max_steps = 1000; "):
        fg.simulate(m, x0, (0.0, 10.0), law, "euler", max_steps=1000)
    with pytest.raises(ValueError, match="half the physical memory"):
        fg.simulate(m, x0, (0.0, 1e3), law, "euler", sample_dt=1e-12, dt=1.0)

