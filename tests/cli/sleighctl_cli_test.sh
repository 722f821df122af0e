#!/usr/bin/env bash
# sleighctl without a server: bad arguments exit 2 with one line on stderr and never start DDS;
# `models` prints exactly what `sleigh-analyze models` prints.
set -u
ctl="$1"; analyze="$2"
fail=0
err=$(mktemp)
trap 'rm -f "$err"' EXIT
expect_usage() {  # expect_usage NAME args...
  local name="$1"; shift
  # With no CYCLONEDDS_URI and a domain nobody uses: a usage error must come before any DDS.
  out=$(env -u CYCLONEDDS_URI "$ctl" "$@" 2>"$err"); status=$?
  if [ "$status" -ne 2 ]; then echo "FAIL $name: status $status, want 2 ($(cat "$err"))"; fail=1; fi
  [ -z "$out" ] || { echo "FAIL $name: printed output"; fail=1; }
  [ "$(wc -l < "$err")" -eq 1 ] || { echo "FAIL $name: error is not one line: $(cat "$err")"; fail=1; }
  grep -q '^sleighctl: error: ' "$err" || { echo "FAIL $name: unexpected message $(cat "$err")"; fail=1; }
}
expect_usage no-command
expect_usage unknown-command frobnicate
expect_usage spawn-no-model spawn
expect_usage bad-param spawn viscous --param m
expect_usage bad-goal goal v1 speed:v=fast
expect_usage bad-goal-value goal v1 speed:v=-1
expect_usage torque-no-value torque v1
expect_usage torque-not-number torque v1 strong
expect_usage step-negative step -3
expect_usage echo-format echo v1 --format xml
expect_usage rate-nothing rate
# Issue 11, defects 1, 3, 7: 0 used to mean "keep" silently; values beyond the catalogue's
# ranges are refused before anything is sent.
expect_usage rate-zero-hz rate --hz 0
expect_usage rate-zero-rtf rate --rtf 0
expect_usage rate-tiny-hz rate --hz 1e-300
expect_usage goal-omega-huge goal v1 periodic:A=1,Omega=1e300
expect_usage torque-limit-huge spawn viscous --torque-limit 1e308
expect_usage init-huge spawn viscous --init u=1e300
expect_usage param-huge spawn viscous --param c=1e300
expect_usage atol-huge spawn viscous --atol 1e300
expect_usage id-dash spawn viscous --id -x
expect_usage id-dots spawn viscous --id ..
expect_usage bad-domain --domain 999 list
expect_usage kill-extra kill a b
expect_usage topic-no-name topic
expect_usage topic-unknown topic frobs
expect_usage topic-bad-option topic clock --every 2
# The client library's bounds are checked on the arguments too, before DDS starts (they used to
# exit 14 INVALID_PARAMETER after the client had joined the domain).
long_id=$(printf 'x%.0s' $(seq 64))
long_name=$(printf 'p%.0s' $(seq 32))
many=$(for i in $(seq 33); do printf 'p%d=1,' "$i"; done); many=${many%,}
points=$(for i in $(seq 1001); do printf '%d,0;' "$i"; done); points=${points%;}
expect_usage long-id-kill kill "$long_id"
expect_usage long-id-spawn spawn viscous --id "$long_id"
expect_usage long-id-torque torque "$long_id" 1
expect_usage long-id-echo echo "$long_id" --count 1
expect_usage many-params spawn viscous --param "$many"
expect_usage long-param-name set v1 --param "$long_name=1"
expect_usage many-init reset v1 --init "$many"
expect_usage many-waypoints goal v1 "path:waypoints:$points"

"$ctl" --help > /dev/null || { echo "FAIL help"; fail=1; }
"$ctl" --help | grep -q "16 INVALID_TORQUE" || { echo "FAIL help lists exit codes"; fail=1; }
env -u CYCLONEDDS_URI "$ctl" models | grep -q '"limits"' || { echo "FAIL models lists no limits"; fail=1; }
env -u CYCLONEDDS_URI "$ctl" models | grep -q '"range"' || { echo "FAIL models lists no ranges"; fail=1; }
diff <(env -u CYCLONEDDS_URI "$ctl" models) <("$analyze" models) > /dev/null || { echo "FAIL models differs from sleigh-analyze models"; fail=1; }
exit $fail
