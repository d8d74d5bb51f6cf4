#!/usr/bin/env bash
# Every subcommand answers --help (exit 0, on stdout) with its own help, and that help names
# every option the subcommand's parser accepts. Which options a parser accepts is found from
# the outside: every option string in src/main.c is given to every subcommand, and one that is
# not refused as "unknown option" must be in that subcommand's help (and one the help lists
# must not be refused). The options issue 17 names are required of `run`.
set -u
elbowsim=$(realpath "$1")
src=$(realpath "$2")
fail=0; n=0
ok() { n=$((n + 1)); echo "ok   $1"; }
bad() { n=$((n + 1)); fail=$((fail + 1)); echo "FAIL $1"; }
scratch=$(mktemp -d /tmp/elbow_help.XXXXXX)
trap 'rm -rf "$scratch"' EXIT
cd "$scratch" || exit 1   # nothing a probe might write lands in the source tree

# the subcommands, from the top-level help (two-space indent, then the name)
cmds=$("$elbowsim" --help | sed -n 's/^  \([a-z][a-z-]*\) .*/\1/p')
[ -n "$cmds" ] || { echo "FAIL no subcommands in elbowsim --help"; exit 1; }
for c in run check moment-arms inverse-dynamics static-opt plot report schema; do
  echo "$cmds" | grep -qx "$c" && ok "elbowsim --help lists $c" || bad "elbowsim --help does not list $c"
done
# every option string the command-line source spells
opts=$(grep -o '"--*[a-z][a-z-]*' "$src/src/main.c" | tr -d '"' | grep -E '^--?[a-z]' | sort -u)
# probe every (command, option) pair, four at a time: "cmd opt accepted|refused"
for c in $cmds; do for o in $opts; do
  case "$o" in --help|-h|--version) ;; *) echo "$c $o" ;; esac
done; done > "$scratch/pairs"
probe() { # the option with a value that is no file: a parser that takes it fails later, differently
  if timeout 60 "$elbowsim" "$1" "$2" no_such_value no_such_file.yaml 2>&1 </dev/null >/dev/null | grep -q "unknown option"
  then echo "$1 $2 refused"; else echo "$1 $2 accepted"; fi
}
export -f probe; export elbowsim
xargs -P 4 -L 1 bash -c 'probe "$0" "$1"' < "$scratch/pairs" > "$scratch/verdicts"
[ "$(wc -l < "$scratch/verdicts")" = "$(wc -l < "$scratch/pairs")" ] || bad "not every probe answered"
for c in $cmds; do
  help=$("$elbowsim" "$c" --help 2>"$scratch/err"); rc=$?
  [ $rc -eq 0 ] && [ -n "$help" ] && [ ! -s "$scratch/err" ] || { bad "$c --help: exit $rc, stderr: $(head -c 200 "$scratch/err")"; continue; }
  echo "$help" | grep -q "^usage: elbowsim $c" || bad "$c --help is not $c's own help"
  "$elbowsim" help "$c" | cmp -s - <(echo "$help") || bad "elbowsim help $c differs from $c --help"
  accepted=0
  while read -r cc o verdict; do
    [ "$cc" = "$c" ] || continue
    if [ "$verdict" = refused ]; then
      echo "$help" | grep -qE -- "(^|[ ,])$o([ ,]|$)" && bad "$c: its help lists $o but the parser refuses it"
    else
      accepted=$((accepted + 1))
      echo "$help" | grep -qE -- "(^|[ ,])$o([ ,]|$)" || bad "$c accepts $o but its help does not mention it"
    fi
  done < "$scratch/verdicts"
  ok "$c --help: exit 0, names all $accepted options its parser accepts"
done
run_help=$("$elbowsim" run --help)
for o in --quiet --no-plots --set --format --frames --video --force --allow-large; do
  echo "$run_help" | grep -q -- "$o" || bad "run --help does not list $o"
done
ok "run --help lists --quiet, --no-plots, --set, --format"
ma=$("$elbowsim" moment-arms --help)
echo "$ma" | grep -q -- "--units cm|m" && ok "moment-arms --help lists --units cm|m" || bad "moment-arms --help lacks --units"
"$elbowsim" run --bogus x.yaml 2>"$scratch/err" >/dev/null; rc=$?
[ $rc -eq 2 ] && grep -q "elbowsim run: unknown option '--bogus'" "$scratch/err" && ok "an unknown run option: exit 2 naming it" || bad "unknown option: rc $rc $(cat "$scratch/err")"
echo "$n checks, $fail failed"
[ $fail -eq 0 ]
