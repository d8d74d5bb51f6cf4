#!/usr/bin/env bash
# Sweeps as a user runs them (elbowsim sweep / run --sweep-index / sweep-status / gather):
# the designs' defining properties, check-time validation with file:line:col, resume after a
# deleted, failed or interrupted row, equal tables from one worker, two workers and the Slurm
# script run by hand, and the folder rules.
set -u
elbowsim="$1"
cd "$(dirname "$0")/.."
root=$(mktemp -d /tmp/elbow_sweep.XXXXXX)
trap 'rm -rf "$root"' EXIT
fail=0; n=0
ok() { n=$((n + 1)); echo "ok   $1"; }
bad() { n=$((n + 1)); fail=$((fail + 1)); echo "FAIL $1"; }
repo=$PWD
scene() { # name, then the sweep: block's lines
  local f="$root/$1.yaml"; shift
  { echo "include: $repo/scenes/loads.yaml"
    echo "experiment: {duration: 0.05}"
    echo "output: {record_every: 10}"
    echo "sweep:"
    echo "  key: null"
    echo "  values: null"
    for l in "$@"; do echo "  $l"; done; } > "$f"
  echo "$f"
}
W=experiment.loads.weight.weight_kg F=experiment.initial.flexion_deg

# 1. designs: a grid is every combination, first key slowest; zip pairs; lhs one sample per stratum
g=$(scene grid "design: grid" "keys:" "  $W: [0, 1, 2]" "  $F: [60, 90]")
"$elbowsim" sweep "$g" --quiet --no-plots --set "output.root=$root/o" || bad "grid sweep failed"
want=$'run,folder,experiment.loads.weight.weight_kg,experiment.initial.flexion_deg\n0,run_00000,0,60\n1,run_00001,0,90\n2,run_00002,1,60\n3,run_00003,1,90\n4,run_00004,2,60\n5,run_00005,2,90'
[ "$(cat "$root/o/grid/design.csv")" = "$want" ] && ok "grid: 3 x 2 rows, the first key varying slowest" || bad "grid design.csv: $(cat "$root/o/grid/design.csv")"
rows=$(tail -n +2 "$root/o/grid/sweep.csv" | grep -c ',done,')
[ "$rows" = 6 ] && ok "grid: sweep.csv has 6 done rows" || bad "grid sweep.csv: $rows done rows"
# the flexion the run started at is the design's (the row's key reached the run)
if awk -F, 'NR>1 { if ($5 + 0 < 0) bad=1 } END { exit bad }' "$root/o/grid/sweep.csv" &&
   grep -q 'flexion_deg: 60' "$root/o/grid/run_00000/scene.resolved.yaml" && grep -q 'flexion_deg: 90' "$root/o/grid/run_00005/scene.resolved.yaml" &&
   grep -q '^5,run_00005,done,2,90,' "$root/o/grid/sweep.csv"; then
  ok "grid: each run's resolved scene holds its row's values"
else bad "grid: row values did not reach the runs"; fi
z=$(scene zip "design: zip" "keys:" "  $W: [0, 2]" "  $F: [60, 90]")
"$elbowsim" sweep "$z" --quiet --no-plots --no-gather --set "output.root=$root/o" || bad "zip sweep failed"
[ "$(tail -n +2 "$root/o/zip/design.csv" | cut -d, -f3- | tr '\n' ' ')" = "0,60 2,90 " ] && ok "zip: the i-th values together" || bad "zip design: $(cat "$root/o/zip/design.csv")"
[ ! -e "$root/o/zip/sweep.csv" ] && ok "--no-gather: no table" || bad "--no-gather wrote sweep.csv"
l=$(scene lhs "design: lhs" "count: 10" "seed: 3" "keys:" "  $W: {range: [0, 5]}" "  $F: {range: [40, 140]}")
# the design is written and checked before any run: --slurm without --submit runs nothing
"$elbowsim" sweep "$l" --quiet --slurm --set "output.root=$root/o" || bad "lhs --slurm (write only) failed"
d="$root/o/lhs/design.csv"
if /usr/bin/python3 - "$d" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert len(rows) == 10
for key, lo, hi in (("experiment.loads.weight.weight_kg", 0, 5), ("experiment.initial.flexion_deg", 40, 140)):
    v = [float(r[key]) for r in rows]
    strata = sorted(int((x - lo) / (hi - lo) * 10) for x in v)
    assert strata == list(range(10)), (key, strata)   # one sample in each tenth
