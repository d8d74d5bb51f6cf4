#!/usr/bin/env bash
# The README's results table is exactly `elbowsim paper-report --markdown`: the lines between
# <!-- paper-report:begin --> and <!-- paper-report:end -->. Regenerate them with that command
# (run from the repository root: it runs the paper's experiments from scenes/).
set -u
elbowsim="$1"
readme="$2"
cd "$(dirname "$0")/.."
want=$("$elbowsim" paper-report --markdown) || { echo "FAIL: elbowsim paper-report --markdown exited $?"; exit 1; }
[ -n "$want" ] || { echo "FAIL: elbowsim paper-report --markdown printed nothing"; exit 1; }
got=$(sed -n '/^<!-- paper-report:begin -->$/,/^<!-- paper-report:end -->$/p' "$readme" | sed '1d;$d')
[ -n "$got" ] || { echo "FAIL: no <!-- paper-report:begin --> ... <!-- paper-report:end --> block in $readme"; exit 1; }
if [ "$want" != "$got" ]; then
  echo "FAIL: the README's results table differs from the paper report (README < > report):"
  diff <(echo "$got") <(echo "$want")
  echo "regenerate the block with: elbowsim paper-report --markdown"
  exit 1
fi
echo "ok   README results table = elbowsim paper-report --markdown ($(echo "$want" | wc -l) lines)"
