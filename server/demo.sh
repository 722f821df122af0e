#!/usr/bin/env bash
# The README's main job: start sleighd with its built-in default fleet and watch it live from a
# client for a bounded time, then stop the server (by its PID).
# Usage: server/demo.sh [seconds, default 20]     (domain: $SLEIGH_DOMAIN, default 0)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export CYCLONEDDS_URI="file://$root/server/config/cyclonedds-loopback.xml"
seconds="${1:-20}"
domain="${SLEIGH_DOMAIN:-0}"
bin="$root/build/bin"

"$bin/sleighd" --domain "$domain" --log-level warn &
server=$!
trap 'kill -TERM "$server" 2>/dev/null || true; wait "$server" 2>/dev/null || true' EXIT

ctl=("$bin/sleighctl" --domain "$domain")
"${ctl[@]}" list
echo
"${ctl[@]}" watch --period 2 --duration "$seconds"
echo
"${ctl[@]}" controller --all --count 2
