#!/usr/bin/env bash
# elbowsim against MuJoCo 2.2.2 on the same nine-muscle elbow (issue 16).
#
#   bench/vs_mujoco.sh [--rounds N] [--steps N] [--no-callgrind] [--build DIR] [-- elbow_step_rate args]
#
# Builds the MuJoCo harness in bench/mujoco/ (bench.c + the MJCF; Debian's libmujoco-dev) into a
# scratch folder and elbowsim's bench/step_rate.c (target elbow_step_rate in the build folder,
# default build/), then runs both alternately, ROUNDS times (default 3; the order flips every
# round), each for STEPS steps (default 1,000,000 = 1000 s simulated at 1 ms):
#   MuJoCo    ./bench zero STEPS       elbow.xml, nine muscles, all controls 0
#   elbowsim  elbow_step_rate --steps STEPS [args]   scenes/elbow.yaml, nine linear-hill muscles
#             (driven by their neurons, no stimulus), as `elbowsim run` steps between recorded rows
# and prints the median steps/s of each and their ratio. Then (unless --no-callgrind) the
# instructions per step under callgrind, for each program the difference of two runs of
# different lengths (20,000 and 70,000 steps) divided by the 50,000 extra steps, so model loading
# cancels out; these do not depend on the machine's load.
# Arguments after -- go to elbow_step_rate, e.g. `-- --set experiment.initial.flexion_deg=0` for
# MuJoCo's initial pose (elbow extended) or `-- --eager` to compute energies every step.
set -euo pipefail
cd "$(dirname "$0")/.."
ROUNDS=3
STEPS=1000000
CALLGRIND=1
BUILD=build
EXTRA=()
while [ $# -gt 0 ]; do
  case "$1" in
    --rounds) ROUNDS="$2"; shift 2 ;;
    --steps) STEPS="$2"; shift 2 ;;
    --no-callgrind) CALLGRIND=0; shift ;;
    --build) BUILD="$2"; shift 2 ;;
    --) shift; EXTRA=("$@"); break ;;
    *) echo "usage: $0 [--rounds N] [--steps N] [--no-callgrind] [--build DIR] [-- elbow_step_rate args]" >&2; exit 2 ;;
  esac
done
if [ ! -e /usr/include/mujoco/mujoco.h ]; then
  echo "vs_mujoco.sh: MuJoCo is not installed (Debian: apt-get install libmujoco-dev)" >&2
  exit 1
fi
scratch=$(mktemp -d /tmp/elbow_vs_mujoco.XXXXXX)
trap 'rm -rf "$scratch"' EXIT
cp bench/mujoco/bench.c bench/mujoco/Makefile bench/mujoco/*.xml "$scratch/"
make -s -C "$scratch" bench >/dev/null
[ -d "$BUILD" ] || cmake -S . -B "$BUILD" -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build "$BUILD" -j2 --target elbow_step_rate >/dev/null
ours="$(cd "$BUILD" && pwd)/bench/elbow_step_rate"
scene="$(pwd)/scenes/elbow.yaml"

run_mujoco() { (cd "$scratch" && ./bench zero "$1") | sed -n 's/^steps_per_s=\([0-9.]*\) .*/\1/p'; }
run_ours() { "$ours" --steps "$1" "$scene" "${EXTRA[@]}" | sed -n 's/.*steps_per_s=\([0-9.]*\) .*/\1/p'; }
median() { sort -g | awk '{a[NR]=$1} END {if (NR%2) print a[(NR+1)/2]; else print (a[NR/2]+a[NR/2+1])/2}'; }

echo "# elbowsim vs MuJoCo 2.2.2, nine muscles: $ROUNDS rounds of $STEPS steps, alternating; $(nproc) CPUs, load average $(cut -d' ' -f1-3 /proc/loadavg)"
: > "$scratch/mj.txt"
: > "$scratch/ours.txt"
for r in $(seq 1 "$ROUNDS"); do
  if [ $((r % 2)) -eq 1 ]; then
    m=$(run_mujoco "$STEPS"); o=$(run_ours "$STEPS")
  else
    o=$(run_ours "$STEPS"); m=$(run_mujoco "$STEPS")
  fi
  echo "$m" >> "$scratch/mj.txt"
  echo "$o" >> "$scratch/ours.txt"
  printf 'round %d: MuJoCo %s steps/s, elbowsim %s steps/s, ratio %.3f\n' "$r" "$m" "$o" "$(echo "$o / $m" | bc -l)"
done
mj_med=$(median < "$scratch/mj.txt")
our_med=$(median < "$scratch/ours.txt")
printf 'median: MuJoCo %.0f steps/s, elbowsim %.0f steps/s, ratio elbowsim/MuJoCo %.3f\n' "$mj_med" "$our_med" \
  "$(echo "$our_med / $mj_med" | bc -l)"
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"

if [ "$CALLGRIND" = 1 ]; then
  if ! command -v valgrind >/dev/null; then echo "vs_mujoco.sh: no valgrind, instructions skipped" >&2; exit 0; fi
  ir() { # total instructions of a command under callgrind
    valgrind --tool=callgrind --callgrind-out-file=/dev/null "$@" 2>&1 >/dev/null | sed -n 's/.*Collected : \([0-9]*\).*/\1/p'
  }
  n1=20000; n2=70000
  mj1=$(cd "$scratch" && ir ./bench zero $n1); mj2=$(cd "$scratch" && ir ./bench zero $n2)
  o1=$(ir "$ours" --steps $n1 "$scene" "${EXTRA[@]}"); o2=$(ir "$ours" --steps $n2 "$scene" "${EXTRA[@]}")
  mj_ips=$(( (mj2 - mj1) / (n2 - n1) )); our_ips=$(( (o2 - o1) / (n2 - n1) ))
  printf 'instructions per step (callgrind): MuJoCo %d, elbowsim %d, ratio MuJoCo/elbowsim %.3f\n' "$mj_ips" "$our_ips" \
    "$(echo "$mj_ips / $our_ips" | bc -l)"
fi
