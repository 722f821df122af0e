#!/usr/bin/env bash
# Runs the memory benchmark (sleighd RSS per instance, and its growth over a
# run at a fleet size) on the loopback-only DDS config; writes build/bench/memory.json.
# Usage: tests/bench/run_memory.sh [--instances 900] [--duration 600] [--sample 10]
# Default run 60 s; --duration 600 for the 10-minute figure. Run it on a quiet machine; the
# JSON records the load average it saw.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
export CYCLONEDDS_URI="file://$root/server/config/cyclonedds-loopback.xml"
build="${SLEIGH_BUILD_DIR:-$root/build}"
cmake --build "$build" --target sleigh-memory-bench sleighd -j 2
mkdir -p "$build/bench"
"$build/bench/sleigh-memory-bench" --domain "${SLEIGH_BENCH_DOMAIN:-224}" "$@" > "$build/bench/memory.json"
echo "wrote $build/bench/memory.json"
