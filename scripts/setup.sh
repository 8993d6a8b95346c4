#!/usr/bin/env bash
# Installs what flexgait needs on a fresh Debian machine: system libraries with apt-get,
# build and test tools from PyPI. Safe to run again; skips apt when everything is there.
set -euo pipefail
cd "$(dirname "$0")/.."

APT_PACKAGES=(g++ libeigen3-dev libsundials-dev catch2 libbenchmark-dev nlohmann-json3-dev)
# Debian's own interpreter needs python3-venv for the test's fresh virtual environment.
[ "$(command -v python3)" = /usr/bin/python3 ] && APT_PACKAGES+=(python3-venv)
missing=()
for pkg in "${APT_PACKAGES[@]}"; do
  dpkg -s "$pkg" >/dev/null 2>&1 || missing+=("$pkg")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: apt-get install ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

python3 -m pip install -q --disable-pip-version-check -r requirements-dev.txt -r requirements-docs.txt
