#!/usr/bin/env bash
# Builds sleigh with warnings as errors and runs the whole test suite (ctest). Every DDS process
# the tests start uses the project's loopback-only Cyclone DDS configuration.
# Usage: tests/run.sh [extra ctest arguments, e.g. -L models or -R Viscous]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
export CYCLONEDDS_URI="file://$root/server/config/cyclonedds-loopback.xml"
build="${SLEIGH_BUILD_DIR:-build}"
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSLEIGH_WERROR=ON
cmake --build "$build" -j "$(nproc)"
ctest --test-dir "$build" --output-on-failure -j "$(nproc)" "$@"
