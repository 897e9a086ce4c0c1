#!/usr/bin/env bash
# Build saltus with the benchmarks (Release, -Werror) into ./build-bench and run both benchmark
# executables, 5 repetitions each, aggregates only (mean, median, stddev, cv).
# Results: build-bench/bench.json (both executables merged: context of the first run, all
# benchmarks), plus build-bench/bench_dynamics.json and build-bench/bench_jump.json as written by
# each; the console tables go to stdout. Extra arguments are passed to both executables, e.g.
#   scripts/bench.sh --benchmark_filter=N:4
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"

cmake -S . -B build-bench -DCMAKE_BUILD_TYPE=Release -DSALTUS_WERROR=ON \
  -DSALTUS_BUILD_BENCHMARKS=ON -DSALTUS_BUILD_TESTS=OFF -DSALTUS_BUILD_EXAMPLES=OFF >/dev/null
cmake --build build-bench -j"$(nproc)" --target bench_dynamics bench_jump

common=(--benchmark_repetitions=5 --benchmark_report_aggregates_only=true
        --benchmark_out_format=json)

echo "== machine: $(nproc) CPUs, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//')"
build-bench/bench/bench_dynamics "${common[@]}" --benchmark_out=build-bench/bench_dynamics.json "$@"
build-bench/bench/bench_jump "${common[@]}" --benchmark_out=build-bench/bench_jump.json "$@"
python3 - <<'PY'
import json
a = json.load(open("build-bench/bench_dynamics.json"))
b = json.load(open("build-bench/bench_jump.json"))
a["benchmarks"] += b["benchmarks"]
json.dump(a, open("build-bench/bench.json", "w"), indent=1)
PY
echo "== wrote build-bench/bench.json"
