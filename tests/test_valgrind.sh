#!/usr/bin/env bash
# valgrind memcheck of elbowsim: a full default run (scenes/biceps_impulse.yaml, shortened to
# 0.5 s of simulated time: meshes, mass properties, muscles, neurons, CSV, metadata, plots)
# and error paths (check of scenes with an unknown key, a YAML syntax error, broken meshes).
# Fails on any memcheck error and on definitely/indirectly lost memory; "still reachable"
# blocks are not errors.
#
#   tests/test_valgrind.sh [path/to/elbowsim]      (default build/elbowsim; run from anywhere)
#
# tests/valgrind.supp suppresses leaks inside third-party libraries only (fontconfig, reached
# through PLplot's cairo driver), each explained there; never our code.
# Registered in CTest (label "slow") by tests/fuzz/CMakeLists.txt when valgrind is found.
set -uo pipefail
cd "$(dirname "$0")/.."
ELBOWSIM="${1:-build/elbowsim}"
if ! command -v valgrind >/dev/null 2>&1; then
  echo "test_valgrind: valgrind not installed, skipped"
  exit 0
fi
if [ ! -x "$ELBOWSIM" ]; then
  echo "test_valgrind: $ELBOWSIM not found (build first)" >&2
  exit 1
fi

TMP="$(mktemp -d /tmp/elbow-valgrind.XXXXXX)"
trap 'rm -rf "$TMP"' EXIT
VG=(valgrind --tool=memcheck --error-exitcode=99 --leak-check=full
    --errors-for-leak-kinds=definite,indirect --show-leak-kinds=definite,indirect
    --track-origins=yes --num-callers=30)
[ -f tests/valgrind.supp ] && VG+=(--suppressions=tests/valgrind.supp)
fail=0

# memcheck <label> <expected elbowsim exit code> <elbowsim args...>
memcheck() {
  local label="$1" expect="$2"
  shift 2
  local log="$TMP/$label.log"
  "${VG[@]}" --log-file="$log" "$ELBOWSIM" "$@" >"$TMP/$label.out" 2>&1
  local rc=$?
  local errors lost indirect
  errors=$(sed -n 's/.*ERROR SUMMARY: \([0-9,]*\) errors.*/\1/p' "$log" | tail -1)
  lost=$(sed -n 's/.*definitely lost: \([0-9,]*\) bytes.*/\1/p' "$log" | tail -1)
  indirect=$(sed -n 's/.*indirectly lost: \([0-9,]*\) bytes.*/\1/p' "$log" | tail -1)
  echo "test_valgrind: $label: exit $rc, ${errors:-?} errors, definitely lost ${lost:-0} bytes, indirectly lost ${indirect:-0} bytes"
  if [ "$rc" -eq 99 ]; then
    echo "test_valgrind: $label: memcheck found errors:" >&2
    cat "$log" >&2
    fail=1
  elif [ "$rc" -ne "$expect" ]; then
    echo "test_valgrind: $label: elbowsim exited $rc, expected $expect:" >&2
    cat "$TMP/$label.out" "$log" >&2
    fail=1
  fi
}

memcheck run 0 run scenes/biceps_impulse.yaml --set experiment.duration=0.5 --set "output.root=$TMP/out" --quiet
memcheck check_unknown_key 3 check tests/bad/unknown_key.yaml
# a YAML syntax error: libfyaml's collected diagnostics must be freed (see stree.c parser_free)
memcheck check_syntax_error 3 check tests/bad/syntax.yaml
# mesh error paths: assimp rejects the file / finds no meshes / the mesh is open (every
# aiScene must be released; the fuzzers' LeakSanitizer cannot see leaks inside assimp)
memcheck check_garbage_mesh 4 check tests/bad/garbage_mesh.yaml
memcheck check_empty_mesh 4 check tests/bad/empty_mesh.yaml
memcheck check_open_mesh 4 check tests/bad/open_mesh.yaml

[ "$fail" -eq 0 ] && echo "test_valgrind: ok"
exit "$fail"
