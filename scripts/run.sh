#!/usr/bin/env bash
# The main job: install what is missing, build, and run the default scene (the paper's
# impulse over the biceps). Outputs go to out/<scene>/; the last lines say where.
# Usage: scripts/run.sh [scene.yaml] [elbowsim run options, e.g. --frames --set key=value]
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh build
scene="${1:-scenes/biceps_impulse.yaml}"
shift || true
exec build/elbowsim run "$scene" --force "$@"
