#!/usr/bin/env bash
# Every shell example of the README works, in order, pasted as written (issue 17). The
# ```sh blocks are extracted from README.md (a line ending in '\' continues on the next) and
# each command runs from the repository root in one bash (as pasted into one terminal: an
# export or cd carries over), exit status 0 required, in a scratch
# copy of the repository: an overlay mount in a private mount namespace over this worktree
# (unshare -m; as a user, unshare -rm), so that scripts/run.sh, the build and out/ are written
# to a scratch upper layer at the same path, and nothing in the worktree changes. HOME is a
# scratch folder (~/.local, ~/elbow-venv). No network is used by any example.
# Skipped, each for the reason printed: scripts/test.sh (it is this test suite: it would run
# itself) and GNU parallel examples when parallel is not installed (not a dependency).
set -u
src=$(cd "$(dirname "$0")/.." && pwd)
scratch=$(mktemp -d /tmp/elbow_readme.XXXXXX)
trap 'rm -rf "$scratch"' EXIT
mkdir -p "$scratch/upper" "$scratch/work" "$scratch/home"
# the commands, one per line (continuations joined)
awk '/^```sh$/{f=1; next} /^```/{f=0} f' "$src/README.md" | sed 's/[[:space:]]*#.*$//' | grep -v '^[[:space:]]*$' |
  awk '{ if (sub(/\\$/, "")) { buf = buf $0 " "; next } print buf $0; buf = "" }' > "$scratch/commands"
echo "$(wc -l < "$scratch/commands") commands in the README's sh blocks"
cat > "$scratch/inner.sh" <<'INNER'
set -u
scratch="$1"; src="$2"; mode="${3:-overlay}"
if [ "$mode" = overlay ]; then
  mount -t overlay overlay -o "lowerdir=$src,upperdir=$scratch/upper,workdir=$scratch/work" "$src" 2>/dev/null || exit 90
  : > "$scratch/mounted"
  # out/ starts empty, as in a fresh clone (run folders already in the worktree would sit in
  # the overlay's lower layer, where a directory cannot be renamed over)
  rm -rf "$src/out" && mkdir -p "$src/out" || exit 91
  cd "$src" || exit 91
else
  cd "$scratch/copy" || exit 91 # a plain copy of the tracked files: the README's scripts/run.sh builds it
fi
export HOME="$scratch/home"
fail=0; n=0
while IFS= read -r cmd; do
  case "$cmd" in
    scripts/test.sh*) echo "skip \$ $cmd   (this is the test suite: it would run itself)"; continue ;;
    parallel\ *) command -v parallel >/dev/null || { echo "skip \$ $cmd   (GNU parallel is not installed; not an elbowsim dependency)"; continue; } ;;
  esac
  n=$((n + 1))
  # in this one shell, as pasted into a terminal: exports and cd carry over to later commands
  if eval "$cmd" </dev/null >"$scratch/out" 2>&1; then echo "ok   \$ $cmd"
  else rc=$?; fail=$((fail + 1)); echo "FAIL \$ $cmd   (exit $rc)"; tail -5 "$scratch/out" | sed 's/^/     /'; fi
done < "$scratch/commands"
echo "$n commands run, $fail failed"
[ $fail -eq 0 ]
INNER
if [ "$(id -u)" = 0 ]; then unshare -m bash "$scratch/inner.sh" "$scratch" "$src" 2>/dev/null; rc=$?
else unshare -rm bash "$scratch/inner.sh" "$scratch" "$src" 2>/dev/null; rc=$?; fi
if [ ! -e "$scratch/mounted" ]; then
  # no private mount namespace here (a container without the privilege): a plain copy of the
  # tracked files instead, built from scratch by the README's own scripts/run.sh
  echo "note: no overlay mount possible (unshare -m / mount -t overlay refused); running the examples in a plain copy"
  mkdir -p "$scratch/copy"
  (cd "$src" && git ls-files -z | tar --null -T - -cf -) | (cd "$scratch/copy" && tar -xf -) || { echo "FAIL could not copy the repository"; exit 1; }
  bash "$scratch/inner.sh" "$scratch" "$src" copy; rc=$?
fi
exit $rc
