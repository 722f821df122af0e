#!/usr/bin/env bash
# The containers as a new user meets them on a Debian 12 host with no image registry: installs
# Debian's docker.io, docker-compose and debootstrap (tests/docker/debian-packages.txt), starts
# an engine of its own when none answers (tests/docker/dockerd.sh: own data root and socket, no
# iptables, no bridge; stopped by PID on the way out, also on failure), makes the base offline
# (docker/base.sh), builds every stage, runs the suite in the test image, runs the compose
# scenario, and checks what the images promise. Called from .ci/run; says SKIPPED and why when
# this machine cannot run an engine.
#
# Networks: every container uses host networking (DDS on the loopback-only config, domains
# SLEIGH_DOCKER_DOMAIN and +1, default 226 and 227) or --network none (the suite: its own
# loopback and nothing else, so its DDS domains meet no other process on the host). No traffic
# leaves loopback but the archive's (apt in the image builds, debootstrap).
#
# Environment: SLEIGH_DOCKER_TEST=0 skips; SLEIGH_DOCKER_DIR: where an engine of our own keeps
# its state (default a new /tmp/sleigh-docker.*, removed at the end; a given one is kept, with
# its images and build cache, so the next run starts warm: .ci/run's cache; one run at a time
# uses it, a second one says SKIPPED); SLEIGH_DOCKER_KEEP=1 also leaves that engine running;
# SLEIGH_DOCKER_LOG_DIR keeps the image builds' logs; SLEIGH_DOCKER_BUDGET=S bounds the whole
# run to S seconds (0, the default: unbounded): a step that would pass it is stopped and the
# test FAILS saying so (what was built stays in a kept SLEIGH_DOCKER_DIR for the next run);
# SLEIGH_DOCKER_DOMAIN: the first of its two DDS domains (default SLEIGH_TEST_DOMAIN_BASE + 18,
# else 226).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
cd "$root"
t0=$(date +%s)
budget="${SLEIGH_DOCKER_BUDGET:-0}"
skip() {
  echo "docker test: SKIPPED: $*"
  exit 0
}
say() { echo "docker test: [$(($(date +%s) - t0)) s] $*"; }
# bounded STEP COMMAND...: runs COMMAND, stopped (and the test failed) when it would pass the
# budget. Stopping a `docker build` client cancels the build; finished layers stay cached. Its
# verdict goes to fd 3, the test's own stderr, also from inside a redirected build.
exec 3>&2
over_budget() {
  echo "docker test: FAILED: $1 (${passed:-0} passed, ${failed:-0} failed before)" >&3
  exit 1
}
bounded() {
  local step="$1" left rc=0
  shift
  if [ "$budget" -le 0 ]; then
    "$@"
    return
  fi
  left=$((t0 + budget - $(date +%s)))
  [ "$left" -gt 0 ] || over_budget "out of its ${budget} s budget before $step"
  timeout -k 20 "$left" "$@" || rc=$?
  [ "$rc" -ne 124 ] || over_budget "$step stopped at the end of its ${budget} s budget"
  return "$rc"
}

# --- Can this machine run it? -------------------------------------------------------------------
[ "${SLEIGH_DOCKER_TEST:-1}" != 0 ] || skip "SLEIGH_DOCKER_TEST=0"
engine_answers() { command -v docker > /dev/null && docker version > /dev/null 2>&1; }
if ! engine_answers; then
  [ "$(id -u)" -eq 0 ] || skip "no Docker engine answers and not root (cannot install or start one)"
  command -v apt-get > /dev/null || skip "no Docker engine answers and no apt-get to install Debian's"
  grep -qw overlay /proc/filesystems || skip "the kernel has no overlay filesystem for dockerd"
  [ -d /sys/fs/cgroup ] && [ -n "$(ls -A /sys/fs/cgroup)" ] || skip "no cgroup filesystem for containers"
  unshare --mount --pid --net --uts --ipc --fork true 2> /dev/null ||
    skip "not allowed to make namespaces here (containers need them)"
fi

say "installing $(grep -v -E '^\s*(#|$)' tests/docker/debian-packages.txt | tr '\n' ' ')"
bash docker/setup.sh tests/docker/debian-packages.txt | tail -1
# Debian's client, matching its engine, before any other docker on PATH.
export PATH="/usr/bin:/usr/sbin:$PATH"

# Host networking: the scenario's domains meet every DDS process on this host's loopback, so
# they come from the top of the checkout's own range (base .. base+19) when it has one.
if [ -n "${SLEIGH_TEST_DOMAIN_BASE:-}" ]; then
  domain="${SLEIGH_DOCKER_DOMAIN:-$((SLEIGH_TEST_DOMAIN_BASE + 18))}"
else
  domain="${SLEIGH_DOCKER_DOMAIN:-226}"
