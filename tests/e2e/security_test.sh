#!/usr/bin/env bash
# DDS Security end to end, several processes on real DDS (loopback): a secured sleighd and
# secured sleighctl identities of each role, made by security/sleigh-security.sh.
#   - an admin spawns, kills and pauses; an operator commands torque and goals but cannot spawn,
#     kill or pause; an observer reads states and the catalogue but cannot send any request;
#   - a participant without a certificate, or with one from another CA, discovers nothing;
#   - an expired certificate, a tampered permissions document: the participant does not start;
#   - a revoked certificate is refused by a server started with the new CRL.
#   - forged catalogue entries (a project admin, a server certificate of another CA, no
#     security) are never seen by the server: it spawns every forged id afterwards.
# Usage: security_test.sh SLEIGHD SLEIGHCTL SETUP_SCRIPT FORGE   (SLEIGH_TEST_DOMAIN: the domain)
set -u
sleighd="$1"; ctl="$2"; setup="$3"; forge="$4"
domain="${SLEIGH_TEST_DOMAIN:?}"
[ -n "${CYCLONEDDS_URI:-}" ] || { echo "CYCLONEDDS_URI is not set (run through tests/run.sh)"; exit 1; }
work=$(mktemp -d)
server_pid=""
stop_server() {
  if [ -n "$server_pid" ]; then kill "$server_pid" 2>/dev/null; wait "$server_pid" 2>/dev/null; server_pid=""; fi
}
trap 'stop_server; rm -rf "$work"' EXIT
fail=0
check() {  # check NAME COMMAND...: the command must succeed
  local name="$1"; shift
  if ! "$@"; then echo "FAIL $name"; fail=1; else echo "ok   $name"; fi
}
ids="$work/proj/identities"
as() {  # as IDENTITY sleighctl-args...: sleighctl as that identity ("none": without security)
  local who="$1"; shift
  if [ "$who" = none ]; then "$ctl" --domain "$domain" "$@"
  else "$ctl" --domain "$domain" --security "$ids/$who" "$@"; fi
}
start_server() {
  "$sleighd" --domain "$domain" --name secure1 --security "$ids/srv" --config "$work/fleet.json" \
    > "$work/server.log" 2>&1 &
  server_pid=$!
  # Up when an admin sees its fleet (handshakes take a few hundred ms each on this machine).
  for _ in $(seq 60); do
    as adm --timeout 5 list --format jsonl 2>/dev/null | grep -q '"v0"' && return 0
    kill -0 "$server_pid" 2>/dev/null || break
    sleep 0.5
  done
  echo "FAIL the secured server did not come up"; cat "$work/server.log"; exit 1
}

# --- the material: one project CA, one identity per role, a foreign CA, an expired certificate
"$setup" init "$work/proj" > /dev/null || { echo "FAIL setup init"; exit 1; }
for who in "srv server" "adm admin" "op operator" "obs observer"; do
  set -- $who
  "$setup" add "$work/proj" "$1" "$2" > /dev/null || { echo "FAIL setup add $1"; exit 1; }
done
"$setup" add "$work/proj" old admin --start 20200101000000Z --end 20200102000000Z > /dev/null ||
  { echo "FAIL setup add expired"; exit 1; }
"$setup" init "$work/rogue" > /dev/null && "$setup" add "$work/rogue" mallory admin > /dev/null &&
  "$setup" add "$work/rogue" ghost server > /dev/null || { echo "FAIL setup rogue"; exit 1; }
cp -r "$work/rogue/identities/mallory" "$ids/mallory"
cp -r "$work/rogue/identities/ghost" "$ids/ghost"
cp -r "$ids/op" "$ids/tampered"
sed -i 's|<topic>sleigh/goal</topic>|<topic>sleigh/admin</topic>|' "$ids/tampered/permissions.p7s"
cat > "$work/fleet.json" <<'EOF'
{"rate_hz": 50, "fleet": [{"id": "v0", "model": "viscous"}]}
EOF

start_server
t=10
# --- admin: spawn, pause/resume, kill
spawned=$(as adm --timeout $t spawn viscous --id a1)
check "admin spawns" test "$spawned" = a1
check "admin pauses" as adm --timeout $t pause
check "admin resumes" as adm --timeout $t resume
# --- operator: torque and goals yes; spawn, kill, pause no (typed refusal, nothing reaches a server)
check "operator commands torque" as op --timeout $t torque a1 0.2
check "operator sets a goal" as op --timeout $t goal a1 speed:v=0.2
for cmd in "spawn viscous --id o1" "kill a1" "pause" "rate --hz 10"; do
  as op --timeout $t $cmd > "$work/out" 2> "$work/err"; status=$?
  if [ "$status" -eq 20 ] && grep -q "not permitted to this identity by DDS Security" "$work/err"; then
    echo "ok   operator refused: $cmd"
  else echo "FAIL operator '$cmd': status $status, $(cat "$work/err")"; fail=1; fi
