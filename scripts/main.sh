#!/usr/bin/env bash
# The main job: set up, install the Python package, run the demo (for now: the default model
# standing still; later issues turn this into the paper's reproduction).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
python3 -m pip install -q --disable-pip-version-check --no-build-isolation .
cd /tmp && python3 -m flexgait.demo "$@"
