#!/usr/bin/env bash
# Builds the fuzz targets (clang, ASan + UBSan, build-fuzz/) and runs each for a bounded time,
# one after the other, from the seed corpus in tests/fuzz/corpus/<target>/. New inputs go to
# build-fuzz/fuzz/corpus/<target>/ (the kept seeds are not touched), a crash or a timeout to
# build-fuzz/fuzz/findings/<target>/ and makes the script exit 1.
# Usage: tests/fuzz/run.sh [--seconds N] [--jobs-build J] [TARGET...]
#   --seconds N   time per target (default 20: the CI smoke)
#   TARGET        config_json goal_grammar cli_args wire plan (default: all)
# Each run ends with libFuzzer's figures (execs, coverage "cov:", corpus size); run.sh prints one
# summary line per target: "fuzz TARGET: N s, E execs, cov C, ft F, corpus U, ok|FINDING".
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
cd "$root"
seconds=20
jobs=2
targets=()
while [ $# -gt 0 ]; do
  case "$1" in
    --seconds) seconds="$2"; shift 2 ;;
    --jobs-build) jobs="$2"; shift 2 ;;
    -h|--help) sed -n '2,11p' "$0"; exit 0 ;;
    *) targets+=("$1"); shift ;;
  esac
done
[ ${#targets[@]} -gt 0 ] || targets=(config_json goal_grammar cli_args wire plan)

build="${SLEIGH_FUZZ_BUILD_DIR:-build-fuzz}"
CC=clang CXX=clang++ cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DSLEIGH_FUZZ=ON -DSLEIGH_BUILD_TESTS=OFF >/dev/null
cmake --build "$build" -j "$jobs" --target "${targets[@]/#/fuzz_}"

# -timeout catches a decoder that hangs; it is wall time. The decoders of text and CDR answer in
# microseconds; their 60 s is for this machine, where a loaded moment once stalled a 5 ms
# goal_grammar input past 10 s. A shooting plan takes 0.7 s of CPU without sanitizers and 15
# times that under ASan + UBSan, and wall time was 12 times CPU time at this machine's load:
# a two_link speed plan once took 145 s (config_json plans a fleet's goals once, in CheckFleet).
declare -A timeout=([plan]=900 [config_json]=900)
# Known libddsc 0.10.2 over-reads are not findings of ours (asan_suppressions.txt, finding 5).
export ASAN_OPTIONS="suppressions=$PWD/tests/fuzz/asan_suppressions.txt${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
failed=0
for t in "${targets[@]}"; do
  work="$build/fuzz/corpus/$t"
  findings="$build/fuzz/findings/$t"
  mkdir -p "$work" "$findings"
  log="$build/fuzz/$t.log"
  status=ok
  start=$(date +%s)
  # -rss_limit_mb: a decoder that allocates without bound is a finding too.
  if ! "$build/fuzz/fuzz_$t" -max_total_time="$seconds" -timeout="${timeout[$t]:-60}" -rss_limit_mb=2048 \
      -max_len=4096 -print_final_stats=1 -artifact_prefix="$findings/" "$work" "tests/fuzz/corpus/$t" \
      >"$log" 2>&1; then
    status=FINDING
    failed=1
  fi
  elapsed=$(($(date +%s) - start))
  # (-a: a log quotes the inputs, so it may not be text)
  execs=$(grep -a '^stat::number_of_executed_units:' "$log" | tail -1 | tr -dc 0-9)
  last=$(grep -a -E '^#[0-9]+' "$log" | tail -1 || true)
  cov=$(sed -n 's/.* cov: \([0-9]*\).*/\1/p' <<<"$last")
  ft=$(sed -n 's/.* ft: \([0-9]*\).*/\1/p' <<<"$last")
  corp=$(sed -n 's/.* corp: \([0-9]*\).*/\1/p' <<<"$last")
  echo "fuzz $t: $elapsed s, ${execs:-?} execs, cov ${cov:-?}, ft ${ft:-?}, corpus ${corp:-?}, $status"
  if [ "$status" != ok ]; then
    grep -a -E 'ERROR|finding:|SUMMARY|runtime error|Test unit written' "$log" | head -20 || true
  fi
done
exit "$failed"
