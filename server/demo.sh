#!/usr/bin/env bash
# The README's main job: start sleighd with its built-in default fleet, sleigh-web beside it
# (the fleet live in a browser: it prints the URL to open), and watch the fleet from a terminal
# client for a bounded time; then stop both (by their PIDs).
# Usage: server/demo.sh [seconds, default 120; 0: until Ctrl-C]
#        (domain: $SLEIGH_DOMAIN, default 0; web port: $SLEIGH_WEB_PORT, default 8080)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export CYCLONEDDS_URI="file://$root/server/config/cyclonedds-loopback.xml"
seconds="${1:-120}"
domain="${SLEIGH_DOMAIN:-0}"
port="${SLEIGH_WEB_PORT:-8080}"
bin="$root/build/bin"

pids=()
stop() {
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
}
trap stop EXIT

"$bin/sleighd" --domain "$domain" --log-level warn &
pids+=($!)

# sleigh-web prints its URL once it listens; a port in use is reported and the demo goes on.
web_out="$(mktemp)"
"$bin/sleigh-web" --domain "$domain" --port "$port" > "$web_out" &
pids+=($!)
for _ in $(seq 50); do
  grep -q "http://" "$web_out" && break
  kill -0 "${pids[1]}" 2>/dev/null || break
  sleep 0.1
done
if grep -q "http://" "$web_out"; then
  echo "live view: open $(grep -o 'http://[^ ]*' "$web_out") in a browser"
else
  echo "live view: sleigh-web did not start (port $port in use? SLEIGH_WEB_PORT=8081 bash server/demo.sh)"
fi
rm -f "$web_out"
echo

ctl=("$bin/sleighctl" --domain "$domain")
"${ctl[@]}" list
echo
if [ "$seconds" = 0 ]; then
  "${ctl[@]}" watch --period 2 || true  # until Ctrl-C
else
  "${ctl[@]}" watch --period 2 --duration "$seconds"
  echo
  "${ctl[@]}" controller --all --count 2
fi
