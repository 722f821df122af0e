#!/usr/bin/env bash
# Builds (Release) and runs sleigh's offline benchmarks; JSON results land in
# build-bench/results/. Run on an otherwise idle machine: the figures are ratios against a
# baseline measured side by side, but both share the CPU with whatever else runs.
# DDS benchmarks (the fleet benchmark) are run by tests/bench/run_fleet.sh.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
cd "$root"
build=build-bench
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DSLEIGH_BUILD_TESTS=ON >/dev/null
cmake --build "$build" -j "$(nproc)" --target bench_integration bench_harmonic_balance
mkdir -p "$build/results"
for b in bench_integration bench_harmonic_balance; do
  echo "== $b"
  "$build/bench/$b" | tee "$build/results/$b.json"
done
