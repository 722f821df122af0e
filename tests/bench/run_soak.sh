#!/usr/bin/env bash
# The soak benchmark (issue 11): one sleighd with N instances under goals for M minutes, with
# spawn/kill churn by keyed requests (one spawn and one kill a second) and a state client
# (`sleighctl echo --all`) killed with SIGKILL and restarted every minute. Reports what a user
# running it for real asks: were all requests answered, how many ticks were missed, did the
# resident set grow. Writes build/bench/soak.json and prints it.
#
# Usage: tests/bench/run_soak.sh [--instances 1000] [--minutes 30] [--sample 30]
# The instances: viscous sleighs, every tenth on a speed goal (harmonic balance), the rest on a
# periodic torque goal. Domain SLEIGH_BENCH_DOMAIN (default 230), loopback-only DDS. Run it on a
# quiet machine; the JSON records the load average. tests/bench/README.md has the results.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
export CYCLONEDDS_URI="file://$root/server/config/cyclonedds-loopback.xml"
build="${SLEIGH_BUILD_DIR:-$root/build}"
instances=1000 minutes=30 sample=30
while [ $# -gt 0 ]; do
  case "$1" in
    --instances) instances="$2"; shift 2 ;;
    --minutes) minutes="$2"; shift 2 ;;
    --sample) sample="$2"; shift 2 ;;
    *) echo "usage: $0 [--instances N] [--minutes M] [--sample S]" >&2; exit 2 ;;
  esac
done
domain="${SLEIGH_BENCH_DOMAIN:-230}"
cmake --build "$build" --target sleighd sleighctl -j 2 > /dev/null
work=$(mktemp -d)
server_pid="" client_pid=""
cleanup() {
  [ -n "$client_pid" ] && kill -9 "$client_pid" 2> /dev/null || true
  [ -n "$server_pid" ] && kill "$server_pid" 2> /dev/null && wait "$server_pid" 2> /dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT
ctl() { "$build/bin/sleighctl" --domain "$domain" --timeout 10 "$@"; }

/usr/bin/python3 - "$instances" > "$work/config.json" <<'EOF'
import json, sys
n = int(sys.argv[1])
fleet = [{"id": "s%d" % i, "model": "viscous",
          "goal": "speed:v=0.3" if i % 10 == 0 else "periodic:A=1,Omega=2"} for i in range(n)]
print(json.dumps({"name": "soak", "capacity": n + 100, "fleet": fleet}))
EOF
"$build/bin/sleighd" --domain "$domain" --config "$work/config.json" --log-level warn \
  > "$work/server.log" 2>&1 &
server_pid=$!
for _ in $(seq 120); do
  [ "$(ctl list --format jsonl 2> /dev/null | wc -l)" -ge "$instances" ] && break
  kill -0 "$server_pid" || { cat "$work/server.log"; exit 1; }
  sleep 1
done

rss() { awk '/VmRSS/ {print $2}' "/proc/$server_pid/status"; }
start_client() {
  "$build/bin/sleighctl" --domain "$domain" echo --all --format jsonl > /dev/null 2>&1 &
  client_pid=$!
}
start_client
: > "$work/samples" ; : > "$work/requests"
begin=$(date +%s) end=$((begin + minutes * 60))
next_sample=$begin next_client=$((begin + 60)) i=0 restarts=0
while [ "$(date +%s)" -lt "$end" ]; do
  now=$(date +%s)
  if [ "$now" -ge "$next_sample" ]; then
    info=$(ctl server 2> /dev/null | head -1 || true)
    echo "$((now - begin)) $(rss) $(cut -d' ' -f1 /proc/loadavg) $info" >> "$work/samples"
    next_sample=$((next_sample + sample))
  fi
  if [ "$now" -ge "$next_client" ]; then
    kill -9 "$client_pid" 2> /dev/null || true
    wait "$client_pid" 2> /dev/null || true
    start_client
    restarts=$((restarts + 1))
    next_client=$((next_client + 60))
  fi
  # One keyed spawn and one kill of the instance spawned ten rounds before (churn).
  i=$((i + 1))
  status=0
  ctl --key "soak-spawn-$i" spawn viscous --id "c$i" --goal periodic:A=1,Omega=2 > /dev/null \
    2>> "$work/errors" || status=$?
  echo "spawn $status" >> "$work/requests"
  if [ "$i" -gt 10 ]; then
    status=0
    ctl --key "soak-kill-$((i - 10))" kill "c$((i - 10))" 2>> "$work/errors" || status=$?
    echo "kill $status" >> "$work/requests"
  fi
  sleep 0.5
done
kill -0 "$server_pid" || { echo "sleighd died"; cat "$work/server.log"; exit 1; }

mkdir -p "$build/bench"
/usr/bin/python3 - "$work" "$instances" "$minutes" "$restarts" > "$build/bench/soak.json" <<'EOF'
import json, sys
work, n, minutes, restarts = sys.argv[1], int(sys.argv[2]), float(sys.argv[3]), int(sys.argv[4])
samples = []
for line in open(work + "/samples"):
    t, rss, load, *rest = line.split(" ", 3)
    info = {}
    if rest and rest[0].strip().startswith("{"):
        info = json.loads(rest[0])
    samples.append({"t": int(t), "rss_kB": int(rss), "load": float(load),
                    "ticks": info.get("ticks"), "missed_ticks": info.get("missed_ticks"),
                    "lateness_p99": info.get("lateness_p99"), "load_server": info.get("load")})
requests = [l.split() for l in open(work + "/requests")]
codes = {}
for op, status in requests:
    codes[status] = codes.get(status, 0) + 1
first, last = samples[0], samples[-1]
late = [s for s in samples if s["t"] >= 180] or samples
slope = 0.0
if len(late) > 1:
    ts = [s["t"] / 60.0 for s in late]; ys = [s["rss_kB"] for s in late]
    mt, my = sum(ts) / len(ts), sum(ys) / len(ys)
    den = sum((t - mt) ** 2 for t in ts)
    slope = sum((t - mt) * (y - my) for t, y in zip(ts, ys)) / den if den else 0.0
ticks = (last["ticks"] or 0) - (first["ticks"] or 0)
missed = (last["missed_ticks"] or 0) - (first["missed_ticks"] or 0)
print(json.dumps({
    "instances": n, "minutes": minutes, "client_restarts": restarts,
    "requests": len(requests), "answered_ok": codes.get("0", 0),
    "exit_codes": codes,
    "errors": open(work + "/errors").read().splitlines()[:20],
    "ticks": ticks, "missed_ticks": missed,
    "missed_fraction": missed / (ticks + missed) if ticks + missed else None,
    "rss_first_kB": first["rss_kB"], "rss_last_kB": last["rss_kB"],
    "rss_growth_ratio": last["rss_kB"] / first["rss_kB"],
    "rss_slope_after_3min_kB_per_min": round(slope, 1),
    "load_average": [s["load"] for s in samples],
    "samples": samples}, indent=1))
EOF
echo "wrote $build/bench/soak.json"
/usr/bin/python3 -c "
import json; d = json.load(open('$build/bench/soak.json'))
print({k: d[k] for k in ('instances', 'minutes', 'requests', 'answered_ok', 'exit_codes', 'missed_fraction', 'rss_first_kB', 'rss_last_kB', 'rss_slope_after_3min_kB_per_min')})"
