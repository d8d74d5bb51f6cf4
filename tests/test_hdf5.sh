#!/usr/bin/env bash
# test_hdf5: `--format csv,hdf5` writes timeseries.h5 next to timeseries.csv; read back through
# h5py (Debian python3-h5py) every value equals the CSV's bit for bit (tests/test_hdf5.py);
# output.format in the scene selects it too, the resolved scene records it, and a bad format
# is a usage or scene error that writes nothing.
# Usage: test_hdf5.sh <elbowsim> <source dir>
set -u
exe="${1:?elbowsim}"
src="${2:?source dir}"
py=/usr/bin/python3
root=$(mktemp -d /tmp/elbow_test_hdf5.XXXXXX)
trap 'rm -rf "$root"' EXIT
fail=0
ok() { echo "ok   $*"; }
bad() { echo "FAIL $*"; fail=1; }
cd "$src"

"$exe" run scenes/loads.yaml --quiet --no-plots --format csv,hdf5 --set sweep=null --set output.root="$root" \
  --set output.name=both --set experiment.duration=1.5 >/dev/null 2>"$root/err"
rc=$?
if [ $rc = 0 ] && [ -f "$root/both/timeseries.h5" ] && [ -f "$root/both/timeseries.csv" ] &&
   grep -q "timeseries_hdf5: timeseries.h5" "$root/both/metadata.yaml" &&
   grep -q "format: \[csv, hdf5\]" "$root/both/scene.resolved.yaml"; then
  ok "--format csv,hdf5: both files, named in metadata.yaml, format in the resolved scene"
else
  bad "--format csv,hdf5 rc=$rc $(cat "$root/err")"
fi
if "$py" -c "import h5py" 2>/dev/null; then
  if out=$("$py" tests/test_hdf5.py "$root/both" 2>&1); then ok "h5py reads the CSV's values back exactly: $out"
  else bad "h5py comparison: $out"; fi
else
  bad "python3-h5py is missing (scripts/setup.sh installs it)"
fi

# the scene key alone, hdf5 only: no CSV
"$exe" run scenes/elbow.yaml --quiet --no-plots --set output.root="$root" --set output.name=h5only \
  --set 'output.format=[hdf5]' --set experiment.duration=0.2 >/dev/null 2>&1
if [ -f "$root/h5only/timeseries.h5" ] && [ ! -e "$root/h5only/timeseries.csv" ] &&
   ! grep -q "timeseries: timeseries.csv" "$root/h5only/metadata.yaml"; then
  ok "output.format: [hdf5] writes timeseries.h5 only"
else
  bad "output.format [hdf5]: $(ls "$root/h5only" 2>&1)"
fi

# mistakes: exit 2 (flag) or 3 (scene), nothing written
"$exe" run scenes/elbow.yaml --quiet --format csv,xml --set output.root="$root/x1" >/dev/null 2>"$root/err"
rc=$?
if [ $rc = 2 ] && grep -q "'xml' is not a format" "$root/err" && [ ! -e "$root/x1" ]; then ok "--format csv,xml: exit 2, named"
else bad "--format csv,xml rc=$rc $(cat "$root/err")"; fi
"$exe" check scenes/elbow.yaml --set 'output.format=[csv, csv]' >/dev/null 2>"$root/err"
rc=$?
if [ $rc = 3 ] && grep -q "output.format\[1\]: csv is listed twice" "$root/err"; then ok "a format listed twice: exit 3 with the key"
else bad "twice rc=$rc $(cat "$root/err")"; fi
"$exe" check scenes/elbow.yaml --set 'output.format=[]' >/dev/null 2>"$root/err"
rc=$?
if [ $rc = 3 ] && grep -q "empty list" "$root/err"; then ok "an empty format list: exit 3"
else bad "empty rc=$rc $(cat "$root/err")"; fi
exit $fail
