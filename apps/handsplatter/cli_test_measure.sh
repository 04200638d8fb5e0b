# `handsplatter measure` and `demo` (sourced by cli_test.sh: uses check, $bin, $fail): the
# errors a user meets before any heavy stage runs. The end-to-end run is pipeline/measure's test.
measure_tmp=$(mktemp -d /tmp/hs_cli_measure.XXXXXX)
mkdir -p "$measure_tmp/empty" "$measure_tmp/junk"
echo "not a photo" > "$measure_tmp/junk/notes.txt"
printf 'garbage' > "$measure_tmp/junk/broken.jpg"
check "measure: --help lists every stage's options" 0 "$bin" measure --help
for group in "Camera poses" Landmarks Masks Splats Carving Joints Angles; do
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
check "measure: bad triangulation name" 2 "$bin" measure "$measure_tmp/junk" --out "$measure_tmp/out5" --triangulation magic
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
