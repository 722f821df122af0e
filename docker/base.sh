#!/usr/bin/env bash
# Makes the Debian 12 base image without an image registry: debootstrap (minbase) from the Debian
# archive this machine's apt already uses, then `docker import`. Idempotent: when the tag exists
# it changes nothing (--force makes it anew). Run as root on Debian, with debootstrap installed.
#   docker/base.sh [--force] [TAG]        # TAG default sleigh/debian:12
#   docker build --build-arg BASE=TAG ... # docker/Dockerfile's default BASE is that same tag;
#                                         # with a registry, --build-arg BASE=debian:12 instead
# The image carries the archive's address (bookworm, -updates and -security, as on this host) so
# that `apt-get` in the Dockerfile reaches the same archive, and, when this host's apt skips the
# Release files' date checks (a snapshot mirror's files are past their Valid-Until), the same
# setting. Docs, man pages and locales are left out, now and in every later install (dpkg's
# path-exclude), as in Debian's slim images.
set -euo pipefail
force=0
if [ "${1:-}" = "--force" ]; then
  force=1
  shift
fi
tag="${1:-sleigh/debian:12}"
suite=bookworm

if [ "$force" -eq 0 ] && docker image inspect "$tag" > /dev/null 2>&1; then
  echo "base: $tag exists ($(docker image inspect -f '{{.Size}}' "$tag" | awk '{printf "%.0f MB", $1/1e6}'))"
  exit 0
fi
command -v debootstrap > /dev/null || { echo "base: needs debootstrap (apt-get install debootstrap)" >&2; exit 1; }

# The archive apt uses here: the repository of the configured suites, from either sources format.
repo_of() {  # repo_of SUITE: the URI apt fetches SUITE's main Packages from, or nothing
  apt-get indextargets --format '$(RELEASE) $(REPO_URI)' 'Created-By: Packages' 2> /dev/null |
    awk -v s="$1" '$1 == s { print $2; exit }'
}
mirror="$(repo_of "$suite")"
mirror="${mirror:-http://deb.debian.org/debian/}"
security="$(repo_of "$suite-security")"
security="${security:-http://deb.debian.org/debian-security/}"
keyring=/usr/share/keyrings/debian-archive-keyring.gpg

work="$(mktemp -d "${TMPDIR:-/var/tmp}/sleigh-base.XXXXXX")"
# debootstrap mounts /proc (and more) inside the tree while it runs; a failed or interrupted run
# can leave them mounted. Unmount whatever is under $work first, and never cross into another
# file system while removing, so that the host's /proc or /sys are never walked.
# Stopped (SIGTERM, SIGINT: a time bound, Ctrl-C), it stops debootstrap and waits for it first:
# bash runs its EXIT trap on a signal only when that signal has a trap, and defers any trap
# while a foreground command runs, so debootstrap runs in the background and is waited for.
boot_pid=""
remove_work() {
  if [ -n "$boot_pid" ]; then
    kill -TERM "$boot_pid" 2> /dev/null || true
    wait "$boot_pid" 2> /dev/null || true
  fi
  findmnt -rn -o TARGET | grep -F "$work/" | sort -r | xargs -r umount -l 2> /dev/null || true
  # debootstrap's downloads may still be finishing a file: try again for a few seconds.
  for _ in 1 2 3 4 5; do
    rm -rf --one-file-system "$work" 2> /dev/null && break
    sleep 1
  done
}
trap remove_work EXIT
trap 'exit 143' TERM
trap 'exit 130' INT HUP
root="$work/root"
echo "base: debootstrap --variant=minbase $suite from $mirror"
debootstrap --variant=minbase --keyring="$keyring" "$suite" "$root" "$mirror" > "$work/debootstrap.log" 2>&1 &
boot_pid=$!
if ! wait "$boot_pid"; then
  boot_pid=""
  tail -20 "$work/debootstrap.log" >&2
  exit 1
fi
boot_pid=""

# apt inside: the same archive, deb822 as in Debian's own images.
rm -f "$root/etc/apt/sources.list"
cat > "$root/etc/apt/sources.list.d/debian.sources" << EOF
Types: deb
URIs: $mirror
Suites: $suite $suite-updates
Components: main
Signed-By: $keyring

Types: deb
URIs: $security
Suites: $suite-security
Components: main
Signed-By: $keyring
EOF
eval "$(apt-config shell valid Acquire::Check-Valid-Until date Acquire::Check-Date)"
if [ "${valid:-true}" = "false" ] || [ "${date:-true}" = "false" ]; then
  {
    echo "// as on the host that made this image: its archive's Release files are past their date"
    [ "${valid:-true}" = "false" ] && echo 'Acquire::Check-Valid-Until "false";'
    [ "${date:-true}" = "false" ] && echo 'Acquire::Check-Date "false";'
  } > "$root/etc/apt/apt.conf.d/10sleigh-archive"
fi
# No downloaded .debs kept, no recommends, no docs in later layers.
cat > "$root/etc/apt/apt.conf.d/20sleigh-image" << 'EOF'
APT::Install-Recommends "false";
DPkg::Post-Invoke { "rm -f /var/cache/apt/archives/*.deb /var/cache/apt/archives/partial/*.deb /var/cache/apt/*.bin || true"; };
Binary::apt::APT::Keep-Downloaded-Packages "false";
EOF
cat > "$root/etc/dpkg/dpkg.cfg.d/sleigh-slim" << 'EOF'
path-exclude /usr/share/doc/*
path-include /usr/share/doc/*/copyright
path-exclude /usr/share/man/*
path-exclude /usr/share/info/*
path-exclude /usr/share/locale/*
path-exclude /usr/share/lintian/*
EOF
find "$root/usr/share/doc" -mindepth 1 ! -name copyright ! -type d -delete
find "$root/usr/share/doc" -mindepth 1 -type d -empty -delete
rm -rf "$root"/usr/share/man/* "$root"/usr/share/info/* "$root"/usr/share/locale/* \
  "$root"/var/lib/apt/lists/* "$root"/var/cache/apt/* "$root"/var/log/*.log "$root"/tmp/*
: > "$root/etc/machine-id"
rm -f "$root/etc/hostname" "$root/etc/resolv.conf"  # the engine provides both

tar --numeric-owner --xattrs -C "$root" -c . |
  docker import \
    --change 'CMD ["bash"]' \
    --change 'ENV LANG=C.UTF-8' \
    --change "LABEL org.opencontainers.image.description=\"Debian 12 minbase from $mirror (docker/base.sh)\"" \
    - "$tag" > /dev/null
echo "base: $tag made ($(docker image inspect -f '{{.Size}}' "$tag" | awk '{printf "%.0f MB", $1/1e6}'))"
