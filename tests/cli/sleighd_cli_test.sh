#!/usr/bin/env bash
# sleighd as a user starts it, up to the point where DDS would start: --help, bad options and bad
# configs exit 2 with one line naming the field; --print-config shows the effective fleet.
# Nothing here starts DDS (the errors come first; --print-config exits before).
set -u
sleighd="$1"
fail=0
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
expect_error() {  # expect_error NAME EXPECTED_SUBSTRING args...
  local name="$1" want="$2"; shift 2
  env -u CYCLONEDDS_URI "$sleighd" "$@" > "$dir/out" 2> "$dir/err"; status=$?
  [ "$status" -eq 2 ] || { echo "FAIL $name: status $status, want 2 ($(cat "$dir/err"))"; fail=1; }
  [ "$(wc -l < "$dir/err")" -eq 1 ] || { echo "FAIL $name: not one line: $(cat "$dir/err")"; fail=1; }
  grep -qF -- "$want" "$dir/err" || { echo "FAIL $name: '$want' not in: $(cat "$dir/err")"; fail=1; }
}
expect_error unknown-option "unknown option '--frobnicate'" --frobnicate
expect_error bad-domain "--domain" --domain 500
expect_error bad-level "--log-level" --log-level loud
expect_error missing-file "cannot be read" --config "$dir/nope.json"
echo '{"fleet": [{"model": "viscous"}, {"model": "viscous", "params": {"m": -1}}]}' > "$dir/bad.json"
expect_error bad-param "fleet[1].params.m: must be > 0, got -1" --config "$dir/bad.json"
echo '{"rate_hz": 100, "fleet": [{"model": "viscous", "goal": "speed:v=fast"}]}' > "$dir/goal.json"
expect_error bad-goal "fleet[0].goal speed v: 'fast' is not a number" --config "$dir/goal.json"
echo '{"rtf": 2, "fleet": [{"id": "a", "model": "chaplygin"}]}' > "$dir/ok.json"
out=$(env -u CYCLONEDDS_URI "$sleighd" --config "$dir/ok.json" --print-config 2>&1) || { echo "FAIL print-config: $out"; fail=1; }
echo "$out" | grep -q "rtf 2" || { echo "FAIL print-config rtf: $out"; fail=1; }
echo "$out" | grep -q "a .*chaplygin" || { echo "FAIL print-config fleet: $out"; fail=1; }
out=$(env -u CYCLONEDDS_URI "$sleighd" --print-config 2>/dev/null)
for id in cruiser circler tumbler; do
  echo "$out" | grep -q "$id" || { echo "FAIL default fleet lacks $id: $out"; fail=1; }
done
# Several servers share a domain and are told apart by name: without --name or a config name,
# each process gets its own (sleighd-<host>-<pid>-<6 random hex>); --name and the config's name win.
name_of() { sed -n '1s/^name \([^,]*\),.*/\1/p'; }
name1=$(env -u CYCLONEDDS_URI "$sleighd" --print-config 2>/dev/null | name_of)
name2=$(env -u CYCLONEDDS_URI "$sleighd" --print-config 2>/dev/null | name_of)
case "$name1" in sleighd-?*-[0-9]*-[0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f]) ;;
  *) echo "FAIL default name '$name1'"; fail=1 ;; esac
[ "${#name1}" -le 31 ] || { echo "FAIL default name longer than 31: '$name1'"; fail=1; }
[ "$name1" != "$name2" ] || { echo "FAIL two processes got the same default name '$name1'"; fail=1; }
# As in two containers: the same hostname and both PID 1 (a PID namespace each). The names must
# still differ. Needs the right to make namespaces (root); says so when it cannot.
if unshare --pid --fork true 2>/dev/null; then
  in_pid_ns() { env -u CYCLONEDDS_URI unshare --pid --fork "$sleighd" --print-config 2>/dev/null | name_of; }
  ns1=$(in_pid_ns)
  ns2=$(in_pid_ns)
  case "$ns1" in sleighd-*-1-??????) ;; *) echo "FAIL default name as PID 1: '$ns1'"; fail=1 ;; esac
  [ "$ns1" != "$ns2" ] || { echo "FAIL two PID-1 servers on one host got the same name '$ns1'"; fail=1; }
else
  echo "note: cannot make a PID namespace here; the PID-1 naming case is not checked"
