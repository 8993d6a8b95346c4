#!/usr/bin/env bash
# The wheel on the oldest and the newest Python that pyproject.toml claims (requires-python >= 3.9): for each, the
# wheel built by scikit-build-core, installed with the test extra into a fresh virtual environment, and the Python
# tests run against it (as scripts/test.sh does for the default python3).
#
#   bash scripts/pythons.sh                 # 3.9 and 3.13
#   PYTHONS="3.9" bash scripts/pythons.sh   # any list of X.Y
#   bash scripts/pythons.sh --compile       # seconds: only byte-compile the package and the tests with each
#                                           # (syntax a Python does not have; scripts/test.sh runs this)
#
# An interpreter is pyenv's newest X.Y.* or pythonX.Y on PATH; one that is not there is skipped with a message.
# The C++ extension is built once per Python and then kept up to date: each Python has a build environment
# (build/pythons/X.Y/build-env: the build-system requires of pyproject.toml, cmake and ninja), kept between runs,
# and pyproject's build directory (build/cpXY-cpXY-<platform>), which CMake and ninja update incrementally (no build
# isolation, so the paths the build depends on stay the same). A full build takes about 8 minutes on two cores, a
# rebuild only what changed. Exits non-zero if the build or the tests fail on any Python that was there.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
JOBS=${JOBS:-2}
PYTHONS=${PYTHONS:-"3.9 3.13"}
PIP=(-m pip install -q --disable-pip-version-check)
COMPILE_ONLY=0
[ "${1:-}" = "--compile" ] && COMPILE_ONLY=1

# pyenv's newest X.Y.* (not X.Yt, a free-threaded build), else pythonX.Y on PATH
find_python() {
  local v=$1 root candidate
  root=$(pyenv root 2>/dev/null || echo "$HOME/.pyenv")
  candidate=$(ls -d "$root/versions/$v".* 2>/dev/null | grep -E "/$v\.[0-9]+$" | sort -V | tail -n 1 || true)
  if [ -n "$candidate" ] && [ -x "$candidate/bin/python$v" ]; then
    echo "$candidate/bin/python$v"
  elif command -v "python$v" >/dev/null 2>&1 && [ "$("python$v" -c 'import sys; print("%d.%d" % sys.version_info[:2])')" = "$v" ]; then
    command -v "python$v"
  else
    return 1
  fi
}

# [build-system] requires, written once in pyproject.toml
read -r -a BUILD_REQUIRES <<<"$(sed -n 's/^requires *= *\[\(.*\)\]/\1/p' pyproject.toml | tr -d '",')"

failed=()
for v in $PYTHONS; do
  if ! py=$(find_python "$v"); then
    echo "== Python $v: not found (neither pyenv's $v.* nor python$v on PATH); skipped"
    continue
  fi
  echo "== Python $v: $py ($("$py" -c 'import sys; print(sys.version.split()[0])'))"
  if [ "$COMPILE_ONLY" = 1 ]; then
    # compile() only (nothing written, nothing imported): a SyntaxError names the file and line
    "$py" - python/flexgait tests/python <<'PY' || failed+=("$v (syntax)")
import pathlib, sys
bad = 0
for root in sys.argv[1:]:
    for path in sorted(pathlib.Path(root).rglob("*.py")):
        try:
            compile(path.read_bytes(), str(path), "exec", dont_inherit=True)
        except SyntaxError as err:
            print(f"{err.filename}:{err.lineno}: {err.msg}")
            bad += 1
sys.exit(1 if bad else 0)
PY
    continue
  fi
  start=$SECONDS
  dir=build/pythons/$v
  [ -x "$dir/build-env/bin/python" ] || "$py" -m venv "$dir/build-env"
  "$dir/build-env/bin/python" "${PIP[@]}" "${BUILD_REQUIRES[@]}" "cmake>=3.20" ninja
  rm -rf "$dir/wheel"
  echo "-- wheel"
  if ! PATH="$ROOT/$dir/build-env/bin:$PATH" CMAKE_BUILD_PARALLEL_LEVEL="$JOBS" \
      "$dir/build-env/bin/python" -m pip wheel -q --disable-pip-version-check --no-deps --no-build-isolation \
      -w "$dir/wheel" .; then
    echo "== Python $v: the wheel did not build"
    failed+=("$v (build)")
    continue
  fi
  wheel=$(ls "$dir"/wheel/flexgait-*.whl)
  echo "-- $(basename "$wheel") after $((SECONDS - start)) s; a fresh virtual environment with the test extra"
  rm -rf "$dir/venv"
  "$py" -m venv "$dir/venv"
  "$dir/venv/bin/python" "${PIP[@]}" "$wheel[test]"
  (cd /tmp && "$ROOT/$dir/venv/bin/python" -c "import flexgait, sys; print('import flexgait', flexgait.__version__, 'on Python', sys.version.split()[0], 'from', flexgait.__file__)")
  echo "-- pytest"
  if ! "$dir/venv/bin/python" -m pytest -q -p no:cacheprovider -n "$JOBS" tests/python; then
    failed+=("$v (tests)")
  fi
  echo "== Python $v: $((SECONDS - start)) s (wheel, environment and tests)"
done

if [ ${#failed[@]} -gt 0 ]; then
  echo "pythons: failed on ${failed[*]}"
  exit 1
fi
