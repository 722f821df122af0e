#!/usr/bin/env bash
# The web view's cost on sleighd: missed ticks (and CPU) at N instances with and without
# sleigh-web and a headless Chromium on its page, in alternating windows against one server;
# writes build/bench/web_cost.json. Needs Debian's chromium and tests/web/setup.sh.
# Usage: tests/bench/run_web_cost.sh [--instances 1000] [--window 20] [--rounds 3]
# SLEIGH_BENCH_NICE=-10 runs every process of the benchmark (sleighd, sleigh-web, Chromium, the
# readers) at that priority, all alike: on a machine that others load, the server and the web
# view then compete with each other for the CPU and not with the other tenants (root only).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
export CYCLONEDDS_URI="file://$root/server/config/cyclonedds-loopback.xml"
build="${SLEIGH_BUILD_DIR:-$root/build}"
cmake --build "$build" --target sleighd sleighctl sleigh-web -j 2
mkdir -p "$build/bench"
nice -n "${SLEIGH_BENCH_NICE:-0}" node "$root/tests/bench/web_cost.mjs" --bin "$build/bin" --domain "${SLEIGH_BENCH_DOMAIN:-212}" "$@" > "$build/bench/web_cost.json"
echo "wrote $build/bench/web_cost.json"
