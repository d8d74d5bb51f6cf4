#!/usr/bin/env bash
# Sweep measurements for the README (no test asserts a time):
#   1. local throughput against worker count (40 short runs of scenes/loads.yaml);
#   2. the per-run overhead of the Slurm path against a plain local run (a single-node Slurm
#      started with tests/slurm/cluster.sh; skipped with a message if it cannot start);
#   3. the size on disk of a 1,000-run sweep with and without per-run time series;
#   4. gathering 10,000 runs.
# Usage: bench/sweep_bench.sh [build/elbowsim]
set -u
cd "$(dirname "$0")/.."
elbowsim=$(realpath "${1:-build/elbowsim}")
repo=$PWD
T=$(mktemp -d /tmp/elbow_sweep_bench.XXXXXX)
trap 'tests/slurm/cluster.sh stop "$T/cluster" >/dev/null 2>&1; rm -rf "$T"' EXIT
now() { date +%s.%N; }
dt() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.2f", b - a }'; }
design() { # name rows duration
  cat > "$T/$1.yaml" <<YAML
include: $repo/scenes/loads.yaml
experiment: {duration: $3}
output: {record_every: 10}
sweep:
  key: null
  values: null
  design: random
  count: $2
  seed: 1
  keys:
    experiment.loads.weight.weight_kg: {range: [0, 5]}
YAML
}
echo "machine: $(nproc) CPUs, load average $(cut -d' ' -f1-3 /proc/loadavg)"
design tp 40 1
echo "1. local throughput, 40 runs of 1 s simulated (1000 steps, a row every 10), no figures"
for j in 1 2 4; do
  t0=$(now); "$elbowsim" sweep "$T/tp.yaml" --quiet --no-plots --jobs $j --set "output.root=$T/j$j" >/dev/null; t1=$(now)
  echo "   --jobs $j: $(dt "$t0" "$t1") s wall, $(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.1f", 40 / (b - a) }') runs/s"
done
t0=$(now); for i in $(seq 1 10); do "$elbowsim" run scenes/loads.yaml --quiet --no-plots --set sweep=null --set experiment.duration=1 --set output.record_every=10 --set "output.root=$T/plain" --set output.name=r$i >/dev/null; done; t1=$(now)
plain=$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.3f", (b - a) / 10 }')
echo "   a plain 'elbowsim run' of the same scene, as a process: $plain s"
echo "2. the Slurm path (single node, 2 CPUs)"
if out=$(tests/slurm/cluster.sh start "$T/cluster" 2>&1); then
  eval "$out"; export PATH=$PATH:/usr/sbin
  for chunk in 1 10; do
    t0=$(now)
    "$elbowsim" sweep "$T/tp.yaml" --quiet --no-plots --slurm --submit --chunk $chunk --set "output.root=$T/s$chunk" >/dev/null
    while [ -n "$(squeue -h -o %i)" ]; do sleep 0.2; done
    t1=$(now)
    echo "   40 runs, $chunk per array task: $(dt "$t0" "$t1") s submit to done ($(awk -v a="$t0" -v b="$t1" -v p="$plain" 'BEGIN { printf "%.2f s per run on 2 CPUs; %.2f s more per run than a plain run", (b - a) / 40 * 2, (b - a) / 40 * 2 - p }'))"
  done
else echo "   skipped: Slurm did not start: $out"; fi
echo "3. size on disk of a 1,000-run sweep (4 s simulated per run, a CSV row every 10 steps)"
design sz 20 4
"$elbowsim" sweep "$T/sz.yaml" --quiet --no-plots --jobs 2 --set "output.root=$T/sz" >/dev/null
per=$(du -sk "$T/sz/sz" | cut -f1); csv=$(du -ck "$T"/sz/sz/run_*/timeseries.csv | tail -1 | cut -f1)
echo "   with time series: $(awk -v k="$per" 'BEGIN { printf "%.0f MB", k * 50 / 1024 }') (20 runs: $per kB)"
echo "   without (run folders without timeseries.csv): $(awk -v k="$per" -v c="$csv" 'BEGIN { printf "%.1f MB", (k - c) * 50 / 1024 }')"
echo "4. gathering 10,000 runs"
design g10k 10000 0.05
"$elbowsim" sweep "$T/g10k.yaml" --quiet --slurm --set "output.root=$T/g" >/dev/null # the design only
"$elbowsim" run "$T/g10k.yaml" --quiet --no-plots --sweep-index 0 --set "output.root=$T/g"
d="$T/g/g10k"
for f in $(tail -n +3 "$d/design.csv" | cut -d, -f2); do cp -r "$d/run_00000" "$d/$f"; rm -f "$d/$f/timeseries.csv"; done
t0=$(now); "$elbowsim" gather "$d" --quiet --no-plots; t1=$(now)
echo "   sweep.csv of 10,000 rows: $(dt "$t0" "$t1") s ($(wc -c < "$d/sweep.csv") bytes)"
t0=$(now); "$elbowsim" gather "$d" --quiet; t1=$(now)
echo "   with the figures and the tornado chart: $(dt "$t0" "$t1") s"
