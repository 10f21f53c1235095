#!/usr/bin/env bash
# Another Debian release's QGIS in a debootstrap chroot, built once and kept on this machine; then a command
# run inside it on a copy of this checkout (the files git tracks, plus the untracked ones it does not ignore).
#
#   tools/debian_chroot.sh SUITE COMMAND...     e.g.  tools/debian_chroot.sh trixie make test
#
# The chroot lives in $SARSTEREO_CHROOT_CACHE/SUITE (default /var/cache/sarstereo/SUITE), with Debian's
# QGIS and the packages the Makefile's system-packages target names, plus python3-venv, make and git.  The
# checkout is copied to /src/main inside it, the shared test data bind-mounted read-only at /src/shared
# (so ../shared/data is where the tests look), and COMMAND runs in /src/main as root.  The project's venv
# and numba cache inside the copy are kept between runs (build/ and .venv/ are not overwritten).
# Root only (debootstrap, chroot, mount); everything mounted is unmounted on exit.
set -euo pipefail

suite=${1:?usage: tools/debian_chroot.sh SUITE COMMAND...}
shift
[ $# -gt 0 ] || { echo "usage: tools/debian_chroot.sh SUITE COMMAND..." >&2; exit 2; }
if [ "$(id -u)" != 0 ]; then  # debootstrap, chroot and mount need root
  command -v sudo >/dev/null || { echo "tools/debian_chroot.sh: debootstrap and chroot need root (or sudo)" >&2; exit 2; }
  exec sudo --preserve-env=CI,SARSTEREO_CHROOT_CACHE,SARSTEREO_DEBIAN_MIRROR "$0" "$suite" "$@"
fi

repo=$(cd "$(dirname "$0")/.." && pwd)
shared=$(cd "$repo/.." && pwd)/shared
cache=${SARSTEREO_CHROOT_CACHE:-/var/cache/sarstereo}
root=$cache/$suite
mirror=${SARSTEREO_DEBIAN_MIRROR:-http://deb.debian.org/debian}
packages="$(sed -n 's/^APT_PACKAGES *:= *//p' "$repo/Makefile") python3-venv python3-pip make git"

mounted=()
cleanup() {
  local i
  for ((i = ${#mounted[@]} - 1; i >= 0; i--)); do umount -l "${mounted[i]}" 2>/dev/null || true; done
}
trap cleanup EXIT
bind() {  # bind SOURCE TARGET [ro]
  mkdir -p "$2"
  mount --bind "$1" "$2"
  mounted+=("$2")
  [ "${3:-}" != ro ] || mount -o remount,bind,ro "$2"
}

if ! command -v debootstrap >/dev/null; then
  apt-get install -y --no-install-recommends debootstrap >/dev/null
fi
mkdir -p "$cache"
if [ ! -e "$root/.sarstereo-base" ]; then
  echo "== debootstrap $suite into $root (once)"
  rm -rf "$root.tmp"
  # a suite newer than this machine's debootstrap (Debian 12's knows no "forky") is made as sid is
  script=/usr/share/debootstrap/scripts/$suite
  [ -e "$script" ] || script=/usr/share/debootstrap/scripts/sid
  debootstrap --variant=minbase --include=ca-certificates "$suite" "$root.tmp" "$mirror" "$script"
  touch "$root.tmp/.sarstereo-base"
  rm -rf "$root" && mv "$root.tmp" "$root"
fi

# this machine's network set-up: name resolution, its CA bundle (the registries are reached through it) and
# its pip configuration
cp /etc/resolv.conf "$root/etc/resolv.conf"
cp /etc/ssl/certs/ca-certificates.crt "$root/etc/ssl/certs/ca-certificates.crt"
[ ! -e /etc/pip.conf ] || cp /etc/pip.conf "$root/etc/pip.conf"
for d in proc sys dev dev/pts; do bind "/$d" "$root/$d"; done

stamp="$root/.sarstereo-packages"
if [ ! -e "$stamp" ] || [ "$(cat "$stamp")" != "$packages" ]; then
  echo "== apt-get install in $suite: $packages"
  # the registry this machine reaches may serve testing's Release file after its one-week Valid-Until
  chroot "$root" apt-get -o Acquire::Check-Valid-Until=false update -qq
  chroot "$root" env DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends $packages
  # the package ca-certificates rewrote the bundle: this machine's again
  cp /etc/ssl/certs/ca-certificates.crt "$root/etc/ssl/certs/ca-certificates.crt"
  echo "$packages" > "$stamp"
fi

# the checkout, as a clean clone would have it (plus uncommitted work); the chroot's venv and caches stay
mkdir -p "$root/src/main"
find "$root/src/main" -mindepth 1 -maxdepth 1 ! -name .venv ! -name build -exec rm -rf {} +
(cd "$repo" && git ls-files -z --cached --others --exclude-standard |
  tar --null --ignore-failed-read -T - -cf - 2>/dev/null) | tar -xf - -C "$root/src/main"
[ ! -d "$shared" ] || bind "$shared" "$root/src/shared" ro

echo "== $suite: $(chroot "$root" sh -c '. /etc/os-release; echo $PRETTY_NAME'), QGIS $(chroot "$root" dpkg-query -W -f='${Version}' qgis)"
chroot "$root" env -i HOME=/root PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin LANG=C.UTF-8 \
  CI="${CI:-}" bash -c 'cd /src/main && "$@"' bash "$@"