PY
then ok "lhs: 10 samples, exactly one in each tenth of each range"; else bad "lhs strata: $(cat "$d")"; fi
[ -z "$(ls -d "$root"/o/lhs/run_* 2>/dev/null)" ] && ok "--slurm without --submit runs nothing" || bad "--slurm ran rows"
cp "$d" "$root/lhs1.csv"
"$elbowsim" sweep "$l" --quiet --slurm --force --set "output.root=$root/o2" >/dev/null
cmp -s "$root/lhs1.csv" "$root/o2/lhs/design.csv" && ok "lhs: the same seed gives the same design" || bad "lhs not reproducible"
l2=$(scene lhs2 "design: lhs" "count: 10" "seed: 4" "keys:" "  $W: {range: [0, 5]}" "  $F: {range: [40, 140]}")
"$elbowsim" sweep "$l2" --quiet --slurm --set "output.root=$root/o" >/dev/null
[ "$(tail -n +2 "$root/lhs1.csv" | cut -d, -f3-)" != "$(tail -n +2 "$root/o/lhs2/design.csv" | cut -d, -f3-)" ] && ok "lhs: another seed, another design" || bad "seed ignored"
r=$(scene rnd "design: random" "count: 200" "seed: 1" "keys:" "  $W: {range: [0, 3], integer: true}")
"$elbowsim" sweep "$r" --quiet --slurm --set "output.root=$root/o" >/dev/null
vals=$(tail -n +2 "$root/o/rnd/design.csv" | cut -d, -f3 | sort -u | tr '\n' ' ')
[ "$vals" = "0 1 2 3 " ] && ok "random integer: every whole number of [0, 3] drawn, nothing else" || bad "random integer values: $vals"

# 2. check validates every value as run does, naming where it is
bad1=$(scene bad1 "keys:" "  $W: [0, 1, -3]")
err=$("$elbowsim" check "$bad1" 2>&1); rc=$?
[ "$rc" = 3 ] && [[ "$err" == *"bad1.yaml:8:"*"sweep.keys.$W[2]: with $W = -3"*"out of range"* ]] && ok "check: a bad listed value: exit 3, file:line:col, key: $(echo "$err" | cut -c1-140)" || bad "check bad value: rc $rc: $err"
bad2=$(scene bad2 "design: random" "count: 5" "keys:" "  $F: {range: [60, 400]}")
err=$("$elbowsim" check "$bad2" 2>&1); rc=$?
[ "$rc" = 3 ] && [[ "$err" == *"range: with $F = 400 (the range's upper end)"* ]] && ok "check: a range reaching outside the key's range: exit 3" || bad "check bad range: rc $rc: $err"
bad3=$(scene bad3 "keys:" "  $F: [100, 120]" "  model.elbow.flexion_limits_deg: [[0, 145], [0, 110]]")
err=$("$elbowsim" check "$bad3" 2>&1); rc=$?
[ "$rc" = 3 ] && [[ "$err" == *"design row 3"*"with $F = 120, model.elbow.flexion_limits_deg = [0, 110]"* ]] && ok "check: a combination that breaks a cross-field rule names its design row" || bad "check combination: rc $rc: $err"
err=$("$elbowsim" sweep "$bad3" --set "output.root=$root/o" 2>&1); rc=$?
[ "$rc" = 3 ] && [ ! -e "$root/o/bad3" ] && ok "sweep: a bad design writes nothing" || bad "sweep bad design: rc $rc, $(ls "$root/o")"
for spec in "keys: {sweep.design: [grid]}|cannot vary sweep" "keys: {$W: [1]}|count: 3|count is for random" \
            "design: zip|keys: {$W: [1, 2], $F: [60]}|equally long" "design: lhs|keys: {$W: {range: [1, 1]}}|count: 2|lo < hi" \
            "keys: {$W: [1], experiment.loads.weight: [1]}|inside" "design: grd|keys: {$W: [1]}|did you mean"; do
  IFS='|' read -ra parts <<< "$spec"; want=${parts[-1]}; unset 'parts[-1]'
  f=$(scene badx "${parts[@]}")
  err=$("$elbowsim" check "$f" 2>&1); rc=$?
  [ "$rc" = 3 ] && [[ "$err" == *"$want"* ]] && [[ "$err" == *"badx.yaml:"* ]] && ok "check refuses a bad design: $want" || bad "bad design ($spec): rc $rc: $err"
