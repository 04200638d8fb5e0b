# `handsplatter measure` and `demo` (sourced by cli_test.sh: uses check, $bin, $fail): the
# errors a user meets before any heavy stage runs. The end-to-end run is pipeline/measure's test.
measure_tmp=$(mktemp -d /tmp/hs_cli_measure.XXXXXX)
mkdir -p "$measure_tmp/empty" "$measure_tmp/junk"
echo "not a photo" > "$measure_tmp/junk/notes.txt"
printf 'garbage' > "$measure_tmp/junk/broken.jpg"
check "measure: --help lists every stage's options" 0 "$bin" measure --help
for group in "Video (when the input is a video file)" "Camera poses" Landmarks Masks Splats Carving Joints Angles; do
  grep -q "^$group:" /tmp/hs_cli_out.$$ || { echo "FAIL: measure --help lacks $group"; fail=1; }
done
check "measure: needs --out" 2 "$bin" measure "$measure_tmp/empty"
check "measure: missing photo folder" 1 "$bin" measure "$measure_tmp/nowhere" --out "$measure_tmp/out1"
grep -q "photo folder not found" /tmp/hs_cli_err.$$ || { echo "FAIL: measure: missing-folder message"; cat /tmp/hs_cli_err.$$; fail=1; }
check "measure: empty folder" 1 "$bin" measure "$measure_tmp/empty" --out "$measure_tmp/out2"
grep -q "no readable photos" /tmp/hs_cli_err.$$ || { echo "FAIL: measure: empty-folder message"; cat /tmp/hs_cli_err.$$; fail=1; }
check "measure: only unreadable files" 1 "$bin" measure "$measure_tmp/junk" --out "$measure_tmp/out3"
grep -q "skipping .*broken.jpg" /tmp/hs_cli_err.$$ || { echo "FAIL: measure: no warning for the broken photo"; fail=1; }
[[ $(ls "$measure_tmp/junk" | wc -l) == 2 ]] || { echo "FAIL: measure wrote into the photo folder"; fail=1; }
check "measure: output inside the photos is refused" 2 "$bin" measure "$measure_tmp/junk" --out "$measure_tmp/junk/out"
check "measure: bad carving fraction" 2 "$bin" measure "$measure_tmp/junk" --out "$measure_tmp/out4" --carve-fraction 1.5
# The library names the setting; the CLI names the flag it was given by.
grep -q "^handsplatter: the carving fraction must be in (0, 1\]: --carve-fraction$" /tmp/hs_cli_err.$$ \
  || { echo "FAIL: measure: a bad option's error names its flag"; cat /tmp/hs_cli_err.$$; fail=1; }
check "measure: bad QC view count" 2 "$bin" measure "$measure_tmp/junk" --out "$measure_tmp/out4" --qc-min-views 1
grep -q ": --qc-min-views$" /tmp/hs_cli_err.$$ || { echo "FAIL: measure: the QC error names its flag"; cat /tmp/hs_cli_err.$$; fail=1; }
check "measure: no training iterations" 2 "$bin" measure "$measure_tmp/junk" --out "$measure_tmp/out4" --iterations 0
grep -q "^handsplatter: training needs at least 1 iteration: --iterations$" /tmp/hs_cli_err.$$ \
  || { echo "FAIL: measure: the trainer's error names its flag"; cat /tmp/hs_cli_err.$$; fail=1; }
check "measure: bad triangulation name" 2 "$bin" measure "$measure_tmp/junk" --out "$measure_tmp/out5" --triangulation magic
printf 'not a video' > "$measure_tmp/hand.mov"
check "measure: a broken video" 1 "$bin" measure "$measure_tmp/hand.mov" --out "$measure_tmp/out6"
grep -q "not a video FFmpeg can read.*: $measure_tmp/hand.mov$" /tmp/hs_cli_err.$$ \
  || { echo "FAIL: measure: broken-video message"; cat /tmp/hs_cli_err.$$; fail=1; }
[[ ! -e $measure_tmp/out6/result.json && ! -e $measure_tmp/out6/images/.stage.json ]] \
  || { echo "FAIL: measure: a broken video left results"; fail=1; }
check "measure: a file that is neither photos nor video" 1 "$bin" measure "$measure_tmp/junk/notes.txt" --out "$measure_tmp/out7"
grep -q "nor a video" /tmp/hs_cli_err.$$ || { echo "FAIL: measure: not-a-video message"; cat /tmp/hs_cli_err.$$; fail=1; }
check "measure: the video itself as the output is refused" 2 "$bin" measure "$measure_tmp/hand.mov" --out "$measure_tmp/hand.mov"
check "measure: too few video frames is a usage error" 2 "$bin" measure "$measure_tmp/hand.mov" --out "$measure_tmp/out8" --video-frames 2
mkdir -p "$measure_tmp/busy"
flock "$measure_tmp/busy/.lock" sleep 60 &
locker=$!
for _ in $(seq 50); do flock -n "$measure_tmp/busy/.lock" true 2>/dev/null || break; sleep 0.1; done
check "measure: a workspace another run holds is refused" 1 "$bin" measure "$measure_tmp/junk" --out "$measure_tmp/busy"
grep -q "another run is using this output folder.*: $measure_tmp/busy$" /tmp/hs_cli_err.$$ \
  || { echo "FAIL: measure: lock message"; cat /tmp/hs_cli_err.$$; fail=1; }
kill "$locker"; wait "$locker" 2>/dev/null
check "demo: --help" 0 "$bin" demo --help
rm -rf "$measure_tmp"
