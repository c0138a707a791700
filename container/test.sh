#!/usr/bin/env bash
# Tests the image's root filesystem in a chroot (`make image-test`; `make image` runs it before
# exporting): a runtime such as podman may be unable to start containers on the build host, a
# chroot needs only root. It extracts the tarball into a fresh directory (what is tested is what
# is shipped), binds /proc, /sys and /dev, and runs, as a user of the image would, in
# /opt/narrowbackfill:
#
#   make setup                      idempotent: the Debian pins hold, the venv is up to date
#   make check                      the analytical regression checks (no YADE)
#   pytest tests/theory tests/test_cli.py
#   pytest one YADE test            YADE from Debian's package runs a contact in Debian's python3
#
# Not the whole suite (20+ minutes, and it wants Debian's chromium, which the image leaves out).
# Everything is undone on exit: mounts, then the extraction.
#
# Usage: container/test.sh [rootfs.tar]   (default build/image/rootfs.tar; needs root)
set -euo pipefail

cd "$(dirname "$0")/.."
ROOTFS=${1:-${IMAGE_DIR:-build/image}/rootfs.tar}
NICE=(nice -n 19)

say() { printf '[image-test %s] %s\n' "$(date -u +%H:%M:%S)" "$*" >&2; }

[ "$(id -u)" = 0 ] || { say "error: needs root (chroot, mounts)"; exit 1; }
[ -f "$ROOTFS" ] || { say "error: no $ROOTFS; run make image first"; exit 1; }

ROOT=$(mktemp -d "${TMPDIR:-/tmp}/narrowbackfill-rootfs.XXXXXX")
MOUNTS=()
cleanup() {
  # Unmount in reverse order; only what was mounted here, then remove the extraction.
  for ((i = ${#MOUNTS[@]} - 1; i >= 0; i--)); do
    umount -R "${MOUNTS[i]}" || umount -l -R "${MOUNTS[i]}" || true
  done
  if ! grep -q " $ROOT/" /proc/self/mounts; then
    rm -rf "$ROOT"
  else
    say "warning: mounts left under $ROOT; not removed"
  fi
}
trap cleanup EXIT

start=$SECONDS
"${NICE[@]}" tar -C "$ROOT" --numeric-owner -xf "$ROOTFS"
say "extracted $ROOTFS into $ROOT in $((SECONDS - start)) s"

mount -t proc proc "$ROOT/proc"
MOUNTS+=("$ROOT/proc")
# Recursive binds (for /dev/pts, /dev/shm), made slaves so that unmounting them here cannot
# propagate back to the host's mounts.
for dir in sys dev; do
  mount --rbind "/$dir" "$ROOT/$dir"
  MOUNTS+=("$ROOT/$dir")
  mount --make-rslave "$ROOT/$dir"
done

# The chroot gets a clean environment: nothing of the host's (pip settings, PATH) leaks in.
in_image() {
  "${NICE[@]}" chroot "$ROOT" env -i PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin \
    HOME=/root LANG=C.UTF-8 PYTHONDONTWRITEBYTECODE=1 bash -c "cd /opt/narrowbackfill && $1"
}
step() {
  local start=$SECONDS
  say "run: $1"
  in_image "$1"
  say "ok ($((SECONDS - start)) s): $1"
}

step 'cat IMAGE; dpkg-query -W yade python3; .venv/bin/python --version'
step 'make setup'
step 'make check'
step '.venv/bin/python -m pytest tests/theory tests/test_cli.py -q -p no:cacheprovider'
# The one YADE test: contact_stiffness.py builds two contacts in YADE (under a minute) and
# fails, not skips, when YADE is missing.
step '.venv/bin/python -m pytest tests/dem/test_dem_yade.py -q -p no:cacheprovider -k test_contact_stiffness_is_series_rule'
say "all passed in $((SECONDS - start)) s"