done

# 3. resume: only what is missing or failed runs again; another design is refused
out=$("$elbowsim" sweep "$g" --no-plots --set "output.root=$root/o" 2>&1); rc=$?
[ "$rc" = 0 ] && [[ "$out" == *"6 done, 0 running elsewhere, 0 to run"* ]] && ok "rerun of a finished sweep runs nothing" || bad "rerun: rc $rc: $out"
before=$(stat -c %Y "$root/o/grid/run_00000/metadata.yaml")
rm -rf "$root/o/grid/run_00003"
out=$("$elbowsim" sweep "$g" --no-plots --set "output.root=$root/o" 2>&1); rc=$?
if [ "$rc" = 0 ] && [[ "$out" == *"5 done"*"1 to run"* ]] && [ -f "$root/o/grid/run_00003/metadata.yaml" ] &&
   [ "$(stat -c %Y "$root/o/grid/run_00000/metadata.yaml")" = "$before" ]; then
  ok "a deleted row is run again, the others kept"
else bad "resume a missing row: rc $rc: $out"; fi
cp "$root/o/grid/sweep.csv" "$root/grid1.csv"
g2=$(scene grid "design: grid" "keys:" "  $W: [0, 1, 3]" "  $F: [60, 90]")
err=$("$elbowsim" sweep "$g2" --no-plots --set "output.root=$root/o" 2>&1); rc=$?
[ "$rc" = 7 ] && [[ "$err" == *"another design"*"--force"* ]] && cmp -s "$root/grid1.csv" "$root/o/grid/sweep.csv" && ok "another design in the same folder: exit 7, untouched" || bad "other design: rc $rc: $err"
"$elbowsim" sweep "$g2" --quiet --no-plots --force --set "output.root=$root/o" && grep -q ',3,60$' "$root/o/grid/design.csv" && ok "--force replaces a sweep folder of another design" || bad "--force"
"$elbowsim" sweep "$g" --quiet --no-plots --force --set "output.root=$root/o" # back to the first design
# a user's folder at the sweep's name is never touched
mkdir -p "$root/o/user/grid"; echo mine > "$root/o/user/grid/notes.txt"
err=$("$elbowsim" sweep "$g" --force --no-plots --set "output.root=$root/o/user" 2>&1); rc=$?
[ "$rc" = 7 ] && [ "$(cat "$root/o/user/grid/notes.txt")" = mine ] && [[ "$err" == *"not a folder elbowsim made"* ]] && ok "a user's folder at the sweep's name: exit 7, untouched" || bad "user folder: rc $rc: $err"

# 4. a failing row: the others complete, sweep-status names it, a rerun retries only it
fr=$(scene fail "keys:" "  experiment.loads.weight.weight_kg: [0, 10000, 1]")
out=$("$elbowsim" sweep "$fr" --no-plots --set "output.root=$root/o" --set experiment.duration=0.3 2>&1); rc=$?
st=$("$elbowsim" sweep-status "$root/o/fail"); src=$?
if [ "$rc" = 6 ] && [ "$src" = 0 ] && [[ "$st" == *"3 runs: 2 done, 1 failed, 0 running, 0 missing"* ]] &&
   [[ "$st" == *"1 weight_kg_10000 ($W = 10000): failed: "*"joints came apart"* ]] && grep -q '^1,weight_kg_10000,failed,10000,*$' "$root/o/fail/sweep.csv"; then
  ok "a faulting row: exit 6, sweep-status counts it and gives its first error line: $(echo "$st" | tail -1 | cut -c1-120)"
else bad "failing row: rc $rc, status rc $src: $st | $out"; fi
out=$("$elbowsim" sweep "$fr" --no-plots --set "output.root=$root/o" --set experiment.duration=0.3 2>&1)
[[ "$out" == *"2 done, 0 running elsewhere, 1 to run"* ]] && ok "rerun retries only the failed row" || bad "retry: $out"

