#!/usr/bin/env bash
# The main job: set up, install the Python package, show the default model standing still, the
# default walking gait's design measures, then run the desired-gait machinery (constraint-model
# orbit, x_r, U_ff, checks) and the Floquet analysis (multipliers, root locus, stability map) on
# it, and the intermittent controllers (SMC, LCC; figures 8-11 on coarse grids), figures in
# figures/. Later work turns this into the paper's one-command reproduction.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
python3 -m pip install -q --disable-pip-version-check --no-build-isolation .
out=$PWD/figures
normative=()
if [ -f "$PWD/../shared/data/normative-sagittal-gait.csv" ]; then
  normative=(--normative "$PWD/../shared/data/normative-sagittal-gait.csv")
fi
cd /tmp && python3 -m flexgait.demo "$@"
echo
python3 -m flexgait.design "${normative[@]}" --floquet 3000 1500 700 300
echo
python3 -m flexgait.reference_report "${normative[@]}" --figures "$out/reference"
echo
python3 -m flexgait.floquet_report --figures "$out/floquet"
echo
python3 -m flexgait.intermittent_report --quick --figures "$out/intermittent"
