#!/usr/bin/env bash
# Runs README's set-up command, `bash scripts/setup.sh`, on a fresh Debian 12
# (bookworm) root as a newcomer would, then checks from another directory
# that what it installed works:
#   vrths --version      man vrths      python3 -c "import vrths"
# Exit 0 only if all three work. Run as root (debootstrap, chroot); needs
# debootstrap (scripts/install-deps.sh --deb) and the network to a Debian
# mirror (the one this machine uses). Not part of CI: it downloads every
# build dependency (~1 GB) and builds vrths from scratch (~15 min on 2 cores).
#
#   scripts/check-setup.sh [WORK_DIR]     default /var/tmp/vrths-check-setup
#
# WORK_DIR/base is the debootstrapped root, made once and kept (delete it to
# fetch a new one); each check copies it to a fresh WORK_DIR/root and puts
# the committed tree (git archive HEAD) in its /root/vrths.
set -euo pipefail
cd "$(dirname "$0")/.."
tag=check-setup
work=${1:-/var/tmp/vrths-check-setup}
. scripts/debian-root.sh

mkdir -p "$work"
debian_base
debian_fresh_root "fresh root $root (a copy of the debootstrapped one), the committed tree in /root/vrths"
mkdir -p "$root/root/vrths"
git archive HEAD | tar -x -C "$root/root/vrths"
in_root() { chroot "$root" /usr/bin/env -i PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin \
            HOME=/root LANG=C.UTF-8 DEBIAN_FRONTEND=noninteractive /bin/bash -c "$1"; }

step "bash scripts/setup.sh (log: $work/setup.log)"
in_root "cd /root/vrths && bash scripts/setup.sh" >"$work/setup.log" 2>&1 || {
  tail -n 30 "$work/setup.log" >&2; echo "check-setup: scripts/setup.sh failed" >&2; exit 1; }
tail -n 12 "$work/setup.log" | sed 's/^/  /'

status=0
check() {
  step "from /tmp: $1"
  if ! in_root "cd /tmp && $1"; then
    echo "check-setup: '$1' failed" >&2
    status=1
  fi
}
check "vrths --version"
check "man -w vrths && man vrths 2>/dev/null | head -n 5"
check "python3 -c 'import vrths; print(\"import vrths:\", vrths.__file__)'"
[ "$status" -eq 0 ] && step "ok" || step "FAILED"
exit "$status"
