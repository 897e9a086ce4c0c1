#!/usr/bin/env bash
# Build saltus with the benchmarks (Release, -Werror) into ./build-bench and run both benchmark
# executables, 5 repetitions each, aggregates only (mean, median, stddev, cv), then the Simbody
# comparison when Simbody is installed.
# Results: build-bench/bench.json (both executables merged: context of the first run, all
# benchmarks), plus build-bench/bench_dynamics.json and build-bench/bench_jump.json as written by
# each; the console tables go to stdout. Extra arguments are passed to both executables, e.g.
#   scripts/bench.sh --benchmark_filter=N:4
# With --native first, the same for a build compiled for this machine's CPU (SALTUS_NATIVE=ON,
# -march=native) in ./build-bench-native:
#   scripts/bench.sh --native
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"

B=build-bench
NATIVE=OFF
if [[ "${1:-}" == "--native" ]]; then
  B=build-bench-native
  NATIVE=ON
  shift
fi

cmake -S . -B "$B" -DCMAKE_BUILD_TYPE=Release -DSALTUS_WERROR=ON -DSALTUS_NATIVE="$NATIVE" \
  -DSALTUS_BUILD_BENCHMARKS=ON -DSALTUS_BUILD_TESTS=OFF -DSALTUS_BUILD_EXAMPLES=OFF >/dev/null
cmake --build "$B" -j"$(nproc)" --target bench_dynamics bench_jump

common=(--benchmark_repetitions=5 --benchmark_report_aggregates_only=true
        --benchmark_out_format=json)

echo "== machine: $(nproc) CPUs, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//')"
echo "== build: $B (SALTUS_NATIVE=$NATIVE)"
"$B"/bench/bench_dynamics "${common[@]}" --benchmark_out="$B"/bench_dynamics.json "$@"
"$B"/bench/bench_jump "${common[@]}" --benchmark_out="$B"/bench_jump.json "$@"
python3 - "$B" <<'PY'
import json, sys
b = sys.argv[1]
a = json.load(open(f"{b}/bench_dynamics.json"))
j = json.load(open(f"{b}/bench_jump.json"))
a["benchmarks"] += j["benchmarks"]
json.dump(a, open(f"{b}/bench.json", "w"), indent=1)
PY
echo "== wrote $B/bench.json"
# The Simbody comparison (crosscheck/simbody_bench, built when Simbody is installed), on the
# 61 ms and 1 ms output grids, 5 runs each at four tolerances a decade (about 45 s and 75 s):
# $B/simbody_bench_0.061.txt and _0.001.txt.
# (grep reads the whole list: with -q it would stop at the match, and make, writing the rest into
# a closed pipe, would fail the pipeline under pipefail.)
if cmake --build "$B" --target help | grep simbody_bench >/dev/null; then
  cmake --build "$B" -j"$(nproc)" --target simbody_bench
  for grid in 0.061 0.001; do
    "$B"/crosscheck/simbody_bench 5 "$grid" 4 | tee "$B/simbody_bench_$grid.txt"
  done
fi
