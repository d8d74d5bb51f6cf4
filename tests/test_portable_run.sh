#!/usr/bin/env bash
# A run folder can be moved and shared (issue 17): its scene.resolved.yaml names the meshes
# relative to itself (copies in meshes/), so a folder made from a scratch copy of the project,
# moved elsewhere after the project copy is deleted, re-runs from its resolved scene bit for
# bit, from any working directory.
set -u
elbowsim=$(realpath "$1")
src=$(cd "$(dirname "$0")/.." && pwd)
root=$(mktemp -d /tmp/elbow_portable.XXXXXX)
trap 'rm -rf "$root"' EXIT
fail=0; n=0
ok() { n=$((n + 1)); echo "ok   $1"; }
bad() { n=$((n + 1)); fail=$((fail + 1)); echo "FAIL $1"; }
mkdir -p "$root/project" "$root/elsewhere/deeper" "$root/cwd"
cp -r "$src/scenes" "$src/meshes" "$root/project/"
(cd "$root/project" && "$elbowsim" run scenes/biceps_impulse.yaml --quiet --no-plots --no-report \
   --set experiment.duration=1 --set output.record_every=1) || bad "the first run failed"
run="$root/project/out/biceps_impulse"
grep -E '^ *mesh: ' "$run/scene.resolved.yaml" | grep -qv '"meshes/' && bad "a mesh path is not relative: $(grep 'mesh:' "$run/scene.resolved.yaml" | head -2)" \
  || ok "every mesh in scene.resolved.yaml is named meshes/<body>.<ext>, relative to it"
for b in humerus ulna radius hand; do
  cmp -s "$run/meshes/$b.obj" "$src/meshes/$b.obj" || bad "meshes/$b.obj is not a copy of the shipped mesh"
done
mv "$run" "$root/elsewhere/deeper/shared_run"
rm -rf "$root/project"   # the original meshes are gone
moved="$root/elsewhere/deeper/shared_run"
(cd "$root/cwd" && "$elbowsim" run "$moved/scene.resolved.yaml" --quiet --no-plots --no-report \
   --set "output.root=$root/again") 2>"$root/err" || bad "the moved resolved scene does not run: $(cat "$root/err")"
cmp -s "$moved/timeseries.csv" "$root/again/biceps_impulse/timeseries.csv" \
  && ok "the moved folder's resolved scene reproduces its run bit for bit (original project deleted)" \
  || bad "the re-run of the moved folder differs (or failed)"
strip() { tail -n +2 "$1" | grep -v '^  root: '; }   # the source comment and the --set output.root differ
diff <(strip "$moved/scene.resolved.yaml") <(strip "$root/again/biceps_impulse/scene.resolved.yaml") >/dev/null \
  && ok "and writes the same resolved scene (but its source comment and output.root)" || bad "the re-run's resolved scene differs"
(cd "$root/cwd" && "$elbowsim" check "$moved/scene.resolved.yaml" --quiet) && ok "check accepts the moved resolved scene" \
  || bad "check refuses the moved resolved scene"
echo "$n checks, $fail failed"
[ $fail -eq 0 ]