done
# --- observer: reads the catalogue and states; every request refused
as obs --timeout $t list --format jsonl > "$work/obs_list" 2> "$work/err"
check "observer lists the fleet" grep -q '"a1"' "$work/obs_list"
as obs --timeout $t echo a1 --count 3 > "$work/obs_states" 2> "$work/err"
check "observer reads 3 states" test "$(grep -c '"seq"' "$work/obs_states")" -eq 3
for cmd in "torque a1 0.1" "reset a1" "spawn viscous"; do
  as obs --timeout $t $cmd > /dev/null 2> "$work/err"; status=$?
  if [ "$status" -eq 20 ]; then echo "ok   observer refused: $cmd"
  else echo "FAIL observer '$cmd': status $status, $(cat "$work/err")"; fail=1; fi
done
as obs --timeout $t goal a1 speed:v=0.1 > /dev/null 2> "$work/err" &&
  { echo "FAIL observer set a goal"; fail=1; } || echo "ok   observer refused: goal"
# --- no certificate, a foreign CA: nothing discovered, nothing reaches the server
for who in none mallory; do
  as "$who" topic state --duration 3 > "$work/seen" 2> /dev/null
  check "$who sees no state" test ! -s "$work/seen"
  as "$who" topic servers --duration 2 > "$work/seen" 2> /dev/null
  check "$who sees no server" test ! -s "$work/seen"
  as "$who" --timeout 3 spawn viscous --id "x-$who" > /dev/null 2>&1; status=$?
  check "$who spawn times out (status $status)" test "$status" -eq 22
done
as adm --timeout $t list --format jsonl > "$work/adm_list"
check "nothing spawned by the uncertified" sh -c "! grep -q '\"x-' '$work/adm_list'"
# --- forged catalogue entries: "forged-N is held by server 'ghost'", from identities that may not
# write the catalogue. Seen by the server, an entry would make it refuse to spawn that id.
"$forge" "$domain" "$ids/adm" forged-adm > /dev/null 2> "$work/forge_err"; status=$?
check "an admin's catalogue writer is refused by its own access control (status $status)" \
  test "$status" -eq 3
"$forge" "$domain" "$ids/ghost" forged-ghost > "$work/forge_out" 2>&1; status=$?
check "a server certificate of another CA forges (status $status: $(cat "$work/forge_out"))" \
  test "$status" -eq 0
"$forge" "$domain" none forged-none > /dev/null 2>&1 || { echo "FAIL forge without security"; fail=1; }
for id in forged-adm forged-ghost forged-none; do
  check "forged entry never seen: admin spawns $id" \
    test "$(as adm --timeout $t spawn viscous --id "$id" 2> "$work/err")" = "$id"
done
as adm --timeout $t list --format jsonl > "$work/adm_list2" 2> /dev/null
check "no instance of server 'ghost' listed" sh -c "! grep -q '\"ghost\"' '$work/adm_list2'"
check "admin kills" as adm --timeout $t kill a1
# --- expired certificate, tampered permissions: refused at start, with Cyclone's reason
for case in "old:certificate has expired" "tampered:signature failure"; do
  who="${case%%:*}"; reason="${case#*:}"
  as "$who" --timeout 3 list > /dev/null 2> "$work/err"; status=$?
  if [ "$status" -eq 1 ] && grep -q "cannot create DDS participant" "$work/err" && grep -q "$reason" "$work/err"; then
    echo "ok   $who does not start ($reason)"
  else echo "FAIL $who: status $status, $(cat "$work/err")"; fail=1; fi
done
# --- revocation: the admin's certificate revoked, the server restarted with the new CRL
# The revoked admin keeps its old CRL (as one who wants in would): the server's new CRL refuses it.
stop_server
cp "$ids/adm/crl.pem" "$work/old_crl.pem"
"$setup" revoke "$work/proj" adm > /dev/null || { echo "FAIL revoke"; fail=1; }
cp "$work/old_crl.pem" "$ids/adm/crl.pem"
"$sleighd" --domain "$domain" --name secure1 --security "$ids/srv" --config "$work/fleet.json" > "$work/server.log" 2>&1 &
server_pid=$!
up=0
for _ in $(seq 60); do
  as op --timeout 5 list --format jsonl 2>/dev/null | grep -q '"v0"' && { up=1; break; }
  sleep 0.5
done
check "operator still served after the revocation" test "$up" -eq 1
as adm --timeout 3 spawn viscous --id revoked1 > /dev/null 2>&1; status=$?
check "revoked admin is refused (status $status)" test "$status" -ne 0
stop_server
exit $fail
