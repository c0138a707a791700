#!/usr/bin/env bash
# Builds the container image of narrowbackfill from the project's own files (`make image`):
#
#   1. a Debian 12 (bookworm) root filesystem made by mmdebstrap, holding Debian's packages
#      pinned in environment.lock's header (YADE) and what `make setup` needs;
#   2. the project at HEAD (`git archive`, not the working tree) in /opt/narrowbackfill, set up
#      there by its own `make setup` (the venv from environment.lock, with hashes);
#   3. a fast subset of the tests, run in it with chroot (container/test.sh);
#   4. the root filesystem as a tarball, imported into podman and saved as an OCI archive and
#      a docker archive (the one Apptainer reads with docker-archive:).
#
# Why mmdebstrap and chroot instead of `podman build`: a runtime may be unable to start
# containers where the image is built (podman run needs cgroups and setrlimit); mmdebstrap
# needs only root, and `podman import` / `podman save` start no container.
#
# Needs root and Debian (apt-get, mmdebstrap, podman; the last two are installed when missing).
# Outputs go to $IMAGE_DIR (default build/image/, git-ignored). Everything runs under nice:
# the build must not slow down a DEM run on the same host.
set -euo pipefail

cd "$(dirname "$0")/.."
IMAGE_DIR=${IMAGE_DIR:-build/image}
VERSION=$(sed -n 's/^version = "\(.*\)"$/\1/p' pyproject.toml)
NAME=narrowbackfill:$VERSION
ROOTFS=$IMAGE_DIR/rootfs.tar
OCI=$IMAGE_DIR/narrowbackfill-$VERSION.oci.tar
DOCKER=$IMAGE_DIR/narrowbackfill-$VERSION.docker.tar
NICE=(nice -n 19)

say() { printf '[image %s] %s\n' "$(date -u +%H:%M:%S)" "$*" >&2; }
die() { say "error: $*"; exit 1; }

[ "$(id -u)" = 0 ] || die "needs root (mmdebstrap's root mode, chroot, podman's system storage)"
command -v apt-get > /dev/null && command -v dpkg-query > /dev/null || die "needs Debian (apt-get, dpkg)"

# The build tools, from Debian, only when missing (as make setup does for its packages).
for tool in mmdebstrap podman; do
  if ! dpkg-query -W -f='${Status}' "$tool" 2> /dev/null | grep -q 'install ok installed'; then
    say "installing Debian package $tool"
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "$tool"
  fi
done

# The image holds the committed project: say so when the working tree differs from it.
COMMIT=$(git rev-parse HEAD)
if [ -n "$(git status --porcelain --untracked-files=no)" ]; then
  say "note: the working tree has uncommitted changes; the image holds HEAD ($COMMIT) without them"
fi

mkdir -p "$IMAGE_DIR"
SOURCE=$(realpath "$IMAGE_DIR")/source.tar
git archive --format=tar -o "$SOURCE" HEAD

# Debian's packages: the pins of environment.lock's header ("# debian: yade=2023.02a-1"), which
# make setup would otherwise install with apt-get, and what make setup itself runs on.
mapfile -t PINS < <(sed -n 's/^# debian: //p' environment.lock | tr ' ' '\n' | sed '/^$/d')
[ "${#PINS[@]}" -gt 0 ] || die "no '# debian:' pins in environment.lock"
PACKAGES=("${PINS[@]}" python3 python3-venv make git ca-certificates)
INCLUDE=$(IFS=,; echo "${PACKAGES[*]}")

# A download cache: the host's .deb files are hard-linked into the chroot (copied when on another
# file system); apt checks each against the signed index and fetches the others. mmdebstrap empties
# the chroot's cache at the end, which leaves the host's files alone. APT_CACHE= (empty) disables it.
APT_CACHE=${APT_CACHE-/var/cache/apt/archives}
CACHE_HOOKS=()
if [ -n "$APT_CACHE" ] && compgen -G "$APT_CACHE/*.deb" > /dev/null; then
  CACHE_HOOKS=(--setup-hook="mkdir -p \"\$1/var/cache/apt/archives\" && { cp -al $APT_CACHE/*.deb \"\$1/var/cache/apt/archives/\" 2> /dev/null || cp $APT_CACHE/*.deb \"\$1/var/cache/apt/archives/\"; }")
fi

# Commands in the chroot run with a clean environment: the host's settings (PIP_FIND_LINKS, pip's
# constraints, proxies) must not shape the image.
IN_CHROOT='chroot "$1" env -i PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin HOME=/root LANG=C.UTF-8'