fi
env -u CYCLONEDDS_URI "$sleighd" --print-config --name lab-2 2>/dev/null | grep -q "^name lab-2," ||
  { echo "FAIL --name"; fail=1; }
echo '{"name": "lab-3", "fleet": []}' > "$dir/named.json"
env -u CYCLONEDDS_URI "$sleighd" --config "$dir/named.json" --print-config 2>/dev/null | grep -q "^name lab-3," ||
  { echo "FAIL config name"; fail=1; }
expect_error long-name "'name': must be at most 31 characters" --name "$(printf 'x%.0s' $(seq 1 32))"
# Issue 11, defects 1, 2, 6, 7: ticks too long, overflowing numbers, duplicate keys, a config
# without end, values beyond the catalogue's ranges: exit 2, one line naming the field. With
# --print-config and a time limit, so that a config wrongly accepted never starts a server.
expect_config_error() {  # expect_config_error NAME EXPECTED_SUBSTRING args...
  local name="$1" want="$2"; shift 2
  (ulimit -v 4000000; env -u CYCLONEDDS_URI timeout 20 "$sleighd" "$@" --print-config > "$dir/out" 2> "$dir/err"); status=$?
  [ "$status" -eq 2 ] || { echo "FAIL $name: status $status, want 2 ($(head -c 300 "$dir/err"))"; fail=1; }
  [ "$(wc -l < "$dir/err")" -eq 1 ] || { echo "FAIL $name: not one line: $(head -c 300 "$dir/err")"; fail=1; }
  grep -qF -- "$want" "$dir/err" || { echo "FAIL $name: '$want' not in: $(head -c 300 "$dir/err")"; fail=1; }
}
echo '{"rate_hz": 0.001}' > "$dir/slow.json"
expect_config_error rate-too-low "rate_hz: must be in [1, 10000] Hz, got 0.001" --config "$dir/slow.json"
echo '{"rtf": 1e6}' > "$dir/fast.json"
expect_config_error rtf-too-high "rtf: 1e+06 at 100 Hz makes a tick of 10000 s" --config "$dir/fast.json"
echo '{"rate_hz": 1e400}' > "$dir/overflow.json"
expect_config_error overflow "rate_hz: number out of range" --config "$dir/overflow.json"
echo '{"rtf": 1, "rtf": 2}' > "$dir/twice.json"
expect_config_error duplicate-key "rtf: duplicate key" --config "$dir/twice.json"
expect_config_error endless "larger than 1 MiB" --config /dev/zero
echo '{"fleet": [{"model": "viscous", "params": {"c": 1e300}}]}' > "$dir/huge.json"
expect_config_error param-range "fleet[0].params.c: must be in [-1e+06, 1e+06], got 1e+300" --config "$dir/huge.json"
expect_config_error torque-limit-range "torque_limit" --config <(echo '{"defaults": {"torque_limit": 1e308}}')
"$sleighd" --help | grep -q "SIGTERM" || { echo "FAIL help"; fail=1; }
# Crash recovery: a checkpoint that cannot be read whole, or a state directory another process
# holds, is refused before anything starts (exit 2, one line with the file and the field).
echo '{"checkpoint_period": 5}' > "$dir/period.json"
expect_error bad-period "checkpoint_period: must be in [0.01, 1] s" --config "$dir/period.json"
mkdir -p "$dir/torn" "$dir/newer" "$dir/busy" "$dir/empty"
printf '{"format": "sleigh-checkpoint", "version": 1, "server": "a", "tick": 3, "sim_t' > "$dir/torn/fleet.json"
expect_error torn-checkpoint "$dir/torn/fleet.json: checkpoint: not valid JSON" --state-dir "$dir/torn"
echo '{"format": "sleigh-checkpoint", "version": 2, "whatever": []}' > "$dir/newer/fleet.json"
expect_error newer-checkpoint "$dir/newer/fleet.json: version: 2 is newer than this sleighd reads (1)" --state-dir "$dir/newer"
if command -v flock > /dev/null; then  # this shell holds the lock, as another sleighd would
  exec 9> "$dir/busy/lock"
  flock -n 9
  expect_error busy-state-dir "state_dir $dir/busy: is in use by another sleighd" --state-dir "$dir/busy"
  exec 9>&-
fi
env -u CYCLONEDDS_URI "$sleighd" --state-dir "$dir/empty" --print-config 2>/dev/null | grep -q "^state dir $dir/empty," ||
  { echo "FAIL --state-dir in --print-config"; fail=1; }
exit $fail
