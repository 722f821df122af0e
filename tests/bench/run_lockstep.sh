#!/usr/bin/env bash
# Runs the lockstep benchmark (steps per second of a synchronous world with 1 and 10 external
# controller processes, beside ddsperf ping) on the loopback-only DDS config; writes
# build/bench/lockstep.json.
# Usage: tests/bench/run_lockstep.sh [--controllers 1,10] [--seconds 10]
# About 40 s. Run it on a quiet machine; the JSON records the load average it saw.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
export CYCLONEDDS_URI="file://$root/server/config/cyclonedds-loopback.xml"
build="${SLEIGH_BUILD_DIR:-$root/build}"
cmake --build "$build" --target sleigh-lockstep-bench sleighd sleigh-speed-controller -j 2
mkdir -p "$build/bench"
"$build/bench/sleigh-lockstep-bench" --domain "${SLEIGH_BENCH_DOMAIN:-228}" "$@" > "$build/bench/lockstep.json"
echo "wrote $build/bench/lockstep.json"
