#!/usr/bin/env bash
# Benchmarks (never timed tests): set up, add the Pinocchio peer (PyPI `pin`), build Release,
# and print medians and ratios measured in one run. Arguments go to bench/run_benchmarks.sh
# after the build directory (repetitions, extra Google Benchmark flags).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
python3 -m pip install -q --disable-pip-version-check pin || echo "bench: Pinocchio (pin) not installable; running without the peer"
cmake -S . -B build/bench -G Ninja -DCMAKE_BUILD_TYPE=Release -DFLEXGAIT_BUILD_TESTS=OFF >/dev/null
cmake --build build/bench -j "${JOBS:-2}"
bash bench/run_benchmarks.sh build/bench "$@"

# The Python-level benchmarks run on the installed package.
python3 -m pip install -q --disable-pip-version-check --no-build-isolation .
(cd /tmp && python3 "$OLDPWD/bench/bench_intermittent.py" && python3 "$OLDPWD/bench/bench_cli.py" && python3 "$OLDPWD/bench/bench_continuation.py")
