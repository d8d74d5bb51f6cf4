#!/usr/bin/env bash
# Installs the Debian packages elbowsim needs (only those missing) and builds it in build/.
# Idempotent: a second run installs nothing and rebuilds only what changed.
# Usage: scripts/setup.sh [build-dir] [extra cmake args...]
set -euo pipefail
cd "$(dirname "$0")/.."

PACKAGES=(build-essential cmake pkg-config libode-dev libassimp-dev libfyaml-dev libpng-dev
          libosmesa6-dev libplplot-dev plplot-driver-cairo libnlopt-dev libgsl-dev libqhull-dev libhdf5-dev python3-h5py ffmpeg slurm-wlm munge
          python3-dev python3-numpy python3-pytest python3-matplotlib python3-pandas
          chromium valgrind)  # chromium: tests/test_report.sh opens report.html in a real headless browser;
                              # valgrind: test_valgrind, fuzz_replay_valgrind (assimp is not instrumented for ASan)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "elbowsim setup: installing ${missing[*]}"
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  export DEBIAN_FRONTEND=noninteractive
  # apt may be locked by another apt (an unattended upgrade) for a moment: retry
  for attempt in 1 2 3 4 5; do
    if $SUDO apt-get update -qq && $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"; then
      break
    fi
    [ "$attempt" -eq 5 ] && { echo "elbowsim setup: apt-get failed" >&2; exit 1; }
    sleep 5
  done
fi

BUILD_DIR="${1:-build}"
shift || true
cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=RelWithDebInfo "$@" >/dev/null
cmake --build "$BUILD_DIR" -j"$(nproc)"
