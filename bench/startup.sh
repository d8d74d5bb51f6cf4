#!/usr/bin/env bash
# Start-up of elbowsim as a process (issue 16): `elbowsim --version`, `elbowsim check` on the
# default scene and a 1 s run (no figures), each repeated; wall-clock medians in ms. With a
# second executable (e.g. an older build), both are timed alternately, round by round, so that
# the machine's load hits both alike. With --callgrind, also the instruction count of one
# `check` of each (valgrind; independent of the load).
# Usage: bench/startup.sh [-n ROUNDS] [--callgrind] ELBOWSIM [OTHER_ELBOWSIM]
# Run from the repository root.
set -u
rounds=15
cg=0
while [ $# -gt 0 ]; do
  case "$1" in
    -n) rounds=$2; shift 2 ;;
    --callgrind) cg=1; shift ;;
    *) break ;;
  esac
done
exes=("$@")
[ ${#exes[@]} -ge 1 ] || { echo "usage: bench/startup.sh [-n ROUNDS] [--callgrind] ELBOWSIM [OTHER]" >&2; exit 2; }
out=$(mktemp -d /tmp/elbow_startup.XXXXXX)
trap 'rm -rf "$out"' EXIT
now_ms() { date +%s%N; }
cases=("version" "check" "run1s")
run_case() { # exe case
  case "$2" in
    version) "$1" --version ;;
    check) "$1" check scenes/elbow.yaml ;;
    run1s) "$1" run scenes/elbow.yaml --quiet --no-plots --force --set experiment.duration=1 \
             --set output.root="$out" --set output.name=r ;;
  esac >/dev/null 2>&1
}
declare -A T
for ((r = 0; r < rounds; r++)); do
  for e in "${!exes[@]}"; do
    for c in "${cases[@]}"; do
      t0=$(now_ms); run_case "${exes[$e]}" "$c"; t1=$(now_ms)
      T[$e,$c]+="$(( (t1 - t0) / 1000 )) "
    done
  done
done
median() { tr ' ' '\n' | grep -v '^$' | sort -n | awk '{a[NR]=$1} END {m=(NR%2)?a[(NR+1)/2]:(a[NR/2]+a[NR/2+1])/2; printf "%.1f", m/1000}'; }
echo "load average: $(cut -d' ' -f1-3 /proc/loadavg); $(nproc) cores; $rounds rounds"
printf "%-28s" "case (median ms)"; for e in "${!exes[@]}"; do printf " %14s" "exe$e"; done; echo
for c in "${cases[@]}"; do
  printf "%-28s" "$c"
  for e in "${!exes[@]}"; do printf " %14s" "$(echo "${T[$e,$c]}" | median)"; done
  echo
done
for e in "${!exes[@]}"; do echo "exe$e = ${exes[$e]}"; done
if [ $cg = 1 ]; then
  for e in "${!exes[@]}"; do
    n=$(valgrind --tool=callgrind --callgrind-out-file=/dev/null "${exes[$e]}" check scenes/elbow.yaml 2>&1 >/dev/null |
        sed -n 's/.*Collected : \([0-9]*\).*/\1/p')
    echo "exe$e check: $n instructions (callgrind)"
  done
fi
