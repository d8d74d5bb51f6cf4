#!/usr/bin/env bash
# The run report page in a real headless browser (Debian's chromium): a run with frames makes
# report.html; chromium loads it (network disabled: every name resolves to nothing) with its
# self-test (report.html#selftest: every image loaded, the scrubber and play change the frame,
# no script or console error) and the DOM must say SELFTEST PASS; no console error reaches
# chromium's log; nothing refers outside the folder; a screenshot is compared loosely with
# tests/golden/report_screenshot.png. A damaged copy (a frame missing) must FAIL the self-test.
# A --video run's page plays frames.mp4; chromium must decode it (a truncated file must FAIL).
# chromium is a test dependency (scripts/setup.sh PACKAGES): without it this test FAILS (it
# never skips), because a report that was never opened in a browser is not tested.
set -u
elbowsim=$(realpath "$1")
cd "$(dirname "$0")/.."
src=$PWD
fail=0; n=0
ok() { n=$((n + 1)); echo "ok   $1"; }
bad() { n=$((n + 1)); fail=$((fail + 1)); echo "FAIL $1"; }
browser=$(command -v chromium || command -v chromium-browser || true)
if [ -z "$browser" ]; then
  echo "FAIL chromium is not installed: it is needed to open report.html in a real browser (Debian package"
  echo "     chromium, listed in scripts/setup.sh PACKAGES; run scripts/setup.sh). Not skipped on purpose."
  exit 1
fi
root=$(mktemp -d /tmp/elbow_report.XXXXXX)
trap 'rm -rf "$root"' EXIT
chrome() { # chromium, headless, its own profile, no network
  timeout 120 "$browser" --headless --no-sandbox --disable-gpu --no-first-run --user-data-dir="$root/profile" \
    --host-resolver-rules="MAP * ~NOTFOUND" --disable-background-networking --enable-logging=stderr --v=0 "$@"
}

"$elbowsim" run scenes/biceps_impulse.yaml --quiet --frames --set render.fps=4 --set render.width=320 \
  --set render.height=240 --set experiment.duration=2 --set "output.root=$root" >/dev/null 2>"$root/run.err" \
  || { bad "the run failed: $(cat "$root/run.err")"; exit 1; }
dir="$root/biceps_impulse"
page="$dir/report.html"
[ -f "$page" ] && ok "run made report.html" || { bad "no report.html in the run folder"; exit 1; }

# self-contained: no URL with a scheme or an absolute path; every src names a file in the folder
if grep -qiE '(src|href)="(https?:|//|/|file:)' "$page" || grep -qiE '@import|url\(' "$page"; then
  bad "report.html refers outside its folder"
else ok "report.html refers to nothing outside its folder"; fi
missing=0
for s in $(grep -o 'src="[^"]*"' "$page" | sed 's/^src="//; s/"$//'); do [ -f "$dir/$s" ] || missing=$((missing + 1)); done
[ $missing -eq 0 ] && ok "every src of report.html is a file in the run folder" || bad "$missing src files missing"
for part in "Warnings" "Frames" "Figures" "Model" "Moment arms over flexion" "Metadata" "Resolved scene" "biceps_radius"; do
  grep -q "$part" "$page" || bad "report.html lacks '$part'"
done
ok "report.html has the warnings, frames, figures, model, moment arms, metadata and resolved scene"

# the self-test in the browser
chrome --virtual-time-budget=20000 --dump-dom "file://$page#selftest" >"$root/dom.html" 2>"$root/chrome.log"
verdict=$(grep -o 'id="selftest">[^<]*' "$root/dom.html" | sed 's/^id="selftest">//')
echo "  browser: $verdict"
case "$verdict" in
  "SELFTEST PASS "*) ok "in chromium: every image loads, the scrubber and play change the frame, no script error" ;;
  *) bad "chromium self-test: '${verdict:-no verdict}' (log: $(tail -3 "$root/chrome.log"))" ;;
esac
nimg=$(grep -o '<img ' "$page" | wc -l)
echo "$verdict" | grep -q "PASS $nimg/$nimg images loaded" && ok "all $nimg images loaded" || bad "not all $nimg images loaded: $verdict"
if grep -E 'CONSOLE|Uncaught' "$root/chrome.log" | grep -viE 'dbus|DevTools' | grep -q .; then
  bad "console messages: $(grep -E 'CONSOLE|Uncaught' "$root/chrome.log" | head -3)"
else ok "no console message in chromium's log"; fi

# a damaged copy must fail the same self-test (the test can fail)
cp -r "$dir" "$root/damaged"
rm "$root/damaged/frames/frame_000008.png"
chrome --virtual-time-budget=20000 --dump-dom "file://$root/damaged/report.html#selftest" >"$root/dom2.html" 2>/dev/null
grep -q 'SELFTEST FAIL.*frame 8 did not load' "$root/dom2.html" && ok "a report with a frame missing fails the self-test" \
  || bad "a damaged report passed: $(grep -o 'id="selftest">[^<]*' "$root/dom2.html")"

