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

check hb 0 -- "$bin" hb viscous --A 2 --Omega 1
echo "$LAST_OUT" | grep -q '"u_c": 0.6340' || { echo "FAIL hb: $LAST_OUT"; fail=1; }
check hb-inverse 0 -- "$bin" hb viscous --speed 0.2 --Omega 1
check hb-path 0 -- "$bin" hb viscous --speed 0.2 --path circle --R 10 --param m=1,I=1,c=1
check hb-too-fast 1 -- "$bin" hb viscous --speed 20
echo "$LAST_ERR" | grep -q "efficient range" || { echo "FAIL hb-too-fast message: $LAST_ERR"; fail=1; }
check hb-both 2 -- "$bin" hb viscous --A 2 --speed 0.2
check track 0 -- "$bin" track viscous --goal speed:v=0.2,heading=0 --t-end 60 --dt 10 --format jsonl
echo "$LAST_OUT" | tail -1 | grep -q '"summary"' || { echo "FAIL track summary: $(echo "$LAST_OUT" | tail -1)"; fail=1; }
check track-bad-goal 2 -- "$bin" track viscous --goal path:circle:0,0,-1
check track-no-goal 2 -- "$bin" track viscous
check track-path-unsupported 2 -- "$bin" track chaplygin --goal speed:v=0.2
check fit 0 -- "$bin" fit --A 2 --Omega 1 --harmonics u_c=0.6341,A_u=0.1103,B_u=0.1071,A_w=0.2069,B_w=-0.7689
echo "$LAST_OUT" | grep -q '"m": 1.000' || { echo "FAIL fit: $LAST_OUT"; fail=1; }
check fit-missing 2 -- "$bin" fit --A 2 --Omega 1 --harmonics u_c=1

# Ch. 5 analyses: poincare, lyapunov, psd (fast settings; the physics is in tests/analysis).
check poincare 0 -- "$bin" poincare passive_rotor --section delta=0 --period 2pi --direction down --t-end 30
[ "$(echo "$LAST_OUT" | head -1)" = "n,t,return_time,direction,x,y,theta,delta,u,Omega,omega,energy" ] || { echo "FAIL poincare header: $(echo "$LAST_OUT" | head -1)"; fail=1; }
[ "$(echo "$LAST_OUT" | wc -l)" -ge 3 ] || { echo "FAIL poincare: too few crossings"; fail=1; }
check poincare-quarter 0 -- "$bin" poincare passive_rotor --section delta=pi/4 --period pi/2 --direction both --energy 0.1127 --t-end 5 --max-points 4 --format jsonl
[ "$(echo "$LAST_OUT" | wc -l)" -eq 4 ] || { echo "FAIL poincare --max-points: $LAST_OUT"; fail=1; }
echo "$LAST_OUT" | head -1 | grep -q '"energy":0.1127' || { echo "FAIL poincare --energy: $(echo "$LAST_OUT" | head -1)"; fail=1; }
check poincare-no-section 2 -- "$bin" poincare passive_rotor
check poincare-bad-section 2 -- "$bin" poincare passive_rotor --section delta
check poincare-unknown-state 2 -- "$bin" poincare passive_rotor --section beta=0
check poincare-bad-period 2 -- "$bin" poincare passive_rotor --section delta=0 --period 2pie
check poincare-bad-direction 2 -- "$bin" poincare passive_rotor --section delta=0 --direction sideways
check poincare-bad-times 2 -- "$bin" poincare passive_rotor --section delta=0 --transient 10 --t-end 5
check poincare-bad-energy 2 -- "$bin" poincare passive_rotor --section delta=0 --energy -1
check poincare-unknown-option 2 -- "$bin" poincare passive_rotor --section delta=0 --frobnicate

