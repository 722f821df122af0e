#!/usr/bin/env bash
# A Docker engine of our own, for the docker test and for trying the images by hand on a machine
# where none runs (no systemd here): its own data root, socket and containerd under DIR, no
# iptables rules, no bridge (docker0 would take a private-range address), no userland proxy.
# Containers started by it can use host networking (or --network none / container:X) only.
#   tests/docker/dockerd.sh start DIR   # waits until the engine answers; prints DOCKER_HOST=...
#   tests/docker/dockerd.sh stop DIR    # SIGTERM to the PID it wrote, waits, then SIGKILL
# Run as root. Everything it makes lives under DIR (remove DIR after stop to free the disk).
set -euo pipefail
cmd="${1:?usage: dockerd.sh start|stop DIR}"
dir="${2:?usage: dockerd.sh start|stop DIR}"
mkdir -p "$dir"
dir="$(cd "$dir" && pwd)"
sock="unix://$dir/docker.sock"

case "$cmd" in
  start)
    if [ -s "$dir/dockerd.pid" ] && kill -0 "$(cat "$dir/dockerd.pid")" 2>/dev/null; then
      echo "DOCKER_HOST=$sock"
      exit 0
    fi
    # --exec-root holds the engine's and containerd's sockets and pid files; the unix socket
    # path must stay short (108 bytes), hence a short DIR.
    dockerd --data-root "$dir/root" --exec-root "$dir/exec" --pidfile "$dir/exec/docker.pid" \
      --host "$sock" --iptables=false --ip-masq=false --ip-forward=false --bridge=none \
      --userland-proxy=false --storage-driver overlay2 --log-level warn \
      > "$dir/dockerd.log" 2>&1 &
    echo $! > "$dir/dockerd.pid"
    for _ in $(seq 1 60); do
      if DOCKER_HOST="$sock" docker version > /dev/null 2>&1; then
        echo "DOCKER_HOST=$sock"
        exit 0
      fi
      kill -0 "$(cat "$dir/dockerd.pid")" 2>/dev/null || break
      sleep 1
    done
    echo "dockerd.sh: the engine did not answer within 60 s; its log ($dir/dockerd.log):" >&2
    tail -20 "$dir/dockerd.log" >&2
    exit 1
    ;;
  stop)
    [ -s "$dir/dockerd.pid" ] || exit 0
    pid="$(cat "$dir/dockerd.pid")"
    if kill -0 "$pid" 2>/dev/null; then
      kill -TERM "$pid"
      for _ in $(seq 1 30); do kill -0 "$pid" 2>/dev/null || break; sleep 1; done
      kill -0 "$pid" 2>/dev/null && kill -KILL "$pid"
    fi
    rm -f "$dir/dockerd.pid"
    ;;
  *)
    echo "usage: dockerd.sh start|stop DIR" >&2
    exit 2
    ;;
esac
