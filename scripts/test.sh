#!/usr/bin/env bash
# Every test: C++ (Release and ASan+UBSan), the installed CMake package with the example app,
# the wheel in a fresh virtual environment, and pytest.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
JOBS=${JOBS:-2}
# each stage's start in seconds since this script began: where CI's time goes (SECONDS is bash's clock)
stage() { echo "== [${SECONDS} s] $*"; }
bash scripts/setup.sh

stage "C++: Release build and Catch2 tests"
# benchmarks are built and run by scripts/bench.sh, not here: CI time goes to the tests
cmake -S . -B build/release -G Ninja -DCMAKE_BUILD_TYPE=Release -DFLEXGAIT_BUILD_BENCH=OFF -DCMAKE_INSTALL_PREFIX="$ROOT/build/install" >/dev/null
cmake --build build/release -j "$JOBS"
ctest --test-dir build/release --output-on-failure -j "$JOBS"

stage "C++: AddressSanitizer + UndefinedBehaviorSanitizer"
# -O1: the sanitizers need no more, and the AD-heavy tests compile three times faster; -g1 (line tables, enough for
# the sanitizers' stack traces) instead of full debug info: the AD templates compile another two to three times faster.
cmake -S . -B build/sanitize -G Ninja -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g1" -DFLEXGAIT_SANITIZE=ON -DFLEXGAIT_BUILD_BENCH=OFF >/dev/null
cmake --build build/sanitize -j "$JOBS"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build/sanitize --output-on-failure -j "$JOBS"

stage "C++ package: install, then build and run examples/standalone against it"
cmake --install build/release >/dev/null
cmake -S examples/standalone -B build/example -G Ninja -DCMAKE_PREFIX_PATH="$ROOT/build/install" >/dev/null
cmake --build build/example
./build/example/flexgait_example "$ROOT/build/install/share/flexgait/gaits/normative.json"

stage "Python: wheel into a fresh virtual environment, then pytest"
rm -rf build/venv
python3 -m venv build/venv
build/venv/bin/python -m pip install -q --disable-pip-version-check ".[test,docs]"
(cd /tmp && "$ROOT/build/venv/bin/python" -c "import flexgait, sys; print('import flexgait', flexgait.__version__, 'from', flexgait.__file__)")
stage "Python: the oldest and newest Python claimed (requires-python) can read every module (scripts/pythons.sh)"
# seconds; the wheel and the tests on them are scripts/pythons.sh without --compile (a build each: not in CI's time)
bash scripts/pythons.sh --compile
stage "Python: import layers (lint-imports: pyproject.toml [tool.importlinter], docs/architecture.md)"
# the source tree's package, not the installed copy: grimp reads the files and imports nothing
PYTHONPATH="$ROOT/python" build/venv/bin/lint-imports
# two workers: the machine has two cores and most tests are single-threaded; loadgroup keeps a module marked
# xdist_group on one worker (test_equations_of_motion.py: its last test reads what the others recorded)
stage "Python: pytest"
build/venv/bin/python -m pytest -q -p no:cacheprovider -n "$JOBS" --dist loadgroup --durations=15 tests/python
stage "done"