# pip's downloads from PyPI in the chroot trust the host's CA bundle (BUILD_CA_BUNDLE), so that a
# host behind a TLS-inspecting proxy with its own CA (as where this was written) can build; the
# bundle sits in the chroot's /tmp for make setup only (mmdebstrap empties /tmp), and the image
# keeps Debian's own ca-certificates. BUILD_CA_BUNDLE= (empty) uses Debian's bundle instead.
BUILD_CA_BUNDLE=${BUILD_CA_BUNDLE-/etc/ssl/certs/ca-certificates.crt}
CA_HOOK=(--customize-hook="true")
SETUP_ENV=""
if [ -n "$BUILD_CA_BUNDLE" ]; then
  CA_HOOK=(--customize-hook="cp $BUILD_CA_BUNDLE \"\$1/tmp/build-ca-bundle.crt\"")
  SETUP_ENV="PIP_CERT=/tmp/build-ca-bundle.crt"
fi

say "building $ROOTFS: Debian bookworm with ${PACKAGES[*]}, the project at $COMMIT"
start=$SECONDS
rm -f "$ROOTFS"
# --variant=apt: the essential packages and apt, then only what --include pulls in (no
# recommends): a small base. No mirror named: mmdebstrap takes Debian's default one for a Debian
# suite, with its -updates and -security suites (checked with --simulate).
"${NICE[@]}" mmdebstrap --mode=root --variant=apt --include="$INCLUDE" \
  "${CACHE_HOOKS[@]}" \
  --customize-hook="mkdir -p \"\$1/opt/narrowbackfill\" && tar -C \"\$1/opt/narrowbackfill\" -xf $SOURCE" \
  "${CA_HOOK[@]}" \
  --customize-hook="$IN_CHROOT $SETUP_ENV make -C /opt/narrowbackfill setup" \
  --customize-hook="rm -f \"\$1/tmp/build-ca-bundle.crt\"" \
  --customize-hook="mkdir -p \"\$1/opt/narrowbackfill/results\" \"\$1/opt/narrowbackfill/logs\" \"\$1/opt/narrowbackfill/.snakemake\"" \
  --customize-hook="printf 'narrowbackfill %s\ncommit %s\nbuilt %s\n' $VERSION $COMMIT \"\$(date -u +%Y-%m-%dT%H:%M:%SZ)\" > \"\$1/opt/narrowbackfill/IMAGE\"" \
  --customize-hook="rm -rf \"\$1/root/.cache\" && : > \"\$1/etc/resolv.conf\" && echo narrowbackfill > \"\$1/etc/hostname\"" \
  bookworm "$ROOTFS"
say "root filesystem built in $((SECONDS - start)) s: $(du -h "$ROOTFS" | cut -f1)"
rm -f "$SOURCE"

# The tests run in a fresh extraction of the tarball: what is tested is what is shipped.
"${NICE[@]}" container/test.sh "$ROOTFS"

# The image: one layer, the root filesystem; the metadata a runtime needs to start in the project.
say "importing into podman as $NAME"
start=$SECONDS
podman rmi --force "$NAME" > /dev/null 2>&1 || true
"${NICE[@]}" podman import \
  --change "WORKDIR /opt/narrowbackfill" \
  --change "ENV LANG=C.UTF-8" \
  --change 'CMD ["/bin/bash"]' \
  --change "LABEL org.opencontainers.image.title=narrowbackfill" \
  --change "LABEL org.opencontainers.image.version=$VERSION" \
  --change "LABEL org.opencontainers.image.revision=$COMMIT" \
  "$ROOTFS" "$NAME" > /dev/null
rm -f "$OCI" "$DOCKER"
"${NICE[@]}" podman save --format oci-archive -o "$OCI" "$NAME"
"${NICE[@]}" podman save --format docker-archive -o "$DOCKER" "$NAME"
say "archives written in $((SECONDS - start)) s"

# Loading them back proves they are images podman reads (a runtime that cannot start containers
# can still load them). The image is removed before each load so that the load is the only source.
for archive in "$OCI" "$DOCKER"; do
  podman rmi --force "$NAME" > /dev/null 2>&1 || true
  "${NICE[@]}" podman load -q -i "$archive" > /dev/null
  # A docker archive keeps the tag; an OCI archive is loaded under the name saved in it.
  id=$(podman image inspect --format '{{.Id}}' "$NAME") || die "podman load of $archive gave no image $NAME"
  say "podman load $archive: $NAME, id ${id:0:12}, revision $(podman image inspect --format '{{index .Labels "org.opencontainers.image.revision"}}' "$NAME")"
done

(cd "$IMAGE_DIR" && sha256sum "$(basename "$ROOTFS")" "$(basename "$OCI")" "$(basename "$DOCKER")" > SHA256SUMS)
say "done: $(cd "$IMAGE_DIR" && du -h "$(basename "$ROOTFS")" "$(basename "$OCI")" "$(basename "$DOCKER")" | tr '\t' ' ' | paste -sd ',')"
