#!/usr/bin/env bash
# Runs the fleet benchmark on the loopback-only DDS config and writes build/bench/fleet.json.
# Usage: tests/bench/run_fleet.sh [extra sleigh-fleet-bench options, e.g. --window 5]
# Takes a few minutes; run it on a quiet machine (it reports the load average it saw).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
export CYCLONEDDS_URI="file://$root/server/config/cyclonedds-loopback.xml"
build="${SLEIGH_BUILD_DIR:-$root/build}"
cmake --build "$build" --target sleigh-fleet-bench sleighd -j 2
mkdir -p "$build/bench"
"$build/bench/sleigh-fleet-bench" --domain "${SLEIGH_BENCH_DOMAIN:-216}" "$@" > "$build/bench/fleet.json"
echo "wrote $build/bench/fleet.json"
