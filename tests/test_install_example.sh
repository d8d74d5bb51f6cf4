#!/usr/bin/env bash
# test_install_example: `cmake --install` into a temporary prefix, then build
# examples/hold_pose.c against the INSTALLED library with pkg-config only (no build tree
# path) and run it: the controller must hold 90 deg against the 2 kg load step.
#   worst deviation after the step < 3 deg, settled within +-0.5 deg in < 1 s,
#   final error < 0.5 deg.
# The same program with its gains set to 0 (no feedback) must fail those bounds, so the
# check can fail. Also: the static library links through `pkg-config --static`.
# Usage: test_install_example.sh <build dir> <source dir>
set -euo pipefail
build=${1:?build dir}
srcdir=${2:?source dir}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
bad() { echo "FAIL $*"; fail=1; }

cmake --install "$build" --prefix "$tmp/prefix" >"$tmp/install.log" || { cat "$tmp/install.log"; exit 1; }
libdir=$(ls -d "$tmp"/prefix/lib*/pkgconfig | head -1)
libdir=${libdir%/pkgconfig}
export PKG_CONFIG_PATH="$libdir/pkgconfig"
for f in "$tmp/prefix/include/elbowsim/elbowsim.h" "$libdir/libelbowsim.a" "$tmp/prefix/bin/elbowsim"; do
  [ -e "$f" ] || bad "not installed: $f"
done
soname=$(readelf -d "$libdir/libelbowsim.so" | sed -n 's/.*SONAME.*\[\(.*\)\]/\1/p')
[ -e "$libdir/$soname" ] && echo "ok   installed $soname" || bad "no $soname in $libdir"
# the shared library exports the public API (elbowsim_*) and nothing else
# (and __lsan_default_suppressions, render.c's hook for the sanitizer runtime)
syms=$(nm -D --defined-only "$libdir/libelbowsim.so" | awk '{print $3}')
extra=$(echo "$syms" | grep -v -e '^elbowsim_' -e '^__lsan_default_suppressions$' || true)
[ -z "$extra" ] && echo "ok   libelbowsim.so exports only elbowsim_* ($(echo "$syms" | wc -l) symbols)" \
  || bad "libelbowsim.so exports internals: $(echo $extra | head -c 300)"
for f in $(grep -o 'elbowsim_[a-z_]*(' "$srcdir/include/elbowsim/elbowsim.h" | tr -d '(' | sort -u); do
  echo "$syms" | grep -qx "$f" || bad "elbowsim.h declares $f, the library does not export it"
done
[ "$(pkg-config --modversion elbowsim)" = "$("$tmp/prefix/bin/elbowsim" --version | cut -d' ' -f2)" ] \
  && echo "ok   pkg-config version = elbowsim --version" || bad "pkg-config version"

cc=${CC:-cc}
# shellcheck disable=SC2046
"$cc" -std=c11 -Wall -Wextra -Werror -O2 "$srcdir/examples/hold_pose.c" -o "$tmp/hold_pose" \
  $(pkg-config --cflags --libs elbowsim) -lm
# shellcheck disable=SC2046
"$cc" -std=c11 -O2 -DKP=0 -DKI=0 -DKD=0 "$srcdir/examples/hold_pose.c" -o "$tmp/hold_pose_open_loop" \
  $(pkg-config --cflags --libs elbowsim) -lm
# the static library: its dependencies from Requires.private / Libs.private
# shellcheck disable=SC2046
"$cc" -std=c11 -O2 "$srcdir/examples/hold_pose.c" -o "$tmp/hold_pose_static" $(pkg-config --cflags elbowsim) \
  "$libdir/libelbowsim.a" $(pkg-config --static --libs elbowsim | sed 's/-lelbowsim//') -lm

settles() { # the program's output on stdin; 0 when inside every bound
  awk -F= '/^worst_deviation_deg=/{w=$2} /^settling_time_s=/{s=$2} /^final_error_deg=/{f=$2; if (f<0) f=-f}
           END { exit !(w != "" && w < 3.0 && s < 1.0 && f < 0.5) }'
}
cd "$srcdir"
out=$(LD_LIBRARY_PATH="$libdir" "$tmp/hold_pose" examples/hold_pose.yaml)
echo "$out"
# (ldd's output captured first: grep -q closing the pipe early fails it under pipefail)
deps=$(LD_LIBRARY_PATH="$libdir" ldd "$tmp/hold_pose")
case "$deps" in *"$libdir/libelbowsim"*) echo "ok   hold_pose runs on the installed shared library" ;;
  *) bad "hold_pose does not use the installed libelbowsim: $deps" ;; esac
echo "$out" | settles && echo "ok   holds 90 deg against the 2 kg step (deviation < 3 deg, settled < 1 s)" \
  || bad "hold_pose did not settle"
stat_out=$("$tmp/hold_pose_static" examples/hold_pose.yaml)
case "$(ldd "$tmp/hold_pose_static")" in *libelbowsim*) bad "hold_pose_static uses a shared libelbowsim" ;; esac
[ "$stat_out" = "$out" ] && echo "ok   linked statically (pkg-config --static), the same output" \
  || bad "static build differs: $stat_out"
# the renderer is a module loaded on first use: `check` does not load it (nor OSMesa), and
# frames from the installed CLI load the INSTALLED module (not the build tree's)
if [ -e "$libdir/elbowsim/elbowsim-render.so" ]; then
  chk=$(LD_DEBUG=files "$tmp/prefix/bin/elbowsim" check scenes/elbow.yaml 2>&1 >/dev/null || true)
  case "$chk" in *OSMesa*|*elbowsim-render*) bad "check loads the renderer" ;;
    *) echo "ok   elbowsim check loads neither OSMesa nor the renderer module" ;; esac
  frm=$(LD_DEBUG=files "$tmp/prefix/bin/elbowsim" run scenes/elbow.yaml --quiet --no-plots --frames \
        --set experiment.duration=0.1 --set output.root="$tmp/out" 2>&1 >/dev/null || true)
  if echo "$frm" | grep -q "file=$libdir/elbowsim/elbowsim-render.so" && ls "$tmp/out/elbow/frames/"*.png >/dev/null 2>&1; then
    echo "ok   frames from the install tree load $libdir/elbowsim/elbowsim-render.so"
  else
    bad "installed frames: $(echo "$frm" | grep -i "render\|error" | head -3)"
  fi
fi
open=$(LD_LIBRARY_PATH="$libdir" "$tmp/hold_pose_open_loop" examples/hold_pose.yaml || true)
echo "$open" | settles && bad "without feedback it also 'settles': the check cannot fail" \
  || echo "ok   without feedback the same bounds fail ($(echo "$open" | grep '^worst_deviation_deg'))"
exit $fail
