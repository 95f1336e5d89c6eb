#!/usr/bin/env bash
# Builds the Debian package of a vrths build and installs it on a fresh
# Debian 12 (bookworm) root with apt, as a user would, then runs
#   vrths chirp --controller drc      and      python3 -c "import vrths"
# in that root. Exit 0 only if both work. Run as root (debootstrap, chroot);
# needs debootstrap (scripts/install-deps.sh --deb) and the network to a
# Debian mirror (the first of /etc/apt/sources.list.d/*.sources or
# /etc/apt/sources.list, else deb.debian.org). Not part of CI: a few minutes
# and a few hundred MB downloaded (docs/TESTING.md).
#
#   scripts/check-deb.sh [BUILD_DIR]     default build
#
# BUILD_DIR/deb-check/base is the debootstrapped root, made once and kept
# (delete it to fetch a new one); each check copies it to a fresh
# BUILD_DIR/deb-check/root, so what the package did not declare is missing
# there as on a user's machine.
set -euo pipefail
cd "$(dirname "$0")/.."
build=$(cd "${1:-build}" && pwd)
tag=check-deb
work=$build/deb-check
. scripts/debian-root.sh

mkdir -p "$work"
# cpack builds the whole build tree first (its preinstall target: the tests
# too), in parallel here.
step "cmake --build -j2, cpack -G DEB in $build"
(cmake --build "$build" -j2 && cd "$build" && MAKEFLAGS=-j2 cpack -G DEB) >"$work/cpack.log" 2>&1 || {
  tail -n 30 "$work/cpack.log" >&2; echo "check-deb: building the package failed ($work/cpack.log)" >&2; exit 1; }
deb=$(ls -t "$build"/vrths_*.deb | head -n1)
step "package $deb ($(du -h "$deb" | cut -f1)); Depends:"
dpkg-deb -f "$deb" Depends | tr ',' '\n' | sed 's/^ */  /'

debian_base
debian_fresh_root "fresh root $root (a copy of the debootstrapped one)"
cp "$deb" "$root/tmp/"
in_root() { chroot "$root" /usr/bin/env -i PATH=/usr/sbin:/usr/bin:/sbin:/bin HOME=/root LANG=C.UTF-8 \
            DEBIAN_FRONTEND=noninteractive /bin/sh -c "cd /tmp && $1"; }

step "apt-get update"
in_root "apt-get update -qq" >"$work/apt.log" 2>&1 || { cat "$work/apt.log" >&2; exit 1; }
step "apt install ./$(basename "$deb") (its dependencies from apt, no recommends)"
in_root "apt-get install -y -qq --no-install-recommends ./$(basename "$deb")" >>"$work/apt.log" 2>&1 || {
  tail -n 30 "$work/apt.log" >&2; echo "check-deb: apt install failed" >&2; exit 1; }
step "installed: $(in_root "dpkg-query -W -f='\${binary:Package} \${Version}' vrths"), $(in_root "dpkg -l | grep -c '^ii'") packages in the root"

status=0
step "vrths chirp --controller drc"
if in_root "vrths chirp --controller drc --out /tmp/chirp_drc"; then
  in_root "test -s /tmp/chirp_drc/metrics.json" || { echo "check-deb: no metrics.json" >&2; status=1; }
else
  echo "check-deb: vrths chirp --controller drc failed" >&2
  status=1
fi
step "python3 -c \"import vrths\""
if ! in_root "python3 -c 'import vrths; print(\"import vrths:\", vrths.__file__)'"; then
  echo "check-deb: python3 -c \"import vrths\" failed" >&2
  status=1
fi
step "installed files: $(in_root "ls /usr/share/man/man1/vrths.1* /usr/share/bash-completion/completions/vrths /usr/share/vrths/matlab/vrths_run.m" | tr '\n' ' ')"
[ "$status" -eq 0 ] && step "ok" || step "FAILED"
exit "$status"