fi
[ "$domain" -ge 0 ] && [ "$domain" -le 229 ] || { echo "docker test: domain $domain: 0..229 (it uses two)" >&2; exit 2; }
names_domain=$((domain + 1))
project=sleigh-dockertest
work="$(mktemp -d /tmp/sleigh-dockertest.XXXXXX)"
logs="${SLEIGH_DOCKER_LOG_DIR:-$work}"  # the image builds' logs
mkdir -p "$logs"
own_engine=""
cleanup() {
  local status=$?
  set +e
  if [ -n "${DOCKER_HOST:-}" ] || engine_answers; then
    docker-compose -p "$project" -f docker/compose.yaml down -t 5 > /dev/null 2>&1
    docker ps -aq --filter "label=sleigh.dockertest" | xargs -r docker rm -f > /dev/null 2>&1
  fi
  if [ -n "$own_engine" ] && [ "${SLEIGH_DOCKER_KEEP:-0}" != 1 ]; then
    bash tests/docker/dockerd.sh stop "$own_engine"
    # Nothing may stay mounted inside before the state is removed.
    findmnt -rn -o TARGET | grep -F "$own_engine/" | sort -r | xargs -r umount -l 2> /dev/null
    [ -n "${SLEIGH_DOCKER_DIR:-}" ] || rm -rf --one-file-system "$own_engine"
  fi
  rm -rf "$work"
  exit $status
}
trap cleanup EXIT
trap 'exit 130' INT TERM

if engine_answers; then
  say "using the engine that answers ($(docker version -f '{{.Server.Version}}'))"
else
  own_engine="${SLEIGH_DOCKER_DIR:-$(mktemp -d /tmp/sleigh-docker.XXXXXX)}"
  mkdir -p "$own_engine"
  # One run at a time per state directory: two engines on one data root would corrupt it.
  exec 9> "$own_engine/.lock"
  if ! flock -n 9; then
    own_engine=""
    skip "another docker test is using $SLEIGH_DOCKER_DIR"
  fi
  eval "export $(bash tests/docker/dockerd.sh start "$own_engine")"
  say "our own dockerd, PID $(cat "$own_engine/dockerd.pid") ($DOCKER_HOST, state in $own_engine)"
fi

passed=0
failed=0
check() {  # check NAME COMMAND...: one line, PASS or FAIL
  local name="$1"
  shift
  if "$@"; then
    echo "PASS $name"
    passed=$((passed + 1))
  else
    echo "FAIL $name"
    failed=$((failed + 1))
  fi
}
mb() { docker image inspect -f '{{.Size}}' "$1" | awk '{printf "%.0f", $1 / 1e6}'; }
seconds_of() { local s; s=$(date +%s); "$@" > /dev/null; echo $(($(date +%s) - s)); }  # prints only the seconds

# --- Images ---------------------------------------------------------------------------------------
s=$(date +%s)
bounded "making the base" bash docker/base.sh
base_s=$(($(date +%s) - s))
build() {  # build TARGET TAG
  local s
  s=$(date +%s)
  bounded "building $1" env DOCKER_BUILDKIT=1 docker build --progress plain --network host -f docker/Dockerfile --target "$1" -t "$2" . \
    > "$logs/build-$1.log" 2>&1 || {
    tail -40 "$logs/build-$1.log" >&2
    echo "FAIL build $1" >&2
    exit 1
  }
  echo $(($(date +%s) - s))
}
deps_s=$(build deps sleigh/deps)
runtime_s=$(build runtime sleigh)
say "built: base ${base_s} s, deps ${deps_s} s, build (the programs) + runtime ${runtime_s} s"
say "sizes: base $(mb sleigh/debian:12) MB, deps $(mb sleigh/deps) MB, runtime $(mb sleigh) MB"

check "runtime image within 350 MB (base included)" [ "$(mb sleigh)" -le 350 ]
run_rt() { docker run --rm --network host --label sleigh.dockertest --entrypoint "$1" sleigh "${@:2}"; }
check "runtime runs as a non-root user" [ "$(run_rt id -u)" != 0 ]
check "runtime's CYCLONEDDS_URI names the loopback config" run_rt sh -c \
  '[ "$CYCLONEDDS_URI" = file:///etc/sleigh/cyclonedds-loopback.xml ] && grep -q "NetworkInterface name=\"lo\"" /etc/sleigh/cyclonedds-loopback.xml' 
programs_small() {  # stripped programs on PATH: each under 5 MB (unstripped they are 70-85 MB)
  local sizes
  sizes=$(run_rt sh -c 'for p in sleighd sleighctl sleigh-speed-controller sleigh-analyze; do stat -c %s "$(command -v $p)"; done')
  [ "$(echo "$sizes" | wc -l)" -eq 4 ] && ! echo "$sizes" | awk '$1 > 5e6 { bad = 1 } END { exit !bad }'
}
check "runtime: four stripped programs on PATH" programs_small
check "runtime has no compiler and no SUNDIALS headers" \
  run_rt sh -c '! command -v c++ && ! command -v cmake && [ ! -d /usr/include/sundials ]'

