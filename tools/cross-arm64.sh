#!/usr/bin/env bash
# Archangel RT for 64-bit ARM, from a Debian 12 x86-64 machine: installs Debian's cross compiler,
# the arm64 builds of the project's packages (multiarch) and qemu's user-mode emulator, cross-builds
# everything (preset `arm64`, tools/aarch64-linux-gnu.cmake) and runs the tests under qemu-aarch64.
# The golden command streams among them are the check that matters: the same seed decides the same
# commands, bit for bit, on either CPU (docs/deployment.md, "Another CPU"). Idempotent.
#
#   tools/cross-arm64.sh            install, build, run every test
#   tools/cross-arm64.sh build      install and build only (build/arm64/archangel)
#   tools/cross-arm64.sh package    install, build and make the tarball an arm64 machine installs
#   tools/cross-arm64.sh -- ARGS    install, build, run ctest with ARGS (e.g. -R ChallengeDeterminism)
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$here"

sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"

# The host's own build tools and header-only packages, as for the native build, and the cross
# compiler, qemu and the arm64 builds of the libraries beside the host's (multiarch).
host=(crossbuild-essential-arm64 qemu-user qemu-user-binfmt)
target=(libexpat1-dev libboost-dev libiceoryx-posh-dev libiceoryx-hoofs-dev libiceoryx-introspection-dev
        libacl1-dev libgtest-dev libgmock-dev libbenchmark-dev libprotobuf-dev libfmt-dev)
if ! dpkg --print-foreign-architectures | grep -qx arm64; then
  echo "cross-arm64: adding the arm64 architecture to dpkg (multiarch)"
  $sudo dpkg --add-architecture arm64
fi
tools/setup.sh deps "${host[@]}" "${target[@]/%/:arm64}"

# The tests that start the `archangel` program (the command line's, the daemon's) exec an arm64
# binary: the kernel hands it to qemu when binfmt_misc knows the format. qemu-user-binfmt ships the
# entry; without systemd running it is registered here.
binfmt=/proc/sys/fs/binfmt_misc
if [ ! -e "$binfmt/qemu-aarch64" ]; then
  [ -e "$binfmt/register" ] || $sudo mount -t binfmt_misc binfmt_misc "$binfmt" 2>/dev/null || true
  if [ -e "$binfmt/register" ] && [ -r /usr/lib/binfmt.d/qemu-aarch64.conf ]; then
    $sudo sh -c "cat /usr/lib/binfmt.d/qemu-aarch64.conf > $binfmt/register" 2>/dev/null || true
  fi
fi
if [ -e "$binfmt/qemu-aarch64" ]; then
  echo "cross-arm64: arm64 programs run under qemu-aarch64 (binfmt_misc)"
else
  echo "cross-arm64: warning: binfmt_misc cannot run arm64 programs here (not root, or a container" \
       "without it): the test programs still run under qemu, the tests that start 'archangel' fail" >&2
fi

jobs=$(nproc 2>/dev/null || echo 2)
cmake --preset arm64 >/dev/null
cmake --build --preset arm64 -j "$jobs"

# The tests that start iox-roudi take it from PATH: the arm64 one, as on an arm64 control PC (the
# host's would share memory with an emulated program of another CPU). Debian's iceoryx package
# holds only programs, so it is not installed beside the host's: it is unpacked into the build
# tree, where the `arm64` test preset puts it first in PATH. Its libraries are the arm64 ones above.
roudi=build/arm64/iceoryx
want=$(apt-cache policy iceoryx:arm64 | awk '/Candidate:/ {print $2}')
if [ ! -x "$roudi/usr/bin/iox-roudi" ] || [ "$(cat "$roudi/version" 2>/dev/null)" != "$want" ]; then
  rm -rf "$roudi" && mkdir -p "$roudi"
  (cd "$roudi" && apt-get download -qq "iceoryx:arm64" && dpkg-deb -x iceoryx_*_arm64.deb . &&
   rm -f iceoryx_*_arm64.deb)
  echo "$want" > "$roudi/version"
fi
machine=$(readelf -h build/arm64/archangel | awk -F: '/Machine/ {sub(/^ +/, "", $2); print $2}')
echo "cross-arm64: built build/arm64/archangel for $machine"

# What an arm64 machine installs: `cmake --install` into /usr/local (bin/archangel and, beside it,
# share/archangel: the configurations, challenges, behaviours and systemd units naming the binary
# there) as one tarball, with the Debian packages the program needs there (those that hold the
# libraries it is linked with, and iceoryx for iox-roudi) in share/archangel/debian-packages.txt.
package() {
  local stage=build/arm64/package
  local version
  version=$(sed -n 's/^CMAKE_PROJECT_VERSION:STATIC=//p' build/arm64/CMakeCache.txt)
  rm -rf "$stage" && mkdir -p "$stage/root"
  DESTDIR="$here/$stage/root" cmake --install build/arm64 --prefix /usr/local >/dev/null
  local needed=() lib owner
  for lib in $(readelf -d build/arm64/archangel | sed -n 's/.*Shared library: \[\(.*\)\]$/\1/p'); do
    owner=$(dpkg -S "*/aarch64-linux-gnu/$lib" 2>/dev/null | sed -n 's/^\([^:]*\):arm64: .*/\1/p' | head -1)
    if [ -z "$owner" ]; then
      echo "cross-arm64: error: no arm64 package holds $lib, which build/arm64/archangel needs" >&2
      exit 1
    fi
    needed+=("$owner")
  done
  printf '%s\n' "${needed[@]}" iceoryx | sort -u > "$stage/root/usr/local/share/archangel/debian-packages.txt"
  local tarball="build/arm64/archangel-$version-arm64.tar.gz"
  tar -C "$stage/root" --owner=0 --group=0 -czf "$tarball" usr
  echo "cross-arm64: $tarball; on the arm64 machine (Debian 12):"
  echo "  sudo apt-get install $(paste -sd ' ' "$stage/root/usr/local/share/archangel/debian-packages.txt")"
  echo "  sudo tar -C / --no-overwrite-dir -xzf $(basename "$tarball")    # /usr/local/bin/archangel, /usr/local/share/archangel/"
  echo "  then docs/deployment.md from section 1's copy into /etc/archangel"
}

case "${1:-}" in
  build) exit 0 ;;
  package) package ;;
  --) shift; exec ctest --preset arm64 -j "$jobs" "$@" ;;
  "") exec ctest --preset arm64 -j "$jobs" ;;
  *) echo "usage: tools/cross-arm64.sh [build | package | -- CTEST_ARGS...]" >&2; exit 2 ;;
esac
