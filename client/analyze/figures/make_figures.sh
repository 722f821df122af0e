#!/usr/bin/env bash
# Regenerates the gallery (client/analyze/figures/gallery/*.png and the numbers behind them in
# build/figures/*.json) from sleigh-analyze: every chapter script, from the repository root.
# Usage: bash client/analyze/figures/make_figures.sh [ch5|ch6|ch7|ch8 ...]   (default: all)
# Needs Debian's python3-matplotlib and python3-numpy (installed here with apt-get when missing;
# they are not in docker/debian-packages.txt, the service does not need them). The sweeps write
# build/figures/*.csv as they go, so an interrupted run resumes where it stopped.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../../.." && pwd)"
cd "$root"
py=/usr/bin/python3  # Debian's interpreter, the one python3-matplotlib installs into
if ! "$py" -c 'import matplotlib, numpy' 2>/dev/null; then
  echo "make_figures.sh: installing python3-matplotlib python3-numpy" >&2
  apt-get install -y --no-install-recommends python3-matplotlib python3-numpy >/dev/null
fi
build="${SLEIGH_BUILD_DIR:-build}"
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build "$build" -j 2 --target sleigh-analyze >/dev/null
export SLEIGH_ANALYZE="$root/$build/bin/sleigh-analyze" SLEIGH_FIGURES_WORK="$root/$build/figures"
chapters=("$@")
[ ${#chapters[@]} -gt 0 ] || chapters=(ch5 ch6 ch7 ch8)
for ch in "${chapters[@]}"; do
  script="client/analyze/figures/$ch.py"
  if [ ! -f "$script" ]; then
    echo "make_figures.sh: $script not present, skipped" >&2
    continue
  fi
  echo "== $ch" >&2
  (cd client/analyze/figures && "$py" "$ch.py")
done