check lyapunov 0 -- "$bin" lyapunov chaplygin --transient 50 --duration 200 --qr-interval 1
echo "$LAST_OUT" | grep -q '"coordinates": \[' || { echo "FAIL lyapunov: $LAST_OUT"; fail=1; }
echo "$LAST_OUT" | grep -q '"mean_divergence"' || { echo "FAIL lyapunov sum rule missing"; fail=1; }
check lyapunov-no-model 2 -- "$bin" lyapunov
check lyapunov-bad-qr 2 -- "$bin" lyapunov passive_rotor --qr-interval 0
check lyapunov-bad-duration 2 -- "$bin" lyapunov passive_rotor --duration -5
check lyapunov-bad-coords 2 -- "$bin" lyapunov passive_rotor --coords u,spin
check lyapunov-bad-count 2 -- "$bin" lyapunov passive_rotor --count 9 --duration 1 --transient 0
check lyapunov-open-subsystem 1 -- "$bin" lyapunov chaplygin --coords x,u,omega --duration 1 --transient 0
check lyapunov-unknown-option 2 -- "$bin" lyapunov passive_rotor --frobnicate

csv=/tmp/analyze_cli_psd.$$
"$bin" simulate viscous --torque periodic:A=2,Omega=1 --t-end 200 --dt 0.1 > "$csv"
check psd 0 -- "$bin" psd --csv "$csv" --column omega --from 100 --segment 512
[ "$(echo "$LAST_OUT" | head -1)" = "f,psd" ] || { echo "FAIL psd header: $(echo "$LAST_OUT" | head -1)"; fail=1; }
echo "$LAST_OUT" | tail -1 | grep -q '^# {"summary"' || { echo "FAIL psd summary: $(echo "$LAST_OUT" | tail -1)"; fail=1; }
check psd-stdin 0 -- sh -c "\"$bin\" psd --column u --format jsonl < \"$csv\""
echo "$LAST_OUT" | tail -1 | grep -q '^{"summary"' || { echo "FAIL psd jsonl summary"; fail=1; }
check psd-no-column 2 -- "$bin" psd --csv "$csv"
check psd-unknown-column 2 -- "$bin" psd --csv "$csv" --column spin
check psd-missing-file 2 -- "$bin" psd --csv /nonexistent/file.csv --column u
check psd-bad-segment 2 -- "$bin" psd --csv "$csv" --column u --segment 4
check psd-bad-overlap 2 -- "$bin" psd --csv "$csv" --column u --overlap 1
check psd-too-short 2 -- "$bin" psd --csv "$csv" --column u --from 199.5
printf 't,u\n0,1\n0.1,2\n0.3,1\n0.4,2\n0.5,1\n0.6,2\n0.7,1\n0.8,2\n0.9,1\n' > "$csv"
check psd-not-uniform 2 -- "$bin" psd --csv "$csv" --column u
rm -f "$csv"
# equilibria, continue, sweep (analyses): one success each, and bad arguments exit 2 with one line.
check equilibria 0 -- "$bin" equilibria chaplygin --energy 0.5 --seed u=1,omega=0.1
echo "$LAST_OUT" | grep -q '"stability": "stable"' || { echo "FAIL equilibria: $LAST_OUT"; fail=1; }
check equilibria-csv 0 -- "$bin" equilibria viscous --tau 1 --grid u=0.5:2:4 --seed omega=0.5 --format csv
[ "$(echo "$LAST_OUT" | wc -l)" -eq 2 ] || { echo "FAIL equilibria-csv: one circle expected: $LAST_OUT"; fail=1; }
check equilibria-no-model 2 -- "$bin" equilibria
check equilibria-bad-grid 2 -- "$bin" equilibria viscous --grid u
check equilibria-bad-range 2 -- "$bin" equilibria viscous --grid u=0:1
check equilibria-bad-state 2 -- "$bin" equilibria viscous --seed omega2=1
check equilibria-unactuated 2 -- "$bin" equilibria chaplygin --tau 1
check equilibria-format 2 -- "$bin" equilibria viscous --format xml
check equilibria-unknown 2 -- "$bin" equilibria viscous --frobnicate
check continue 0 -- "$bin" continue viscous --vary tau --from 0.5 --to 1 --seed u=1,omega=0.7 --format csv
echo "$LAST_OUT" | head -1 | grep -q '^p,u,omega,energy' || { echo "FAIL continue header: $(echo "$LAST_OUT" | head -1)"; fail=1; }
check continue-no-vary 2 -- "$bin" continue viscous --from 0 --to 1
check continue-no-to 2 -- "$bin" continue viscous --vary tau --from 1
check continue-same 2 -- "$bin" continue viscous --vary tau --from 1 --to 1
check continue-bad-param 2 -- "$bin" continue viscous --vary frobnicate --from 0 --to 1
check continue-energy-twice 2 -- "$bin" continue chaplygin --vary E --energy 1 --from 1 --to 2
check continue-bad-step 2 -- "$bin" continue viscous --vary tau --from 0.5 --to 1 --step -1
check sweep 0 -- "$bin" sweep viscous --axis A=1,2 --axis Omega=1 --settle-periods 5 --progress 0 --mean u
[ "$(echo "$LAST_OUT" | head -1)" = "index,A,Omega,ok,v_net,E_in,mu,E_pos,mu_pos,turn_rate,mean_u" ] || { echo "FAIL sweep header: $LAST_OUT"; fail=1; }
[ "$(echo "$LAST_OUT" | wc -l)" -eq 3 ] || { echo "FAIL sweep rows: $LAST_OUT"; fail=1; }
check sweep-no-axis 2 -- "$bin" sweep viscous
check sweep-bad-axis 2 -- "$bin" sweep viscous --axis A=1:2
check sweep-unknown-axis 2 -- "$bin" sweep viscous --axis frobnicate=1,2
check sweep-bad-state 2 -- "$bin" sweep viscous --axis A=1 --mean omega2
check sweep-unactuated 2 -- "$bin" sweep chaplygin --axis A=1,2
check sweep-threads 2 -- "$bin" sweep viscous --axis A=1,2 --threads 0
check sweep-bad-param 2 -- "$bin" sweep viscous --axis param.c=-1,1
sweep_out=/tmp/analyze_cli_sweep.$$
printf '# sleigh-analyze sweep another\nindex\n' > "$sweep_out"
check sweep-other-file 2 -- "$bin" sweep viscous --axis A=1,2 --out "$sweep_out" --progress 0
rm -f "$sweep_out"
check simulate-efficiency 0 -- "$bin" simulate one_link --torque periodic:A=20,Omega=5,phase=cos --t-end 5 --dt 0.5 --efficiency
echo "$LAST_OUT" | head -1 | grep -q ',v_net,E_in,mu,E_pos,mu_pos$' || { echo "FAIL simulate-efficiency header: $(echo "$LAST_OUT" | head -1)"; fail=1; }
check simulate-efficiency-unforced 2 -- "$bin" simulate chaplygin --efficiency
check track-efficiency 0 -- "$bin" track viscous --goal periodic:A=2,Omega=1 --t-end 20 --dt 5 --efficiency
# The text's own variants (issue 16): Fig. 4.2's circle (R = 10, v = 0.2, L = 1.5) with the text's
# plan and no outer loop runs on a smaller circle ("slightly smaller radius"); ours within 1 %.
radius() {  # the summary's plan.mean_radius
  echo "$LAST_OUT" | tail -1 | sed -n 's/.*"mean_radius":\([-0-9.e+]*\).*/\1/p'
}
circle=(track viscous --goal path:circle:0,0,10,v=0.2,L=1.5 --init x=10,theta=1.5707963267948966
        --t-end 400 --dt 10 --format jsonl)
check track-text-plan 0 -- "$bin" "${circle[@]}" --plan dissertation --outer-loop off
text_r=$(radius)
echo "$LAST_OUT" | tail -1 | grep -q '"variant":{"outer_loop":false,"plan":"dissertation"}' ||
  { echo "FAIL track-text-plan: variant not in the summary"; fail=1; }
check track-our-plan 0 -- "$bin" "${circle[@]}"
our_r=$(radius)
awk -v t="$text_r" -v o="$our_r" 'BEGIN { exit !(t < 9.5 && o > 9.9 && o < 10.1) }' ||
  { echo "FAIL track plans: mean radius text $text_r (want < 9.5), ours $our_r (want 10 +- 1 %)"; fail=1; }
check track-bad-plan 2 -- "$bin" track viscous --goal speed:v=0.2 --plan literal
check track-bad-loop 2 -- "$bin" track viscous --goal speed:v=0.2 --outer-loop maybe

rm -f /tmp/analyze_cli_err.$$
[ "$fail" -eq 0 ] && echo "all sleigh-analyze CLI checks passed"
exit "$fail"
