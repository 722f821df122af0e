#!/usr/bin/env bash
# The cost of DDS Security, in one run: fleet capacity and command latency with security off,
# then on (a fresh project from security/sleigh-security.sh: identity "srv" for sleighd in the
# server role, "bench" for the benchmark process in the admin role). Writes
# build/bench/security_{fleet,latency}_{off,on}.json.
# Usage: tests/bench/run_security.sh [--commands N] [--fleet "extra sleigh-fleet-bench options"]
# Several minutes; run it on a quiet machine (each JSON records the load average it saw).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
export CYCLONEDDS_URI="file://$root/server/config/cyclonedds-loopback.xml"
build="${SLEIGH_BUILD_DIR:-$root/build}"
commands=1000; fleet_opts="--start 200 --max 3200 --window 5 --bisect 2 --sweep 0"
while [ $# -gt 0 ]; do
  case "$1" in
    --commands) commands="$2"; shift 2 ;;
    --fleet) fleet_opts="$2"; shift 2 ;;
    *) echo "unknown option $1" >&2; exit 2 ;;
  esac
done
cmake --build "$build" --target sleigh-fleet-bench sleigh-latency-bench sleighd -j 2
mkdir -p "$build/bench"
proj=$(mktemp -d)
trap 'rm -rf "$proj"' EXIT
"$root/security/sleigh-security.sh" init "$proj/p" > /dev/null
"$root/security/sleigh-security.sh" add "$proj/p" srv server > /dev/null
"$root/security/sleigh-security.sh" add "$proj/p" bench admin > /dev/null
domain="${SLEIGH_BENCH_DOMAIN:-218}"
for mode in off on; do
  sec=(); [ "$mode" = on ] && sec=(--security "$proj/p")
  # shellcheck disable=SC2086
  "$build/bench/sleigh-latency-bench" --domain "$domain" --commands "$commands" "${sec[@]}" \
    > "$build/bench/security_latency_$mode.json"
  # shellcheck disable=SC2086
  "$build/bench/sleigh-fleet-bench" --domain "$domain" $fleet_opts "${sec[@]}" > "$build/bench/security_fleet_$mode.json"
  echo "security $mode: wrote $build/bench/security_{latency,fleet}_$mode.json"
done
