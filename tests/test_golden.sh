#!/usr/bin/env bash
# CHANGE DETECTOR, not a physics test (as Box2D's determinism hashes): runs every shipped
# scene and compares the SHA-256 of each CSV it writes with tests/golden/trajectories.sha256.
# (scenes/*.yaml and scenes/paper_geometry/*.yaml.) A difference means the trajectory of a shipped scene changed by at least one bit. That is
# fine when it is intended (a documented physics fix): regenerate the file with
#   tests/test_golden.sh build/elbowsim --update
# and say in the commit message what changed and why. The physics itself is checked by the
# other tests; this one only makes every change visible.
set -u
elbowsim="$1"
update="${2:-}"
cd "$(dirname "$0")/.."
golden=tests/golden/trajectories.sha256
root=$(mktemp -d /tmp/elbow_golden.XXXXXX)
trap 'rm -rf "$root"' EXIT
for s in scenes/*.yaml scenes/paper_geometry/*.yaml; do
  if ! "$elbowsim" run "$s" --quiet --no-plots --set "output.root=$root" >"$root/log" 2>&1; then
    echo "FAIL $s did not run:"; cat "$root/log"; exit 1
  fi
done
(cd "$root" && find . -name '*.csv' -print | LC_ALL=C sort | xargs sha256sum) > "$root/now.sha256"
if [ "$update" = "--update" ]; then
  cp "$root/now.sha256" "$golden"
  echo "updated $golden ($(wc -l < "$golden") files)"
  exit 0
fi
if diff -u "$golden" "$root/now.sha256"; then
  echo "ok   $(wc -l < "$golden") CSV files of the shipped scenes are bit-identical to $golden"
else
  echo "FAIL the trajectories above changed (change detector: regenerate with --update if intended)"
  exit 1
fi
