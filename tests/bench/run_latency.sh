#!/usr/bin/env bash
# Runs the command latency benchmark (torque write to the first state carrying it,
# beside ddsperf ping) on the loopback-only DDS config; writes build/bench/latency.json.
# Usage: tests/bench/run_latency.sh [--commands 2000] [--background N]
# About a minute. Run it on a quiet machine; the JSON records the load average it saw.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
export CYCLONEDDS_URI="file://$root/server/config/cyclonedds-loopback.xml"
build="${SLEIGH_BUILD_DIR:-$root/build}"
cmake --build "$build" --target sleigh-latency-bench sleighd -j 2
mkdir -p "$build/bench"
"$build/bench/sleigh-latency-bench" --domain "${SLEIGH_BENCH_DOMAIN:-220}" "$@" > "$build/bench/latency.json"
echo "wrote $build/bench/latency.json"
