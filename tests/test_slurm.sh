#!/usr/bin/env bash
# Sweeps on a real Slurm: a single-node cluster (tests/slurm/cluster.sh: its own munge,
# slurmctld and slurmd, 2 CPUs) started here and stopped at the end. A 20-row design is
# submitted as a job array, waited for (bounded), gathered, and compared bit for bit with the
# local backend's table; a task killed mid-run (SIGKILL) shows as failed and reruns on
# resubmit. When Slurm cannot start the test FAILS and says why (never a silent skip).
set -u
elbowsim="$(realpath "$1")"
cd "$(dirname "$0")/.."
repo=$PWD
root=$(mktemp -d /tmp/elbow_slurm.XXXXXX)
cluster="$root/cluster"
cleanup() { tests/slurm/cluster.sh stop "$cluster"; rm -rf "$root"; }
trap cleanup EXIT
fail=0; n=0
ok() { n=$((n + 1)); echo "ok   $1"; }
bad() { n=$((n + 1)); fail=$((fail + 1)); echo "FAIL $1"; }
PATH=$PATH:/usr/sbin
if ! out=$(tests/slurm/cluster.sh start "$cluster" 2>&1); then
  echo "FAIL cannot start a single-node Slurm for this test: $out"
  echo "     (needs slurm-wlm and munge: scripts/setup.sh installs them)"
  exit 1
fi
eval "$out" # export SLURM_CONF=...
ok "single-node Slurm up: $(sinfo -h -o '%P %D node(s) %c CPUs %T' | head -1)"

# wait (bounded) until no job of ours is queued or running
wait_jobs() {
  local t0=$SECONDS
  while [ -n "$(squeue -h -o %i 2>/dev/null)" ]; do
    [ $((SECONDS - t0)) -gt "$1" ] && return 1
    sleep 0.5
  done
  return 0
}
cat > "$root/design.yaml" <<YAML
include: $repo/scenes/loads.yaml
experiment: {duration: 0.2}
output: {record_every: 10}
sweep:
  key: null
  values: null
  design: grid
  keys:
    experiment.loads.weight.weight_kg: [0, 0.5, 1, 2, 5]
    experiment.initial.flexion_deg: [45, 70, 90, 110]
YAML
# 1. the local backend's table
"$elbowsim" sweep "$root/design.yaml" --quiet --no-plots --jobs 2 --set "output.root=$root/local" || bad "local sweep failed"
# 2. the same design as a Slurm job array (2 rows per task, at most 2 tasks at once)
t0=$(date +%s.%N)
out=$("$elbowsim" sweep "$root/design.yaml" --no-plots --slurm --submit --chunk 2 --max-parallel 2 \
      --slurm-opts "--partition=debug --time=00:10:00" --set "output.root=$root/slurm" 2>&1); rc=$?
[ "$rc" = 0 ] && [[ "$out" == *"submitted Slurm job"*"20 rows"* ]] && ok "submitted: $(echo "$out" | grep submitted | cut -c1-100)" || bad "submit: rc $rc: $out"
wait_jobs 300 && ok "the array finished within 300 s" || bad "the array did not finish in 300 s: $(squeue)"
t1=$(date +%s.%N)
st=$("$elbowsim" sweep-status "$root/slurm/design")
[[ "$st" == *"20 runs: 20 done, 0 failed, 0 running, 0 missing"* ]] && ok "sweep-status: $(echo "$st" | head -1)" || bad "status after the array: $st | $(cat "$root"/slurm/design/slurm/logs/* 2>/dev/null | head -5)"
"$elbowsim" gather "$root/slurm/design" --quiet --no-plots
if cmp -s "$root/local/design/sweep.csv" "$root/slurm/design/sweep.csv"; then
  ok "the Slurm table equals the local one bit for bit ($(wc -l < "$root/slurm/design/sweep.csv") lines, $(wc -c < "$root/slurm/design/sweep.csv") bytes)"
else bad "tables differ: $(diff "$root/local/design/sweep.csv" "$root/slurm/design/sweep.csv" | head -4 | cut -c1-160)"; fi
echo "     (20 rows through Slurm, submit to all done: $(awk -v a="$t0" -v b="$t1" "BEGIN { printf \"%.1f\", b - a }") s)"
# 3. a task killed mid-run shows as failed, and a resubmit reruns only it
cat > "$root/kill.yaml" <<YAML
include: $repo/scenes/loads.yaml
experiment: {duration: 0.2, timestep: 0.0005}
output: {record_every: 500}
sweep:
  key: null
  values: null
  design: zip
  keys:
    experiment.loads.weight.weight_kg: [0, 1, 2]
    experiment.duration: [0.2, 300, 0.2]
YAML
"$elbowsim" sweep "$root/kill.yaml" --quiet --no-plots --slurm --submit --set "output.root=$root/k" || bad "submit kill design"
d="$root/k/kill"
for i in $(seq 1 600); do ls -d "$d"/.run_00001.tmp-* >/dev/null 2>&1 && break; sleep 0.1; done
sleep 1
# the run's process is killed outright (as the OOM killer or a node failure would: no chance
# to clean up); its pid is in the metadata of the folder it was writing
pid=$(sed -n 's/^pid: //p' "$(ls -d "$d"/.run_00001.tmp-* | head -1)/metadata.yaml")
[ -n "$pid" ] && kill -KILL "$pid"
wait_jobs 120 || bad "jobs still there after the kill: $(squeue)"
st=$("$elbowsim" sweep-status "$d")
if [[ "$st" == *"3 runs: 2 done, 1 failed, 0 running, 0 missing"* ]] && [[ "$st" == *"1 run_00001"*"is gone (killed?)"* ]]; then
  ok "the killed task's row shows as failed: $(echo "$st" | tail -1 | cut -c1-150)"
else bad "after the kill (pid $pid): $st"; fi
# resubmit: the same command (the long row runs whole this time)
out=$("$elbowsim" sweep "$root/kill.yaml" --no-plots --slurm --submit --set "output.root=$root/k" 2>&1)
[[ "$out" == *"2 done, 0 running elsewhere, 1 to run"* ]] && [[ "$out" == *"submitted Slurm job"*"1 rows"* ]] && ok "resubmit: only the failed row is submitted" || bad "resubmit: $out"
wait_jobs 300 || bad "the resubmitted row did not finish in 300 s"
st=$("$elbowsim" sweep-status "$d")
[[ "$st" == *"3 done, 0 failed, 0 running, 0 missing"* ]] && [ -z "$(ls -d "$d"/.run_00001.tmp-* 2>/dev/null)" ] && ok "after the resubmit: all 3 done, the dead run's leftovers removed" || bad "after resubmit: $st"
echo "$((n - fail)) of $n Slurm checks passed"
[ "$fail" = 0 ]
