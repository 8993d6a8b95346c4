#!/usr/bin/env bash
# The main job: set up, install the package, then reproduce the paper on the default model and
# gait with `flexgait reproduce --quick` (coarse grids, CVODE; within 3 minutes on 2 cores):
# figures 2-6 and 8-11, the result files (NetCDF) they are drawn from, and the report of
# the paper's claims 1-7 (docs/claims.md) (reproduction/report.md and report.html). Extra arguments go to the
# command, e.g. `bash scripts/main.sh --full` for the paper's grid sizes.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
python3 -m pip install -q --disable-pip-version-check --no-build-isolation .
args=("$@")
[ ${#args[@]} -eq 0 ] && args=(--quick)
flexgait_cmd=(python3 -m flexgait)
command -v flexgait >/dev/null 2>&1 && flexgait_cmd=(flexgait)
# FLEXGAIT_GIT_COMMIT: the installed package cannot see the checkout it was built from
FLEXGAIT_GIT_COMMIT=$(git rev-parse HEAD 2>/dev/null || echo unknown) "${flexgait_cmd[@]}" reproduce "${args[@]}" --out reproduction/
