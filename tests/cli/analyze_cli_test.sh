#!/usr/bin/env bash
# sleigh-analyze as a user runs it: exit codes, one-line errors, nothing printed half.
set -u
bin="$1"
fail=0
check() {  # check NAME EXPECTED_STATUS -- command...
  local name="$1" want="$2"; shift 3
  local out err status
  out=$("$@" 2>/tmp/analyze_cli_err.$$); status=$?
  err=$(cat /tmp/analyze_cli_err.$$)
  if [ "$status" -ne "$want" ]; then echo "FAIL $name: status $status, want $want ($err)"; fail=1; fi
  if [ "$want" -ne 0 ]; then
    [ -z "$out" ] || { echo "FAIL $name: printed output on error"; fail=1; }
    [ "$(printf '%s\n' "$err" | wc -l)" -eq 1 ] || { echo "FAIL $name: error is not one line: $err"; fail=1; }
  fi
  LAST_OUT="$out"; LAST_ERR="$err"
}

check models 0 -- "$bin" models
echo "$LAST_OUT" | grep -q '"id": "viscous"' || { echo "FAIL models: viscous missing"; fail=1; }
echo "$LAST_OUT" | grep -q '"scaled_params"' || { echo "FAIL models: scaled_params missing"; fail=1; }

check scaled 0 -- "$bin" simulate passive_rotor --param eps=0.2,K=1.1 --t-end 1 --dt 1
check mixed-sets 2 -- "$bin" simulate passive_rotor --param eps=0.2,m_c=1
echo "$LAST_ERR" | grep -q "'m_c'" || { echo "FAIL mixed-sets message: $LAST_ERR"; fail=1; }

check simulate 0 -- "$bin" simulate viscous --torque periodic:A=2,Omega=1 --t-end 2 --dt 0.5
[ "$(echo "$LAST_OUT" | head -1)" = "t,x,y,theta,u,omega,tau,lambda,energy" ] || { echo "FAIL simulate header: $(echo "$LAST_OUT" | head -1)"; fail=1; }
[ "$(echo "$LAST_OUT" | wc -l)" -eq 6 ] || { echo "FAIL simulate rows"; fail=1; }

check jsonl 0 -- "$bin" simulate chaplygin --t-end 1 --dt 1 --format jsonl
echo "$LAST_OUT" | tail -1 | grep -q '"energy":1' || { echo "FAIL jsonl: $LAST_OUT"; fail=1; }

check bad-param 2 -- "$bin" simulate viscous --param m=-1
echo "$LAST_ERR" | grep -q "'m'" || { echo "FAIL bad-param message: $LAST_ERR"; fail=1; }
check unknown-param 2 -- "$bin" simulate viscous --param mass=1
check unknown-model 2 -- "$bin" simulate hovercraft
check bad-number 2 -- "$bin" simulate viscous --t-end ten
check bad-torque 2 -- "$bin" simulate viscous --torque periodic:A=2,Omega=0
check unactuated 2 -- "$bin" simulate chaplygin --torque periodic:A=1
check unknown-option 2 -- "$bin" simulate viscous --frobnicate
check bad-init 2 -- "$bin" simulate viscous --init omega2=1
check unknown-command 2 -- "$bin" frobnicate

rm -f /tmp/analyze_cli_err.$$
[ "$fail" -eq 0 ] && echo "all sleigh-analyze CLI checks passed"
exit "$fail"
