#!/usr/bin/env bash
# Runs the micro-benchmarks with repetitions and prints the median real time per call:
# f(x, t), one Euler step and the exact Jacobian standing under PD and walking under
# TrackingLaw, with their ratios and targets (bench_rhs); 100 cycles standing and walking
# (bench_simulate); the Floquet routes (bench_floquet); and, when bench_pinocchio was built, Pinocchio's ABA
# and the flexgait f(x, t) / ABA ratio measured in that one run.
#
# Usage: bench/run_benchmarks.sh [build-dir] [repetitions] [extra Google Benchmark flags...]
#   build-dir defaults to <repo>/build, repetitions to 10.
set -euo pipefail

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${1:-$repo/build}
reps=${2:-10}
shift $(($# < 2 ? $# : 2))

bench_rhs=$build/bench/bench_rhs
bench_pin=$build/bench/bench_pinocchio
if [[ ! -x $bench_rhs ]]; then
  echo "error: $bench_rhs not found; build with -DFLEXGAIT_BUILD_BENCH=ON first" >&2
  exit 1
fi

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# run NAME EXE [flags...]: JSON results in $tmp/NAME.json, console output in $tmp/NAME.log.
run() {
  local name=$1 exe=$2
  shift 2
  if ! "$exe" --benchmark_repetitions="$reps" --benchmark_out="$tmp/$name.json" \
      --benchmark_out_format=json "$@" >"$tmp/$name.log" 2>&1; then
    cat "$tmp/$name.log" >&2
    echo "error: $exe failed" >&2
    exit 1
  fi
}

# median_ns NAME BENCHMARK: the "median" aggregate (or the median of the runs when there is
# no aggregate, i.e. one repetition), in ns.
median_ns() {
  python3 - "$tmp/$1.json" "$2" <<'EOF'
import json, statistics, sys
scale = {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}
runs = [b for b in json.load(open(sys.argv[1]))["benchmarks"] if b["run_name"] == sys.argv[2]]
med = [b for b in runs if b.get("run_type") == "aggregate" and b.get("aggregate_name") == "median"]
if med:
    print("%.1f" % (med[0]["real_time"] * scale[med[0]["time_unit"]]))
else:
    t = [b["real_time"] * scale[b["time_unit"]] for b in runs if b.get("run_type") != "aggregate"]
    print("%.1f" % statistics.median(t) if t else "n/a")
EOF
}

run rhs "$bench_rhs" --benchmark_filter='^BM_(rhs_pd_contact|euler_step|rhs_jacobian|rhs_tracking_walk|rhs_tracking_walk_direct|euler_step_tracking_walk|euler_step_tracking_walk_direct|tracking_time_part_table|tracking_time_part_direct|rhs_jacobian_tracking_walk)$' "$@"
printf 'repetitions: %s (median real time per call; ratios within this one run)\n' "$reps"
row() { printf '  %-52s %10s ns\n' "$1" "$(median_ns rhs "$2")"; }
row "f(x, t), standing, PD + contact" BM_rhs_pd_contact
row "one Euler step, standing, PD" BM_euler_step
row "exact Jacobian, standing, PD" BM_rhs_jacobian
row "f(x, t), walking, TrackingLaw (table)" BM_rhs_tracking_walk
row "f(x, t), walking, TrackingLaw (direct)" BM_rhs_tracking_walk_direct
row "one Euler step, walking, TrackingLaw (table)" BM_euler_step_tracking_walk
row "one Euler step, walking, TrackingLaw (direct)" BM_euler_step_tracking_walk_direct
row "time-only part: table" BM_tracking_time_part_table
row "time-only part: direct (reference + inverse dyn.)" BM_tracking_time_part_direct
row "exact Jacobian, walking, TrackingLaw (table)" BM_rhs_jacobian_tracking_walk
# ratio LABEL NUMERATOR DENOMINATOR [TARGET]
ratio() {
  python3 -c '
import sys
label, a, b, target = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), sys.argv[4]
r = a / b
line = "  %-52s %10.2f" % (label, r)
if target:
    line += "   (target <= %s: %s)" % (target, "met" if r <= float(target) else "NOT met")
print(line)
' "$1" "$(median_ns rhs "$2")" "$(median_ns rhs "$3")" "${4:-}"
}
ratio "Euler step walking (table) / standing PD" BM_euler_step_tracking_walk BM_euler_step 1.3
ratio "Euler step walking (direct) / standing PD" BM_euler_step_tracking_walk_direct BM_euler_step
ratio "time-only part, direct / table" BM_tracking_time_part_direct BM_tracking_time_part_table
ratio "exact Jacobian / f(x, t), walking (table)" BM_rhs_jacobian_tracking_walk BM_rhs_tracking_walk
ratio "exact Jacobian / f(x, t), standing PD" BM_rhs_jacobian BM_rhs_pd_contact

if [[ -x $build/bench/bench_simulate ]]; then
  echo
  "$build/bench/bench_simulate" 3
  echo
fi
if [[ -x $build/bench/bench_floquet ]]; then
  "$build/bench/bench_floquet"
  echo "--- the same on flexgait's designed walking gait"
  "$build/bench/bench_floquet" "$repo/python/flexgait/gaits/designed.json"
  echo
fi

if [[ -x $bench_pin ]]; then
  run pin "$bench_pin" "$@"
  printf '  %-40s %10s ns\n' "Pinocchio ABA (bench_pinocchio)" "$(median_ns pin BM_pinocchio_aba)"
  printf '  %-40s %10s ns\n' "f(x, t), same run (bench_pinocchio)" "$(median_ns pin BM_flexgait_rhs_pd_contact)"
  grep '^cross-check' "$tmp/pin.log" | sed 's/^/  /'
  grep '^ratio flexgait_rhs / pinocchio_aba' "$tmp/pin.log"
else
  echo "  bench_pinocchio not built (Pinocchio not found at configure time); no ratio"
fi