# 5. one worker, two workers and the Slurm script run by hand give the same table bytes
"$elbowsim" sweep "$g" --quiet --no-plots --jobs 2 --set "output.root=$root/j2"
cmp -s "$root/o/grid/sweep.csv" "$root/j2/grid/sweep.csv" && ok "--jobs 2 gives the same sweep.csv bytes as --jobs 1" || bad "jobs 2 differs: $(diff "$root/o/grid/sweep.csv" "$root/j2/grid/sweep.csv" | head -3)"
"$elbowsim" sweep "$g" --quiet --no-plots --slurm --chunk 4 --max-parallel 3 --slurm-opts "--partition=debug --time=00:05:00" --set "output.root=$root/sl"
s="$root/sl/grid/slurm/array_000.sbatch"
if [ -x "$s" ] && grep -q '^#SBATCH --array=0-1%3$' "$s" && grep -q '^#SBATCH --partition=debug$' "$s" && grep -q '^#SBATCH --time=00:05:00$' "$s" &&
   grep -q -- '--sweep-index "$rows"' "$s" && [ "$(wc -l < "$root/sl/grid/slurm/todo_000.txt")" = 6 ]; then
  ok "the job-array script: --array=0-1%3 for 6 rows in chunks of 4, options passed through"
else bad "sbatch script: $(cat "$s" 2>/dev/null)"; fi
for t in 0 1; do SLURM_ARRAY_TASK_ID=$t bash "$s" || bad "array task $t failed"; done
"$elbowsim" gather "$root/sl/grid" --quiet --no-plots
cmp -s "$root/o/grid/sweep.csv" "$root/sl/grid/sweep.csv" && ok "the array's tasks, run by hand, gather to the same sweep.csv bytes" || bad "slurm-by-hand table differs: $(diff "$root/o/grid/sweep.csv" "$root/sl/grid/sweep.csv" | cut -c1-150 | head -4)"
out=$("$elbowsim" run "$g" --sweep-index 2 --set "output.root=$root/sl" 2>&1); rc=$?
[ "$rc" = 0 ] && [[ "$out" == *"complete already"* ]] && ok "run --sweep-index on a complete row leaves it" || bad "sweep-index on done row: rc $rc: $out"
err=$("$elbowsim" run "$g" --sweep-index 6 --set "output.root=$root/sl" 2>&1); rc=$?
[ "$rc" = 2 ] && [[ "$err" == *"rows 0 to 5"* ]] && "$elbowsim" run "$g" --quiet --sweep-index 0-2,4 --set "output.root=$root/sl" && ok "--sweep-index past the design: exit 2" || bad "sweep-index range: rc $rc: $err"

# 6. an interrupted local sweep is resumable; a resume with other --set values is refused
lg=$(scene long "keys:" "  experiment.initial.flexion_deg: [$(seq -s ', ' 40 2 118)]")
"$elbowsim" sweep "$lg" --no-plots --jobs 2 --set "output.root=$root/i" --set experiment.duration=0.3 > "$root/i.log" 2>&1 &
pid=$!
for i in $(seq 1 600); do [ "$(ls -d "$root"/i/long/flexion_deg_* 2>/dev/null | wc -l)" -ge 3 ] && break; sleep 0.05; done
kill -INT "$pid"; wait "$pid"; rc=$?
st=$("$elbowsim" sweep-status "$root/i/long")
done1=$(echo "$st" | sed -n 's/.*40 runs: \([0-9]*\) done.*/\1/p')
if [ "$rc" = 130 ] && grep -q '^status: interrupted' "$root/i/long/metadata.yaml" && [[ "$st" == *"0 running"* ]] &&
   [ "${done1:-0}" -ge 3 ] && [ "${done1:-40}" -lt 40 ] && [ -z "$(ls -d "$root"/i/long/.*.tmp-* 2>/dev/null)" ]; then
  ok "SIGINT: exit 130, the sweep folder says interrupted, no run left running: $(echo "$st" | head -1)"
