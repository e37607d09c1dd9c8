#!/usr/bin/env bash
# Archangel RT set-up: installs every Debian package the project needs (and nothing from
# anywhere else), then configures, builds and runs one of two jobs. Idempotent: packages
# already present are skipped, the build is incremental.
#
#   tools/setup.sh demo   install, build (Release) and run the main job
#   tools/setup.sh test   install, build (Release, fuzzers, ThreadSanitizer) and run every test
#   tools/setup.sh deps [PKG...]   install only (and these packages too; `name:arm64` for another CPU's)
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$here"

packages=(
  build-essential cmake ninja-build pkg-config git
  libexpat1-dev libeigen3-dev libboost-dev
  libiceoryx-posh-dev libiceoryx-hoofs-dev libiceoryx-introspection-dev iceoryx libacl1-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  protobuf-compiler libprotobuf-dev
  libcli11-dev libfmt-dev nlohmann-json3-dev
  libxml2-utils clang libclang-rt-14-dev rt-tests
)

install_packages() {
  local missing=()
  for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if [ ${#missing[@]} -eq 0 ]; then
    echo "setup: all ${#packages[@]} Debian packages present"
    return
  fi
  echo "setup: installing ${missing[*]}"
  local sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -qq
  $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
}

jobs=$(nproc 2>/dev/null || echo 2)

case "${1:-}" in
  deps)
    shift
    packages+=("$@")
    install_packages ;;
  demo)
    install_packages
    cmake --preset release >/dev/null
    cmake --build --preset release -j "$jobs"
    shift
    exec tools/demo.sh "$@" ;;
  test)
    install_packages
    cmake --preset release >/dev/null
    cmake --build --preset release -j "$jobs"
    ctest --preset release -j "$jobs"
    cmake --preset fuzz >/dev/null
    cmake --build --preset fuzz -j "$jobs"
    ctest --preset fuzz
    # The threads' tests again under ThreadSanitizer (only those binaries are built): the runtime's,
    # the shared memory's, and the daemon's (with its vision, control, sender and main threads, and
    # the processes beside it), with tests/tsan.supp for iceoryx's own libraries.
    cmake --preset tsan >/dev/null
    cmake --build --preset tsan -j "$jobs" --target rt_stress_tests rt_runtime_tests no_alloc_tests shm_tests \
      daemon_tests daemon_alloc_tests archangel
    ctest --preset tsan -j "$jobs" -L threads
    # Built for this CPU (FMA, AVX-512 where it has them), the engine, motion and simulator decide as
    # the release build does: the golden command streams and a recording's replay, bit for bit.
    cmake --preset native >/dev/null
    cmake --build --preset native -j "$jobs" --target challenge_tests
    ctest --preset native -R '^ChallengeDeterminism[.]' ;;
  *)
    echo "usage: tools/setup.sh demo|test|deps" >&2
    exit 2 ;;
esac
