#!/usr/bin/env bash
# The sweep benchmark: a 100 x 100 (A, Omega) efficiency sweep of the viscous sleigh
# (sleigh-analyze sweep), once on one thread and once on every core, back to back on the same
# build; points per second of each and the speed-up (their ratio). No DDS.
# Usage: tests/bench/run_sweep.sh [--threads N (default: nproc)] [--size N (default 100)]
# JSON: build/bench/sweep.json (SLEIGH_BUILD_DIR to change the build directory).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
cd "$root"
build="${SLEIGH_BUILD_DIR:-build}"
threads=$(nproc)
size=100
while [ $# -gt 0 ]; do
  case "$1" in
    --threads) threads="$2"; shift 2 ;;
    --size) size="$2"; shift 2 ;;
    *) echo "run_sweep.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
cmake --build "$build" -j 2 --target sleigh-analyze >/dev/null
mkdir -p "$build/bench"
out=$(mktemp -d /tmp/sleigh_sweep_bench.XXXXXX)
trap 'rm -rf "$out"' EXIT
# Fig. 3.1's sleigh under tau = A sin(Omega t): A in [0.1, 5] N m, Omega in [0.5, 5] rad/s, 40
# settling periods and 2 measured ones per point (Adams, rtol 1e-8, atol 1e-10).
sweep=(sweep viscous --axis "A=0.1:5:$size" --axis "Omega=0.5:5:$size" --settle-periods 40
       --measure-periods 2 --progress 0)
load_before=$(cut -d' ' -f1 /proc/loadavg)
"$build/bin/sleigh-analyze" "${sweep[@]}" --threads 1 --out "$out/one.csv" > "$out/one.json"
"$build/bin/sleigh-analyze" "${sweep[@]}" --threads "$threads" --out "$out/all.csv" > "$out/all.json"
load_after=$(cut -d' ' -f1 /proc/loadavg)
cmp -s "$out/one.csv" "$out/all.csv" || { echo "run_sweep.sh: the two runs' rows differ" >&2; exit 1; }
python3 - "$out/one.json" "$out/all.json" "$size" "$threads" "$load_before" "$load_after" > "$build/bench/sweep.json" <<'EOF'
import json, sys
one, all_ = (json.load(open(p)) for p in sys.argv[1:3])
print(json.dumps({
    "benchmark": "sweep", "model": "viscous", "grid": f"{sys.argv[3]} x {sys.argv[3]}",
    "points": one["points"], "threads": int(sys.argv[4]),
    "one_thread": {"seconds": one["seconds"], "points_per_second": one["points_per_second"],
                   "cpu_seconds": one["cpu_seconds"], "points_per_cpu_second": one["points"] / one["cpu_seconds"]},
    "all_threads": {"seconds": all_["seconds"], "points_per_second": all_["points_per_second"],
                    "cpu_seconds": all_["cpu_seconds"], "points_per_cpu_second": all_["points"] / all_["cpu_seconds"]},
    "speedup": one["seconds"] / all_["seconds"],
    "cpu_time_ratio": all_["cpu_seconds"] / one["cpu_seconds"],
    "load_average": [float(sys.argv[5]), float(sys.argv[6])],
}, indent=2))
EOF
cat "$build/bench/sweep.json"
