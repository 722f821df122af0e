#!/usr/bin/env bash
# sleigh-analyze sweep is resumable: a run killed mid-way, or a file with a torn last line, is
# completed by running the same command again, and the result is byte-identical to an
# uninterrupted run (each row depends only on the sweep and its index; the file is sorted by
# index once every point is done).
set -u
bin="$1"
dir=$(mktemp -d /tmp/analyze_sweep_resume.XXXXXX)
trap 'rm -rf "$dir"' EXIT
fail=0
# 48 points of the viscous sleigh, each a few hundred forcing periods: long enough per point
# for the kill below to land mid-run, short enough for a test.
sweep=(sweep viscous --torque periodic:phase=cos --axis A=0.5:3:6 --axis Omega=0.5:2:8
       --settle-periods 300 --measure-periods 2 --mean u --progress 0)

"$bin" "${sweep[@]}" --threads 2 --out "$dir/full.csv" > "$dir/full.json" || { echo "FAIL full run"; exit 1; }
rows=$(($(wc -l < "$dir/full.csv") - 2))
[ "$rows" -eq 48 ] || { echo "FAIL full run: $rows rows"; fail=1; }
grep -q '"computed":48' "$dir/full.json" || { echo "FAIL full summary: $(cat "$dir/full.json")"; fail=1; }

# 1. Killed mid-run: start, wait for some rows, kill by PID, resume.
"$bin" "${sweep[@]}" --threads 1 --out "$dir/killed.csv" > /dev/null 2>&1 &
pid=$!
for _ in $(seq 1 600); do
  [ -f "$dir/killed.csv" ] && [ "$(wc -l < "$dir/killed.csv")" -ge 8 ] && break
  sleep 0.05
done
kill -KILL "$pid" 2>/dev/null
wait "$pid" 2>/dev/null
partial=$(($(wc -l < "$dir/killed.csv") - 2))
if [ "$partial" -ge 48 ]; then
  echo "FAIL the run finished before it was killed ($partial rows); make the points slower"; fail=1
fi
"$bin" "${sweep[@]}" --threads 2 --out "$dir/killed.csv" > "$dir/resumed.json" || { echo "FAIL resume"; fail=1; }
grep -q "\"resumed\":$partial" "$dir/resumed.json" || { echo "FAIL resume summary ($partial kept): $(cat "$dir/resumed.json")"; fail=1; }
cmp -s "$dir/full.csv" "$dir/killed.csv" || { echo "FAIL killed + resumed differs from the full run"; diff "$dir/full.csv" "$dir/killed.csv" | head -5; fail=1; }

# 2. A torn last line (killed inside a write): the signature, the header, 10 rows and half a row.
head -n 12 "$dir/full.csv" > "$dir/torn.csv"
sed -n 13p "$dir/full.csv" | head -c 17 >> "$dir/torn.csv"
"$bin" "${sweep[@]}" --threads 2 --out "$dir/torn.csv" > "$dir/torn.json" || { echo "FAIL torn resume"; fail=1; }
grep -q '"resumed":10' "$dir/torn.json" || { echo "FAIL torn summary: $(cat "$dir/torn.json")"; fail=1; }
cmp -s "$dir/full.csv" "$dir/torn.csv" || { echo "FAIL torn + resumed differs from the full run"; fail=1; }

# 3. Run again on a complete file: nothing to compute, nothing changes.
"$bin" "${sweep[@]}" --out "$dir/full.csv" > "$dir/again.json" || { echo "FAIL rerun"; fail=1; }
grep -q '"computed":0' "$dir/again.json" || { echo "FAIL rerun summary: $(cat "$dir/again.json")"; fail=1; }
cmp -s "$dir/full.csv" "$dir/torn.csv" || { echo "FAIL rerun changed the file"; fail=1; }

[ "$fail" -eq 0 ] && echo "sweep resume checks passed ($partial of 48 rows before the kill)"
exit "$fail"
