#!/usr/bin/env bash
# Installs the npm packages of tests/record/package.json, at the exact versions of its
# package-lock.json, into DIR/node_modules for the MCAP round-trip tests (mcap_check.js); nothing
# lands in the source tree. Node comes from Debian's nodejs (docker/debian-packages.txt); npm is
# installed from Debian here when that nodejs package does not bring it. Does nothing when DIR
# already holds this lock's packages.
# Usage: tests/record/setup_node.sh DIR
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
dir="${1:?usage: setup_node.sh DIR}"
command -v node > /dev/null || { echo "setup_node: node is missing (bash docker/setup.sh installs Debian's nodejs)"; exit 1; }
if ! command -v npm > /dev/null; then
  [ "$(id -u)" -eq 0 ] || { echo "setup_node: npm is missing (apt-get install npm, as root)"; exit 1; }
  echo "setup_node: installing Debian's npm"
  export DEBIAN_FRONTEND=noninteractive
  apt-get install -y --no-install-recommends npm > /dev/null || { apt-get update > /dev/null && apt-get install -y --no-install-recommends npm > /dev/null; }
fi
mkdir -p "$dir"
if cmp -s "$here/package-lock.json" "$dir/package-lock.json" && [ -f "$dir/node_modules/@mcap/core/package.json" ]; then
  echo "setup_node: packages present in $dir"
  exit 0
fi
cp "$here/package.json" "$here/package-lock.json" "$dir/"
start=$(date +%s)
(cd "$dir" && npm ci --no-audit --no-fund --ignore-scripts --loglevel=error)
echo "setup_node: installed the packages of package-lock.json into $dir in $(( $(date +%s) - start )) s"
