#!/usr/bin/env bash
# Runs the recorder benchmark (sleigh-record's lossless rate beside the fleet's) on the
# loopback-only DDS config; writes build/bench/record.json.
# Usage: tests/bench/run_record.sh [--start 100] [--max 1600] [--window 10] [--compression none,zstd]
# A few minutes. Run it on a quiet machine; the JSON records the load average it saw.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
export CYCLONEDDS_URI="file://$root/server/config/cyclonedds-loopback.xml"
build="${SLEIGH_BUILD_DIR:-$root/build}"
cmake --build "$build" --target sleigh-record-bench sleighd sleigh-record -j 2
mkdir -p "$build/bench"
"$build/bench/sleigh-record-bench" --domain "${SLEIGH_BENCH_DOMAIN:-212}" "$@" > "$build/bench/record.json"
echo "wrote $build/bench/record.json"
