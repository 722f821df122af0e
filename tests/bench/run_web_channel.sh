#!/usr/bin/env bash
# SSE against WebSocket for sleigh-web's stream: the same frames (N instances at R Hz) to the
# same headless Chromium; writes build/bench/web_channel.json. No DDS.
# Usage: tests/bench/run_web_channel.sh [--instances N] [--hz R] [--seconds S] [--rounds K]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${SLEIGH_BUILD_DIR:-$root/build}"
cmake --build "$build" --target sleigh-web-channel-bench -j 2
mkdir -p "$build/bench"
node "$root/tests/bench/web_channel.mjs" "$build/bench/sleigh-web-channel-bench" "$@" | tee "$build/bench/web_channel.json"
