#!/usr/bin/env bash
# Installs the Debian packages of the given lists (one package a line, # comments), by default
# docker/debian-packages.txt: every package sleigh needs to build, test and run. Idempotent: when
# all are present it changes nothing and returns at once. Run as root on Debian 12.
#   docker/setup.sh                                  # the one list, for every user and CI
#   docker/setup.sh docker/runtime-packages.txt      # another list (the images, the docker test)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
[ "$#" -gt 0 ] || set -- "$here/debian-packages.txt"
packages=()
for list in "$@"; do
  mapfile -t -O "${#packages[@]}" packages < <(grep -v -E '^\s*(#|$)' "$list")
done

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ "${#missing[@]}" -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi
echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update
apt-get install -y --no-install-recommends "${missing[@]}"
