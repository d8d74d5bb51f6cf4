#!/usr/bin/env bash
# Frames written at 640x480 (issue 16, item 3), as a process: `elbowsim run scenes/elbow.yaml
# --frames` for 4 s at render.fps 150 (600 PNG frames, the scene's defaults otherwise:
# antialias 2, pose framing), frames/s = 600 / run_wall_s of metadata.yaml, and the process's
# CPU time per frame (user + sys, every thread: drawing and the PNG writers). With a second
# renderer module (elbowsim-render.so of another build, e.g. one from before a change), the
# two are run alternately, round by round, with the same executable (ELBOW_RENDER_MODULE), so
# that the machine's load hits both alike. The load average is printed with every round.
# Usage: bench/frames_ab.sh [-n ROUNDS] ELBOWSIM [MODULE_A.so [MODULE_B.so]]
# Run from the repository root.
set -u
rounds=5
while [ $# -gt 0 ]; do
  case "$1" in
    -n) rounds=$2; shift 2 ;;
    *) break ;;
  esac
done
[ $# -ge 1 ] || { echo "usage: bench/frames_ab.sh [-n ROUNDS] ELBOWSIM [MODULE_A.so [MODULE_B.so]]" >&2; exit 2; }
exe=$1
shift
mods=("$@")
[ ${#mods[@]} -ge 1 ] || mods=("")
out=$(mktemp -d /tmp/elbow_frames_ab.XXXXXX)
trap 'rm -rf "$out"' EXIT
frames=600
printf '| round | load (1 min) | module | frames/s written | CPU ms per frame |\n|---|---:|---|---:|---:|\n'
declare -A fps_all
for ((r = 1; r <= rounds; r++)); do
  for ((i = 0; i < ${#mods[@]}; i++)); do
    mod=${mods[$i]}
    load=$(cut -d' ' -f1 /proc/loadavg)
    rm -rf "$out/r"
    if [ -n "$mod" ]; then export ELBOW_RENDER_MODULE=$mod; else unset ELBOW_RENDER_MODULE; fi
    cpu=$( { /usr/bin/time -f '%U %S' "$exe" run scenes/elbow.yaml --frames --quiet --no-plots --no-report \
             --set experiment.duration=4 --set render.fps=150 --set output.root="$out" --set output.name=r \
             >/dev/null 2>"$out/err"; } 2>&1; tail -n 1 "$out/err")
    wall=$(awk '/^run_wall_s:/ {print $2}' "$out/r/metadata.yaml" 2>/dev/null)
    [ -n "$wall" ] || { echo "run failed:"; cat "$out/err"; exit 1; }
    n=$(ls "$out/r/frames" | wc -l)
    [ "$n" -eq "$frames" ] || { echo "expected $frames frames, got $n"; exit 1; }
    fps=$(awk -v w="$wall" -v n="$n" 'BEGIN {printf "%.0f", n / w}')
    ms=$(echo "$cpu" | awk -v n="$n" '{printf "%.2f", 1e3 * ($1 + $2) / n}')
    printf '| %d | %s | %s | %s | %s |\n' "$r" "$load" "${mod:-default}" "$fps" "$ms"
    fps_all[$i]="${fps_all[$i]:-} $fps"
  done
done
for ((i = 0; i < ${#mods[@]}; i++)); do
  med=$(echo ${fps_all[$i]} | tr ' ' '\n' | sort -n | awk '{a[NR] = $1} END {print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2}')
  echo "median frames/s written, ${mods[$i]:-default}: $med (rounds:${fps_all[$i]})"
done
