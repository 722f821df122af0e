#!/usr/bin/env bash
# sleigh-record, sleigh-replay and sleigh-analyze export as a user runs them, without a domain:
# bad arguments exit 2 with one line and start nothing; an unwritable path or a full disk is an
# error at once (exit 1, one line naming the reason); --help and --version.
set -u
record="$1"; replay="$2"; analyze="$3"
fail=0
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
err="$tmp/err"
expect() {  # expect NAME STATUS PATTERN program args...: exit STATUS, one line on stderr matching PATTERN
  local name="$1" want="$2" pattern="$3"; shift 3
  local start=$SECONDS
  out=$(timeout 10 "$@" 2>"$err"); status=$?
  if [ "$status" -ne "$want" ]; then echo "FAIL $name: status $status, want $want ($(cat "$err"))"; fail=1; fi
  [ -z "$out" ] || { echo "FAIL $name: printed output: $out"; fail=1; }
  [ "$(wc -l < "$err")" -eq 1 ] || { echo "FAIL $name: error is not one line: $(cat "$err")"; fail=1; }
  grep -q -E "$pattern" "$err" || { echo "FAIL $name: unexpected message $(cat "$err")"; fail=1; }
  [ $((SECONDS - start)) -le 2 ] || { echo "FAIL $name: took $((SECONDS - start)) s, not at once"; fail=1; }
}
expect no-file 2 '^sleigh-record: error: FILE is required' "$record"
expect bad-domain 2 '^sleigh-record: error: --domain' "$record" --domain 300 "$tmp/a.mcap"
expect bad-topic 2 "^sleigh-record: error: .*unknown topic 'frobs'" "$record" --topics state,frobs "$tmp/a.mcap"
expect bad-compression 2 '^sleigh-record: error: --compression' "$record" --compression gzip "$tmp/a.mcap"
expect long-chunk-period 2 '^sleigh-record: error: --chunk-period' "$record" --chunk-period 5 "$tmp/a.mcap"
expect unknown-option 2 '^sleigh-record: error: ' "$record" --frobnicate "$tmp/a.mcap"
touch "$tmp/exists.mcap"
expect exists 2 "^sleigh-record: error: .*exists \(--force overwrites it\)" "$record" "$tmp/exists.mcap"
expect unwritable 1 "^sleigh-record: error: cannot open '$tmp/no/such/dir.mcap': No such file or directory" \
  "$record" "$tmp/no/such/dir.mcap"
expect disk-full 1 "^sleigh-record: error: cannot write '/dev/full': No space left on device" "$record" /dev/full
[ ! -e "$tmp/a.mcap" ] || { echo "FAIL: a bad command line created its file"; fail=1; }

expect replay-no-file 2 '^sleigh-replay: error: FILE is required' "$replay"
expect replay-missing 2 '^sleigh-replay: error: FILE: File does not exist' "$replay" "$tmp/missing.mcap"
expect replay-rtf 2 '^sleigh-replay: error: --rtf' "$replay" --rtf 0 "$tmp/exists.mcap"
expect replay-not-mcap 1 "^sleigh-replay: error: '$tmp/exists.mcap' is not an MCAP file" "$replay" "$tmp/exists.mcap"

expect export-no-file 2 '^sleigh-analyze: error: export needs a FILE.mcap' "$analyze" export
expect export-missing 1 "^sleigh-analyze: error: cannot open '$tmp/missing.mcap'" "$analyze" export "$tmp/missing.mcap"
expect export-not-mcap 1 "^sleigh-analyze: error: '$tmp/exists.mcap' is not an MCAP file" "$analyze" export "$tmp/exists.mcap"
expect export-table-all 2 '^sleigh-analyze: error: export: --format table needs --id' "$analyze" export "$tmp/exists.mcap" --format table

for p in "$record" "$replay"; do
  name=$(basename "$p")
  "$p" --help | grep -q -- '--domain' || { echo "FAIL $name --help"; fail=1; }
  "$p" --version | grep -q -E "^$name [0-9]+\.[0-9]+\.[0-9]+$" || { echo "FAIL $name --version: $("$p" --version)"; fail=1; }
done
"$record" --help | grep -q -- '--topics' || { echo "FAIL sleigh-record --help lists --topics"; fail=1; }
exit $fail
