#!/usr/bin/env bash
# Regenerates the figures embedded in the README (docs/images/) from the shipped scenes.
# Usage: scripts/make_docs.sh   (builds first; takes about half a minute)
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh build >/dev/null
out=$(mktemp -d /tmp/elbow_docs.XXXXXX)
trap 'rm -rf "$out"' EXIT
img=docs/images
mkdir -p "$img"
run() { build/elbowsim run "$@" --quiet --force --set "output.root=$out"; }
run scenes/biceps_impulse.yaml --frames --set render.fps=2
run scenes/biceps_impulse_gravity.yaml
run scenes/pronation.yaml --frames --set render.fps=1 --set render.view=front
run scenes/combined.yaml
run scenes/loads.yaml
run scenes/loads_passive.yaml
for f in muscle_tension muscle_length forearm_angle joint_angles residuals; do
  cp "$out/biceps_impulse/$f.png" "$img/biceps_$f.png"
done
cp "$out/biceps_impulse_gravity/forearm_angle.png" "$img/biceps_gravity_forearm_angle.png"
cp "$out/biceps_impulse_gravity/muscle_tension.png" "$img/biceps_gravity_muscle_tension.png"
for f in muscle_tension muscle_length joint_angles; do cp "$out/pronation/$f.png" "$img/pronation_$f.png"; done
cp "$out/combined/joint_angles.png" "$img/combined_joint_angles.png"
cp "$out/combined/muscle_tension.png" "$img/combined_muscle_tension.png"
cp "$out/loads/sweep_angle.png" "$img/loads_sweep_angle.png"
cp "$out/loads/sweep_tension.png" "$img/loads_sweep_tension.png"
cp "$out/loads_passive/sweep_angle.png" "$img/loads_passive_sweep_angle.png"
cp "$out/loads/sweep.csv" "$img/loads_sweep.csv"
cp "$out/loads_passive/sweep.csv" "$img/loads_passive_sweep.csv"
# three frames of the biceps experiment: start, holding (t = 3 s), back at rest (t = 11.5 s)
cp "$out/biceps_impulse/frames/frame_000001.png" "$img/biceps_frame_t0.png"
cp "$out/biceps_impulse/frames/frame_000007.png" "$img/biceps_frame_t3.png"
cp "$out/biceps_impulse/frames/frame_000024.png" "$img/biceps_frame_t11.5.png"
cp "$out/pronation/frames/frame_000004.png" "$img/pronation_frame_t3.png"
echo "docs/images regenerated from $(git rev-parse --short HEAD 2>/dev/null || echo 'this tree')"