else bad "interrupt: rc $rc: $(tail -3 "$root/i.log") | $st"; fi
err=$("$elbowsim" sweep "$lg" --no-plots --set "output.root=$root/i" --set experiment.duration=0.2 2>&1); rc=$?
[ "$rc" = 7 ] && [[ "$err" == *"base.txt differs"* ]] && ok "resuming with other --set values: exit 7 (the rows would mix experiments)" || bad "resume with other base: rc $rc: $err"
out=$("$elbowsim" sweep "$lg" --no-plots --jobs 2 --set "output.root=$root/i" --set experiment.duration=0.3 2>&1); rc=$?
st=$("$elbowsim" sweep-status "$root/i/long")
[ "$rc" = 0 ] && [[ "$out" == *"$done1 done"* ]] && [[ "$st" == *"40 done, 0 failed, 0 running, 0 missing"* ]] && grep -q '^status: complete' "$root/i/long/metadata.yaml" && ok "the interrupted sweep resumes to complete, keeping the $done1 rows done before" || bad "resume after interrupt: rc $rc: $out | $st"

# 7. figures: the response against each key and the tornado chart
"$elbowsim" gather "$root/o/grid" --quiet
for f in sweep_weight_kg_angle.png sweep_flexion_deg_angle.png sweep_weight_kg_tension.png sweep_tornado.png sensitivity.csv; do
  [ -s "$root/o/grid/$f" ] || bad "gather did not write $f"
done
# the settled angle falls with the weight: its standardised coefficient is negative
awk -F, '$2 == "experiment.loads.weight.weight_kg" { exit !($3 < 0) }' "$root/o/grid/sensitivity.csv" && ok "sensitivity: more weight, less flexion (coefficient $(awk -F, '$2 ~ /weight/ {print $3}' "$root/o/grid/sensitivity.csv"))" || bad "sensitivity sign: $(cat "$root/o/grid/sensitivity.csv")"
"$elbowsim" gather "$root/o/grid" --quiet --no-plots --series flexion_deg,biceps_radius_tension_N --every 2
h=$(head -1 "$root/o/grid/sweep_series.csv"); nrow=$(tail -n +2 "$root/o/grid/sweep_series.csv" | wc -l)
[ "$h" = "run,time_s,flexion_deg,biceps_radius_tension_N" ] && [ "$nrow" -ge 6 ] && ok "--series: long table of the chosen columns ($nrow rows)" || bad "series: $h / $nrow"
# sweep.h5 (this build has HDF5): the table's and the series' numbers as the CSVs have them
if /usr/bin/python3 - "$root/o/grid" <<'PY'
import csv, math, sys
import h5py
d = sys.argv[1]
with h5py.File(f"{d}/sweep.h5", "r") as f:
    assert f.attrs["format"] in ("elbowsim-sweep 1", b"elbowsim-sweep 1")
    cols = [c.decode() if isinstance(c, bytes) else c for c in f["table"].attrs["columns"]]
    t = f["table"][()]
    st = f["status"][()]
    ser = f["series"][()]
rows = list(csv.DictReader(open(f"{d}/sweep.csv")))
assert t.shape == (len(rows), len(cols)), (t.shape, len(rows), len(cols))
n = 0
for i, r in enumerate(rows):
    assert st[i][0] == 1.0 and r["status"] == "done"
    for j, c in enumerate(cols):
        v = float(r[c]) if r[c] != "" else math.nan
        assert (math.isnan(v) and math.isnan(t[i][j])) or v == t[i][j], (c, i, v, t[i][j])
        n += 1
s = list(csv.reader(open(f"{d}/sweep_series.csv")))
assert ser.shape == (len(s) - 1, len(s[0]))
assert all(float(s[k + 1][j]) == ser[k][j] for k in range(len(s) - 1) for j in range(len(s[0])))
print(f"  {n} table values and {ser.size} series values equal to the CSVs'")
PY
then ok "sweep.h5 (read with h5py) holds sweep.csv's and sweep_series.csv's values exactly"; else bad "sweep.h5 differs from the CSVs"; fi
err=$("$elbowsim" gather "$root/o/grid" --series no_such_col 2>&1); rc=$?
[ "$rc" = 2 ] && [[ "$err" == *"no column no_such_col"* ]] && ok "--series with an unknown column: exit 2" || bad "series unknown: rc $rc: $err"
err=$("$elbowsim" gather "$repo/scenes" 2>&1); rc=$?
[ "$rc" = 7 ] && [[ "$err" == *"not a sweep folder"* ]] && ok "gather on a folder that is not a sweep: exit 7" || bad "gather non-sweep: rc $rc: $err"

echo "$((n - fail)) of $n sweep checks passed"
[ "$fail" = 0 ]
