# Sourced by scripts/check-deb.sh and scripts/check-setup.sh (from the
# repository's top, after `set -euo pipefail`): the fresh Debian 12
# (bookworm) root both checks run in. The caller sets `tag` (the prefix of
# its messages) and `work` (its directory); sourcing refuses a user other
# than root or a machine without debootstrap (exit 2), sets base=$work/base,
# root=$work/root and `mirror`, and defines step() (a message with the
# seconds since the start) and the functions below.

[ "$(id -u)" -eq 0 ] || { echo "$tag: run as root (debootstrap, chroot)" >&2; exit 2; }
command -v debootstrap >/dev/null || { echo "$tag: no debootstrap (scripts/install-deps.sh --deb)" >&2; exit 2; }
base=$work/base
root=$work/root
start=$(date +%s)
step() { echo "$tag: [$(( $(date +%s) - start )) s] $*"; }

# The mirror the machine uses, so the root sees the same archive: the first
# of /etc/apt/sources.list.d/*.sources or /etc/apt/sources.list, else
# deb.debian.org. Sets `mirror`.
debian_mirror() {
  mirror=$(sed -n -E 's/^URIs:[[:space:]]*([^[:space:]]*\/debian)\/?$/\1/p' /etc/apt/sources.list.d/*.sources 2>/dev/null | head -n1 || true)
  [ -n "$mirror" ] || mirror=$(sed -n -E 's/^deb[[:space:]]+(\[[^]]*\][[:space:]]+)?([^[:space:]]*\/debian)\/?[[:space:]].*/\2/p' /etc/apt/sources.list 2>/dev/null | head -n1 || true)
  [ -n "$mirror" ] || mirror=http://deb.debian.org/debian
}
debian_mirror

# debootstraps $base once (kept; delete it to fetch a new one), through
# $base.part so that an interrupted run leaves no half root behind.
debian_base() {
  if [ ! -x "$base/usr/bin/apt-get" ]; then
    step "debootstrap bookworm from $mirror into $base"
    rm -rf "$base.part"
    debootstrap --variant=minbase bookworm "$base.part" "$mirror" >"$work/debootstrap.log" 2>&1 || {
      tail -n 20 "$work/debootstrap.log" >&2; echo "$tag: debootstrap failed" >&2; exit 1; }
    mv "$base.part" "$base"
  fi
}

# A fresh $root copied from $base, /proc mounted (unmounted on exit), the
# host's resolver, and bookworm with its updates and security archive, as a
# user's machine has. $1: the step's message.
debian_fresh_root() {
  cleanup() { umount "$root/proc" 2>/dev/null || true; }
  trap cleanup EXIT
  umount "$root/proc" 2>/dev/null || true
  rm -rf "$root"
  step "$1"
  cp -a "$base" "$root"
  mount -t proc proc "$root/proc"
  cp /etc/resolv.conf "$root/etc/resolv.conf" 2>/dev/null || true
  security=${mirror%/debian}/debian-security
  printf 'deb %s bookworm main\ndeb %s bookworm-updates main\ndeb %s bookworm-security main\n' \
    "$mirror" "$mirror" "$security" >"$root/etc/apt/sources.list"
}
