#!/usr/bin/env bash
# The crash-recovery test in a loop: each run starts sleighd with a fresh state directory, churns
# its fleet, kills it with SIGKILL at a random moment and restarts it, --cycles times in a row
# (tests/e2e/crash_recovery_test.cc). Prints every run's outcome and recovery times, then
# "passed P of N runs (K kills)" and the recovery time's min / median / max.
# Usage: tests/e2e/crash_recovery_loop.sh [--runs 50] [--cycles 1] [--domain 99] [--build build]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
runs=50 cycles=1 domain="${SLEIGH_TEST_DOMAIN:-$(( ${SLEIGH_TEST_DOMAIN_BASE:-100} + 19 ))}" build="$root/build"
while [ $# -gt 0 ]; do
  case "$1" in
    --runs) runs="$2"; shift 2 ;;
    --cycles) cycles="$2"; shift 2 ;;
    --domain) domain="$2"; shift 2 ;;
    --build) build="$2"; shift 2 ;;
    *) echo "usage: $0 [--runs N] [--cycles N] [--domain N] [--build DIR]" >&2; exit 2 ;;
  esac
done
export CYCLONEDDS_URI="file://$root/server/config/cyclonedds-loopback.xml"
export SLEIGH_TEST_DOMAIN="$domain" SLEIGH_CRASH_CYCLES="$cycles"
bin="$build/tests/e2e_test"
[ -x "$bin" ] || { echo "$bin not built (cmake --build $build --target e2e_test)" >&2; exit 1; }
log="$(mktemp -d /tmp/sleigh-crash-loop-XXXXXX)"
passed=0
: > "$log/recovery"
for i in $(seq 1 "$runs"); do
  if "$bin" --gtest_filter='CrashRecovery.*' > "$log/run-$i.txt" 2>&1; then
    passed=$((passed + 1)); outcome=pass
  else
    outcome=FAIL
  fi
  grep -o 'recovery_time_s [0-9.]*' "$log/run-$i.txt" | awk '{print $2}' >> "$log/recovery" || true
  echo "run $i: $outcome $(grep -o 'seed [0-9]*' "$log/run-$i.txt" | head -1) recovery $(grep -o 'recovery_time_s [0-9.]*' "$log/run-$i.txt" | awk '{printf "%s ", $2}')"
done
echo "passed $passed of $runs runs ($((runs * cycles)) kills); logs in $log"
sort -n "$log/recovery" | awk '{v[NR]=$1} END {if (NR) printf "recovery time [s]: min %.3f, median %.3f, max %.3f over %d restarts\n", v[1], v[int((NR+1)/2)], v[NR], NR}'
[ "$passed" -eq "$runs" ]