# a video-only run (--video, no PNG frames): the page plays frames.mp4, and the self-test checks that
# chromium decodes it and that it lasts metadata.yaml's frames at the run's fps
if command -v ffmpeg >/dev/null; then
  "$elbowsim" run scenes/biceps_impulse.yaml --quiet --video --set render.fps=10 --set render.width=320 \
    --set render.height=240 --set experiment.duration=2 --set "output.root=$root/v" >/dev/null 2>"$root/vrun.err" \
    || bad "the --video run failed: $(cat "$root/vrun.err")"
  vdir="$root/v/biceps_impulse"
  if [ -f "$vdir/frames.mp4" ] && [ ! -d "$vdir/frames" ]; then ok "--video alone: frames.mp4, no PNG frames"
  else bad "--video alone: expected frames.mp4 and no frames/ in $vdir"; fi
  grep -q '<video id="video" src="frames.mp4"' "$vdir/report.html" && ok "report.html has a player for frames.mp4" \
    || bad "report.html of a video-only run has no <video> for frames.mp4"
  chrome --virtual-time-budget=60000 --dump-dom "file://$vdir/report.html#selftest" >"$root/vdom.html" 2>/dev/null
  v=$(grep -o 'id="selftest">[^<]*' "$root/vdom.html" | sed 's/^id="selftest">//')
  echo "  browser (video): $v"
  case "$v" in
    "SELFTEST PASS "*"video 320x240, 2.000 s, last frame decoded"*) ok "in chromium: frames.mp4 decodes, 320x240, 2 s (20 frames at 10 fps), its last frame too" ;;
    *) bad "chromium self-test of the video page: '${v:-no verdict}'" ;;
  esac
  # frames.mp4 with its last 4 kB of frame data zeroed (ffmpeg writes the index after it, so the
  # file still opens and says 2 s): the seek to the last frame must fail it
  cp -r "$vdir" "$root/vtail"
  /usr/bin/python3 - "$root/vtail/frames.mp4" <<'PYEOF'
import struct, sys
b = bytearray(open(sys.argv[1], "rb").read())
i = 0
while i < len(b):
    size, typ = struct.unpack(">I4s", b[i:i + 8])
    if size == 1:
        size = struct.unpack(">Q", b[i + 8:i + 16])[0]
    if typ == b"mdat":
        n = min(4096, size - 16)
        b[i + size - n:i + size] = bytes(n)
    i += size
open(sys.argv[1], "wb").write(b)
PYEOF
  chrome --virtual-time-budget=60000 --dump-dom "file://$root/vtail/report.html#selftest" >"$root/vdom3.html" 2>/dev/null
  grep -q 'SELFTEST FAIL.*the last frame does not decode' "$root/vdom3.html" && ok "a frames.mp4 with corrupt last frames fails the self-test" \
    || bad "a video with a corrupt tail passed: $(grep -o 'id="selftest">[^<]*' "$root/vdom3.html")"
  # a truncated frames.mp4 must fail it
  head -c 2000 "$vdir/frames.mp4" >"$root/cut.mp4" && mv "$root/cut.mp4" "$vdir/frames.mp4"
  chrome --virtual-time-budget=60000 --dump-dom "file://$vdir/report.html#selftest" >"$root/vdom2.html" 2>/dev/null
  grep -q 'SELFTEST FAIL.*video did not load' "$root/vdom2.html" && ok "a truncated frames.mp4 fails the self-test" \
    || bad "a truncated video passed: $(grep -o 'id="selftest">[^<]*' "$root/vdom2.html")"
else
  bad "ffmpeg is not installed (scripts/setup.sh PACKAGES): the video page cannot be tested"
fi

# a screenshot, compared loosely (coarse luminance blocks) with the reference
chrome --window-size=1200,1600 --hide-scrollbars --screenshot="$root/shot.png" "file://$page" >/dev/null 2>&1
ref=tests/golden/report_screenshot.png
if [ "${2:-}" = --update ]; then cp "$root/shot.png" "$ref"; echo "updated $ref"; fi
if /usr/bin/python3 - "$root/shot.png" "$ref" <<'PYEOF'
import sys
import numpy as np
import matplotlib.image as mpimg
def blocks(path):
    a = mpimg.imread(path)[..., :3].mean(axis=2)      # luminance 0..1
    h, w = a.shape
    by, bx = h // 40, w // 30
    return a[: by * 40, : bx * 30].reshape(40, by, 30, bx).mean(axis=(1, 3)), a.shape
s, ss = blocks(sys.argv[1]); r, rs = blocks(sys.argv[2])
assert ss == rs, f"screenshot {ss} vs reference {rs}"
assert s.std() > 0.01, "the screenshot is blank"
d = np.abs(s - r).mean()
print(f"  screenshot vs reference: mean block difference {d:.3f} (limit 0.08)")
sys.exit(0 if d < 0.08 else 1)
PYEOF
then ok "the screenshot matches the reference loosely"; else bad "the screenshot differs from $ref (saved: run with --update to accept)"; fi
echo "$n checks, $fail failed"
[ $fail -eq 0 ]
