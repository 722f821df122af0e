#!/usr/bin/env bash
# The payload is encrypted: a capture on the loopback interface (tcpdump -i lo -w) while a
# secured sleighd publishes the states of an instance holding a known torque contains neither
# that torque (the 8 bytes of the double, as CDR carries it in every State.tau) nor the
# instance's id in clear; the same run with security off (the control case) contains both.
# Usage: capture_test.sh SLEIGHD SLEIGHCTL SETUP_SCRIPT   (SLEIGH_TEST_DOMAIN: the domain; root)
set -u
sleighd="$1"; ctl="$2"; setup="$3"
domain="${SLEIGH_TEST_DOMAIN:?}"
[ -n "${CYCLONEDDS_URI:-}" ] || { echo "CYCLONEDDS_URI is not set (run through tests/run.sh)"; exit 1; }
command -v tcpdump > /dev/null || { echo "FAIL tcpdump is not installed (docker/debian-packages.txt)"; exit 1; }
work=$(mktemp -d)
server_pid=""; dump_pid=""
cleanup() {
  [ -n "$dump_pid" ] && kill "$dump_pid" 2>/dev/null && wait "$dump_pid" 2>/dev/null
  [ -n "$server_pid" ] && kill "$server_pid" 2>/dev/null && wait "$server_pid" 2>/dev/null
  rm -rf "$work"
}
trap cleanup EXIT
"$setup" init "$work/proj" > /dev/null && "$setup" add "$work/proj" srv server > /dev/null &&
  "$setup" add "$work/proj" adm admin > /dev/null || { echo "FAIL setup"; exit 1; }
id="probe-clear-7"
tau=0.2718281828   # 10 significant digits: the double sleighctl sends is the one in every state
fail=0

# count FILE: occurrences of the torque's 8 bytes (little-endian double) and of the id in FILE.
count() {
  perl -0777 -ne 'BEGIN { $d = pack("d<", $ARGV[0]); shift @ARGV }
                  $n = () = /\Q$d\E/g; $m = () = /\Q'"$id"'\E/g; print "$n $m\n"' "$tau" "$1"
}

run() {  # run on|off: one capture of a server's run; writes "torque-count id-count" to $work/MODE.counts
  local mode="$1" sec=() ctlsec=()
  if [ "$mode" = on ]; then sec=(--security "$work/proj/identities/srv"); ctlsec=(--security "$work/proj/identities/adm"); fi
  tcpdump -i lo -U -w "$work/$mode.pcap" udp 2> "$work/tcpdump.log" &
  dump_pid=$!
  sleep 1
  echo '{"rate_hz": 50, "fleet": []}' > "$work/empty.json"
  "$sleighd" --domain "$domain" --name "capture-$mode" --config "$work/empty.json" "${sec[@]}" > "$work/server-$mode.log" 2>&1 &
  server_pid=$!
  "$ctl" --domain "$domain" "${ctlsec[@]}" --timeout 20 spawn viscous --id "$id" > /dev/null ||
    { echo "FAIL $mode: spawn"; cat "$work/server-$mode.log"; fail=1; }
  "$ctl" --domain "$domain" "${ctlsec[@]}" --timeout 20 torque "$id" "$tau" ||
    { echo "FAIL $mode: torque"; fail=1; }
  # States carrying the torque are on the wire now: read some to be sure, as the capture runs.
  "$ctl" --domain "$domain" "${ctlsec[@]}" --timeout 20 echo "$id" --count 50 > "$work/states-$mode" ||
    { echo "FAIL $mode: echo"; fail=1; }
  grep -q "\"tau\":$tau" "$work/states-$mode" || { echo "FAIL $mode: the states do not carry tau $tau"; fail=1; }
  kill "$server_pid"; wait "$server_pid" 2>/dev/null; server_pid=""
  kill -INT "$dump_pid"; wait "$dump_pid" 2>/dev/null; dump_pid=""
  echo "$mode: $(stat -c %s "$work/$mode.pcap") bytes captured"
  count "$work/$mode.pcap" > "$work/$mode.counts"
}

run on
run off
read -r on_tau on_id < "$work/on.counts"
read -r off_tau off_id < "$work/off.counts"
echo "security on:  torque bytes $on_tau times, id $on_id times"
echo "security off: torque bytes $off_tau times, id $off_id times"
[ "${on_tau:-x}" = 0 ] && [ "${on_id:-x}" = 0 ] || { echo "FAIL state values in clear with security on"; fail=1; }
[ "${off_tau:-0}" -gt 0 ] && [ "${off_id:-0}" -gt 0 ] || { echo "FAIL the control case shows nothing in clear"; fail=1; }
exit $fail
