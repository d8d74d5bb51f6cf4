#!/usr/bin/env bash
# Instructions per step against the number of muscles (issue 16 item 5), under callgrind, so
# independent of the machine's load: N = 9, 100, 1000 copies of
#   mix          the nine muscles of scenes/elbow.yaml, cyclic (2-4 points, 7 of 9 wrapped)
#   three-point  biceps_ulna (origin, via point, insertion; no wrap)
#   wrapped      triceps (four points and a cylinder wrap)
# with forces scaled so the arm moves about as with the nine muscles. Prints instructions per
# step for each N and the slope (instructions per muscle per step) of a least-squares line.
#   bench/growth_callgrind.sh [BUILD_DIR]     (default build)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD="${1:-build}"
cmake --build "$BUILD" -j2 --target elbow_step_rate >/dev/null
exe="$BUILD/bench/elbow_step_rate"
steps=2000
ips() { # instructions per step of the step loop alone
  valgrind --tool=callgrind --toggle-collect=step_loop --callgrind-out-file=/dev/null "$exe" --steps $steps "$@" 2>&1 >/dev/null |
    sed -n 's/.*Collected : \([0-9]*\).*/\1/p' | awk -v n=$steps '{printf "%.0f", $1 / n}'
}
for series in mix three-point wrapped; do
  case $series in
    mix) extra=() ;;
    three-point) extra=(--copies-of biceps_ulna) ;;
    wrapped) extra=(--copies-of triceps) ;;
  esac
  line="$series:"
  xs=(); ys=()
  for n in 9 100 1000; do
    y=$(ips --muscles $n "${extra[@]}")
    line="$line N=$n $y instr/step;"
    xs+=($n); ys+=($y)
  done
  slope=$(printf '%s %s\n' "${xs[0]}" "${ys[0]}" "${xs[1]}" "${ys[1]}" "${xs[2]}" "${ys[2]}" |
    awk '{sx+=$1; sy+=$2; sxx+=$1*$1; sxy+=$1*$2; n++} END {b=(n*sxy-sx*sy)/(n*sxx-sx*sx); a=(sy-b*sx)/n; printf "%.0f instr/muscle/step (intercept %.0f)", b, a}')
  echo "$line slope $slope"
done
