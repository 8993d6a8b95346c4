"""Fuzz battery (Hypothesis): every public callable of the modules in fuzz_worker.MODULES
(flexgait, gait, protocol, floquet, intermittent, experiments) with one argument at a time
replaced by NaN, +-inf, a negative number, zero, a wrong shape, a wrong type or an empty value.
Each call must raise ValueError, TypeError or FileNotFoundError (RuntimeError where a simulation
legitimately fails) naming the argument, or return finite numbers (but for the values an entry
declares documented, Entry.nonfinite). The calls run in one subprocess per module
(tests/python/fuzz_worker.py): a crash there, the process dying by a signal, fails the test with
the call that was running.

FLEXGAIT_FUZZ_PROFILE=long runs ten times the examples per callable (a benchmark-style run).
"""

from __future__ import annotations

import json
import os
import pathlib
import signal
import subprocess
import sys

import pytest

sys.path.insert(0, str(pathlib.Path(__file__).parent))
import fuzz_worker  # noqa: E402

WORKER = pathlib.Path(fuzz_worker.__file__)


def test_every_public_callable_has_a_fuzz_entry():
    entries = fuzz_worker.all_entries()
    public = fuzz_worker.public_callables()
    missing = sorted(set(public) - set(entries))
    stale = sorted(set(entries) - set(public))
    assert not missing, f"public callables without a fuzz entry in fuzz_worker.py: {missing}"
    assert not stale, f"fuzz entries for names that are not public: {stale}"
    for name, e in entries.items():
        if isinstance(e, fuzz_worker.Exempt):
            assert e.reason, name
            continue
        # Every argument of a Python-level callable has a fuzz value (pybind11 signatures are
        # checked by the calls themselves: an unknown keyword is a TypeError).
        params = fuzz_worker.parameters_of(name)
        if params is not None:
            missing_args = sorted(params - set(e.args))
            assert not missing_args, f"{name}: arguments without a fuzz value: {missing_args}"


def _run_batch(batch, tmp_path, skip=()):
    report = tmp_path / f"fuzz-{batch}.json"
    env = dict(os.environ, FLEXGAIT_FUZZ_SKIP=",".join(skip))
    # in the test's folder: a fuzzed path such as "" or "x" makes a file in the working directory
    proc = subprocess.run([sys.executable, str(WORKER), str(batch), str(report)], env=env, capture_output=True, text=True,
                          cwd=tmp_path,
                          timeout=900)
    return proc, report


@pytest.mark.parametrize("batch", range(len(fuzz_worker.BATCHES)), ids=[b.rstrip(".") for b in fuzz_worker.BATCHES])
def test_fuzz(batch, tmp_path):
    crashed, failures = [], {}
    skip = []
    while True:
        proc, report = _run_batch(batch, tmp_path, skip)
        results = json.loads(report.read_text()) if report.exists() else {}
        failures.update({k: v for k, v in results.items() if v})
        if proc.returncode == 0:
            break
        log = pathlib.Path(str(report) + ".log").read_text().splitlines()
        last = json.loads(log[-1]) if log else {"entry": "<fixture>"}
        how = f"signal {signal.Signals(-proc.returncode).name}" if proc.returncode < 0 else f"exit code {proc.returncode}"
        crashed.append(f"{last} -> {how}\n{proc.stderr[-3000:]}")
        if last["entry"] in skip or last["entry"] == "<fixture>":
            break
        skip.append(last["entry"])  # go on with the other entries of the batch
    assert not crashed, "the worker died:\n" + "\n".join(crashed)
    assert not failures, "\n\n".join(f"{k}: {v}" for k, v in failures.items())