# --- The compose scenario ---------------------------------------------------------------------------
compose() { SLEIGH_IMAGE=sleigh SLEIGH_DOMAIN="$domain" docker-compose -p "$project" -f docker/compose.yaml "$@"; }
s=$(date +%s)
compose up -d 2>&1 | tail -n 20
controller_log() { docker logs "$(compose ps -q controller)" 2> /dev/null; }
# Two reports in a row (2 s apart) within 3 % of the goal 0.2 m/s, within 120 s.
reached_goal() {
  controller_log | grep -o '"measured_speed":[-0-9.e]*' | cut -d: -f2 |
    awk '{ ok = ($1 > 0.194 && $1 < 0.206) ? ok + 1 : 0; if (ok >= 2) { found = 1; exit } } END { exit !found }'
}
deadline=$(($(date +%s) + 120))
until reached_goal || [ "$(date +%s)" -ge "$deadline" ]; do sleep 2; done
controller_log | tail -3
check "the external controller in its container reaches 0.2 m/s within 3 %" reached_goal
docker run --rm --network host --label sleigh.dockertest --entrypoint sleighctl sleigh --domain "$domain" \
  list --format jsonl > "$work/list.jsonl" 2>&1 || true
cat "$work/list.jsonl"
listed_on() {  # listed_on ID SERVER: the catalogue line of ID names SERVER
  grep -F "\"id\":\"$1\"" "$work/list.jsonl" | grep -qF "\"server\":\"$2\""
}
every_instance_listed() {
  listed_on cruiser sleigh-a && listed_on tumbler sleigh-a && listed_on ext sleigh-b && grep -qF '"id":"spawned"' "$work/list.jsonl"
}
check "sleighctl list in another container shows both servers' instances" every_instance_listed
recorded_both() {  # the recorder's CSV has rows of an instance of each server
  docker logs "$(compose ps -q recorder)" 2> /dev/null > "$work/recorder.csv"
  grep -q '^cruiser,sleigh-a,' "$work/recorder.csv" && grep -q '^ext,sleigh-b,' "$work/recorder.csv"
}
check "the recorder container receives states of both servers" recorded_both
server_a="$(compose ps -q server-a)"
stop_s=$(seconds_of docker stop -t 30 "$server_a")
stopped_cleanly() { [ "$stop_s" -le 5 ] && [ "$(docker inspect -f '{{.State.ExitCode}}' "$server_a")" -eq 0 ]; }
check "docker stop ends a server container cleanly (exit 0) within 5 s (took ${stop_s} s)" stopped_cleanly
compose down -t 5 > /dev/null 2>&1
compose_s=$(($(date +%s) - s))

# --- Two default-named server containers ---------------------------------------------------------
# The same hostname (host networking) and PID 1 in both: the names must differ all the same.
echo '{"fleet": []}' > "$work/empty.json"
chmod 644 "$work/empty.json"
chmod 755 "$work"
for n in 1 2; do
  docker run -d --name "$project-named-$n" --label sleigh.dockertest --network host \
    -v "$work/empty.json:/etc/sleigh/empty.json:ro" sleigh --domain "$names_domain" --config /etc/sleigh/empty.json > /dev/null
done
servers() {
  docker run --rm --network host --label sleigh.dockertest --entrypoint sleighctl sleigh --domain "$names_domain" \
    topic servers --duration 3 2> /dev/null |
    grep -o '"name":"[^"]*"' | sort -u
}
deadline=$(($(date +%s) + 30))
until [ "$(servers | wc -l)" -ge 2 ] || [ "$(date +%s)" -ge "$deadline" ]; do sleep 1; done
servers
check "two default-named server containers announce two distinct names" [ "$(servers | grep -c '"name":"sleighd-.*-1-')" -eq 2 ]
docker rm -f "$project-named-1" "$project-named-2" > /dev/null

# --- The suite in the test image ------------------------------------------------------------------
# Last: the test stage compiles the tests (the larger part of the build), so under a budget the
# runtime image and the scenario are checked first.
test_s=$(build test sleigh/test)
say "built: test (the tests and benchmarks) ${test_s} s; test image $(mb sleigh/test) MB"
# docker stop ends it at once (tini passes SIGTERM on), not after the 10 s grace period.
docker run -d --name "$project-stop" --label sleigh.dockertest --network none sleigh/test > /dev/null
sleep 5
stop_s=$(seconds_of docker stop -t 30 "$project-stop")
docker rm -f "$project-stop" > /dev/null
check "docker stop ends the running suite within 5 s (took ${stop_s} s)" [ "$stop_s" -le 5 ]
s=$(date +%s)
if bounded "the suite" docker run --rm --label sleigh.dockertest --network none sleigh/test > "$work/suite.log" 2>&1; then
  suite_ok=1
else
  suite_ok=0
  tail -60 "$work/suite.log"
fi
suite_s=$(($(date +%s) - s))
grep -E "tests passed|tests failed" "$work/suite.log" | tail -1
check "the suite passes in the test image (${suite_s} s)" [ "$suite_ok" -eq 1 ]

# --- Nothing but loopback ------------------------------------------------------------------------
check "the engine has no bridge network" [ -z "$(docker network ls -q --filter driver=bridge)" ]
check "no bridge or veth interface on the host" sh -c '! ip -o link | grep -qE ": (docker0|br-|veth)"'

say "suite ${suite_s} s, compose scenario ${compose_s} s; total $(($(date +%s) - t0)) s"
echo "docker: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
