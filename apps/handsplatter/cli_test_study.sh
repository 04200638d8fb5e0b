# Sourced by cli_test.sh (uses $bin, check, $fail): `handsplatter study` refusing what it must,
# before Snakemake or any measure runs (the workflow itself: study/workflow).
study_dir=$(mktemp -d)
mkdir -p "$study_dir/trial/P1/left/photos"
printf 'x' >"$study_dir/trial/P1/left/photos/a.jpg"

check "study: missing study is a runtime error" 1 "$bin" study "$study_dir/nowhere" --out "$study_dir/out"
grep -q "no such study folder or manifest" /tmp/hs_cli_err.$$ || { echo "FAIL: missing study message"; cat /tmp/hs_cli_err.$$; fail=1; }

mkdir -p "$study_dir/trial/P2/both"
printf 'x' >"$study_dir/trial/P2/both/a.jpg"
check "study: a hand folder not left/right is a runtime error" 1 "$bin" study "$study_dir/trial" --out "$study_dir/out"
grep -q "must be called left or right: .*P2/both" /tmp/hs_cli_err.$$ || { echo "FAIL: hand folder message"; cat /tmp/hs_cli_err.$$; fail=1; }
rm -rf "$study_dir/trial/P2"

check "study: output inside the study is a usage error" 2 "$bin" study "$study_dir/trial" --out "$study_dir/trial/out"
[[ ! -e $study_dir/trial/out ]] || { echo "FAIL: study wrote into the study folder"; fail=1; }

check "study: unknown --repeated is a usage error" 2 "$bin" study "$study_dir/trial" --out "$study_dir/out" --repeated lmm

# Without snakemake on PATH (PATH keeps only a folder without it).
mkdir -p "$study_dir/bin"
check "study: snakemake missing is a runtime error" 1 env PATH="$study_dir/bin" "$bin" study "$study_dir/trial" --out "$study_dir/out"
grep -q "snakemake not found on PATH" /tmp/hs_cli_err.$$ || { echo "FAIL: snakemake-missing message"; cat /tmp/hs_cli_err.$$; fail=1; }

if command -v snakemake >/dev/null && command -v flock >/dev/null; then
  mkdir -p "$study_dir/out"
  flock "$study_dir/out/.study.lock" sleep 20 &
  lock_holder=$!
  sleep 0.5
  check "study: a second study on one output folder is a runtime error" 1 "$bin" study "$study_dir/trial" --out "$study_dir/out"
  grep -q "another .handsplatter study. is running here" /tmp/hs_cli_err.$$ || { echo "FAIL: busy message"; cat /tmp/hs_cli_err.$$; fail=1; }
  kill "$lock_holder" 2>/dev/null; wait "$lock_holder" 2>/dev/null

  # Its only hand's "photo" is not an image: measure fails, so nothing can be scored.
  check "study: no hand measurable is a runtime error" 1 "$bin" study "$study_dir/trial" --out "$study_dir/out2" --cores 1
  grep -q "P1 left could not be measured: no readable photos" /tmp/hs_cli_err.$$ ||
    { echo "FAIL: the failed hand is not named"; cat /tmp/hs_cli_err.$$; fail=1; }
  grep -q "no hand of the study could be measured" /tmp/hs_cli_err.$$ /tmp/hs_cli_out.$$ ||
    { echo "FAIL: the workflow's reason is not shown"; fail=1; }
  grep -q "^handsplatter: the study workflow failed" /tmp/hs_cli_err.$$ ||
    { echo "FAIL: no final error line"; fail=1; }
fi
rm -rf "$study_dir"
