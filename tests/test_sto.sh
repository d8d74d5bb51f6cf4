#!/usr/bin/env bash
# OpenSim formats: `run --format csv,sto` (and output.format in the scene) writes
# timeseries.sto next to the CSV; a reader written from OpenSim's documented Storage format
# (tests/tools/sto_read.py) parses it back and finds the CSV's numbers in it, with angles in
# degrees as its inDegrees=yes says. The .sto (and the same file named .mot) is then read back
# as a motion by inverse-dynamics and gives the CSV's results bit for bit.
set -u
elbowsim=$(realpath "$1")
cd "$(dirname "$0")/.."
root=$(mktemp -d /tmp/elbow_sto.XXXXXX)
trap 'rm -rf "$root"' EXIT
fail=0; n=0
ok() { n=$((n + 1)); echo "ok   $1"; }
bad() { n=$((n + 1)); fail=$((fail + 1)); echo "FAIL $1"; }
PY=/usr/bin/python3
run() { "$elbowsim" run scenes/biceps_impulse.yaml --quiet --no-plots --no-report --set experiment.duration=1 \
          --set output.record_every=10 --set "output.root=$root" "$@"; }

run --set output.name=plain || bad "plain run failed"
[ -f "$root/plain/timeseries.csv" ] && [ ! -e "$root/plain/timeseries.sto" ] && ok "default output.format [csv]: no .sto" \
  || bad "a default run wrote a .sto (or no CSV)"

run --set output.name=flag --format csv,sto || bad "--format csv,sto failed"
run --set output.name=key --set 'output.format=[sto]' || bad "output.format [sto] failed"
[ -f "$root/key/timeseries.sto" ] && cmp -s <(tail -n +2 "$root/flag/timeseries.sto") <(tail -n +2 "$root/key/timeseries.sto") &&
  ok "--format sto and output.format [sto] write the same .sto (but its name line)" \
  || bad "--format and output.format differ (or a .sto is missing)"
grep -q "storage: timeseries.sto" "$root/flag/metadata.yaml" && ok "metadata.yaml lists the .sto" || bad "metadata.yaml lacks the .sto"
grep -q "format: \[csv, sto\]" "$root/flag/scene.resolved.yaml" && ok "the resolved scene records format: [csv, sto]" \
  || bad "resolved scene lacks output.format"

if $PY - "$root/flag/timeseries.sto" "$root/flag/timeseries.csv" <<'PYEOF'
import csv, math, sys
sys.path.insert(0, "tests/tools")
from sto_read import read_storage
h, labels, rows = read_storage(sys.argv[1])
with open(sys.argv[2]) as f:
    c = list(csv.reader(f))
head, data = c[0], [[float(x) for x in r] for r in c[1:]]
assert h["name"] == "flag", h
assert h["inDegrees"] == "yes", h
assert len(rows) == len(data) == int(h["nRows"]), (len(rows), len(data))
assert len(labels) == len(head), (len(labels), len(head))
assert labels[0] == "time" and head[0] == "time_s"
checked = 0
for j, (ls, lc) in enumerate(zip(labels, head)):
    for r in range(len(rows)):
        a, b = rows[r][j], data[r][j]
        if lc.endswith("_rad"):
            assert ls == lc[:-4] + "_deg", (ls, lc)
            want = math.degrees(b)
            assert (math.isnan(a) and math.isnan(b)) or abs(a - want) <= 1e-8 * max(1.0, abs(want)), (lc, r, a, want)
        else:
            assert ls == lc or j == 0, (ls, lc)
            assert (math.isnan(a) and math.isnan(b)) or a == b, (lc, r, a, b)
        checked += 1
# the angles are in degrees, as inDegrees=yes says: 90 deg flexion at t = 0
assert abs(rows[0][labels.index("flexion_deg")] - 90.0) < 1e-9  # exact up to rounding
print(f"  {len(rows)} rows x {len(labels)} columns, {checked} values equal to the CSV's")
PYEOF
then ok "the documented-format reader parses timeseries.sto and finds the CSV's values (rad -> deg)"
else bad "timeseries.sto does not parse as OpenSim Storage or differs from the CSV"; fi

# the reader refuses what the format forbids (so it is a real check)
printf 'x\nversion=1\nnRows=2\nnColumns=2\ninDegrees=yes\nendheader\ntime\tq\n0\t1\n' > "$root/short.sto"
$PY -c "import sys; sys.path.insert(0,'tests/tools'); from sto_read import read_storage; read_storage('$root/short.sto')" 2>/dev/null \
  && bad "the reader accepted nRows=2 with one row" || ok "the reader refuses a wrong nRows"

# .sto and .mot as motions: inverse dynamics of the run's own motion, from each file
cp "$root/flag/timeseries.sto" "$root/motion.mot"
for m in "$root/flag/timeseries.csv" "$root/flag/timeseries.sto" "$root/motion.mot"; do
  nm=$(basename "$m" | tr . _)
  "$elbowsim" inverse-dynamics scenes/biceps_impulse.yaml --motion "$m" --quiet --no-plots --set "output.root=$root" \
    --set "output.name=$nm" >/dev/null 2>"$root/err" || bad "inverse-dynamics --motion $(basename "$m"): $(cat "$root/err")"
done
if cmp -s "$root/timeseries_csv_inverse_dynamics/inverse_dynamics.csv" "$root/timeseries_sto_inverse_dynamics/inverse_dynamics.csv" 2>/dev/null &&
   cmp -s "$root/timeseries_csv_inverse_dynamics/inverse_dynamics.csv" "$root/motion_mot_inverse_dynamics/inverse_dynamics.csv"; then
  ok "inverse-dynamics reads the .sto and the .mot as it reads the CSV (identical results)"
else
  ls "$root"; bad "inverse-dynamics of the .sto / .mot differs from the CSV's"
fi

"$elbowsim" run scenes/biceps_impulse.yaml --format csv,hdf5,sto --no-plots --no-report --set experiment.duration=0.5 \
  --set "output.root=$root" --set output.name=h5 >/dev/null 2>"$root/err"; rc=$?
[ $rc -eq 0 ] && [ -f "$root/h5/timeseries.csv" ] && [ -f "$root/h5/timeseries.h5" ] && [ -f "$root/h5/timeseries.sto" ] \
  && ok "--format csv,hdf5,sto: all three files" || bad "--format csv,hdf5,sto: rc $rc $(cat "$root/err")"
"$elbowsim" run scenes/biceps_impulse.yaml --format csv,xml --set "output.root=$root" >/dev/null 2>"$root/err"; rc=$?
[ $rc -eq 2 ] && grep -q "'xml' is not a format" "$root/err" && ok "--format xml: exit 2 naming the entry" \
  || bad "--format xml: rc $rc $(cat "$root/err")"
printf 'include: %s/scenes/biceps_impulse.yaml\noutput: {format: [csv, xml]}\n' "$PWD" > "$root/xml.yaml"
"$elbowsim" check "$root/xml.yaml" >/dev/null 2>"$root/err"; rc=$?
[ $rc -eq 3 ] && grep -q "format\[1\]: expected one of csv, hdf5, sto, got xml" "$root/err" && ok "output.format [csv, xml]: exit 3 naming the entry" \
  || bad "output.format xml: rc $rc $(cat "$root/err")"
echo "$n checks, $fail failed"
[ $fail -eq 0 ]
