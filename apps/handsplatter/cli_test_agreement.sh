# Sourced by cli_test.sh (uses $bin, check, $fail): `handsplatter agreement` as a user meets it.
agreement_dir=$(mktemp -d)
{
  echo "subject,hand,finger,joint,angle_deg"
  for s in 1 2 3 4 5 6; do
    for f in thumb index small; do
      echo "S$s,right,$f,MCP,$((s * 7 + ${#f}))"
      echo "S$s,right,$f,PIP,$((s * 5 + 2 * ${#f}))"
    done
  done
} >"$agreement_dir/ref.csv"
# Measured: reference plus a pattern of errors; one excluded value, one row the reference lacks.
awk -F, 'NR == 1 { print; next }
         NR == 5 { print $1 "," $2 "," $3 "," $4 ","; next }
         { print $1 "," $2 "," $3 "," $4 "," $5 + (NR % 5) - 1.5 }
         END { print "S9,right,index,PIP,40" }' "$agreement_dir/ref.csv" >"$agreement_dir/meas.csv"

check "agreement: good run" 0 "$bin" agreement --reference "$agreement_dir/ref.csv" \
  --measured "$agreement_dir/meas.csv" --by finger,joint,finger-joint \
  --csv "$agreement_dir/out/a.csv" --json "$agreement_dir/out/a.json" --plot "$agreement_dir/plots"
grep -q "^all  *35 " /tmp/hs_cli_out.$$ || { echo "FAIL: agreement table lacks the 35 pairs"; cat /tmp/hs_cli_out.$$; fail=1; }
grep -q "1 row excluded" /tmp/hs_cli_out.$$ || { echo "FAIL: excluded row not reported"; fail=1; }
grep -q "measured line 38: subject S9" /tmp/hs_cli_out.$$ || { echo "FAIL: unmatched row not listed"; fail=1; }
grep -q "exact (Carkeet 2015" /tmp/hs_cli_out.$$ || { echo "FAIL: printed interval kind not stated"; fail=1; }
[[ $(wc -l <"$agreement_dir/out/a.csv") == 13 ]] || { echo "FAIL: agreement CSV should have 1 + 12 rows"; fail=1; }
grep -q '"printed_ci"' "$agreement_dir/out/a.json" || { echo "FAIL: agreement JSON"; fail=1; }
[[ -s $agreement_dir/plots/bland_altman_all.svg && -s $agreement_dir/plots/bland_altman_finger-joint_small_PIP.svg ]] ||
  { echo "FAIL: Bland-Altman SVGs missing"; ls "$agreement_dir/plots"; fail=1; }

check "agreement: an unknown grouping" 2 "$bin" agreement --reference "$agreement_dir/ref.csv" \
  --measured "$agreement_dir/meas.csv" --by finger,hand
grep -q "^handsplatter: unknown grouping 'hand' (use finger, joint, finger-joint): --by$" /tmp/hs_cli_err.$$ \
  || { echo "FAIL: agreement: the grouping error names --by"; cat /tmp/hs_cli_err.$$; fail=1; }

check "agreement: --ci approx" 0 "$bin" agreement --reference "$agreement_dir/ref.csv" \
  --measured "$agreement_dir/meas.csv" --ci approx
grep -q "approximate (Bland & Altman 1999)" /tmp/hs_cli_out.$$ || { echo "FAIL: --ci approx not stated"; fail=1; }

# The measured table excludes one of S1's joints: unbalanced, so the two estimators differ.
check "agreement: --repeated zou2013" 0 "$bin" agreement --reference "$agreement_dir/ref.csv" \
  --measured "$agreement_dir/meas.csv" --repeated zou2013 --csv "$agreement_dir/out/z.csv"
grep -q "estimator zou2013: Zou 2013" /tmp/hs_cli_out.$$ || { echo "FAIL: zou2013 not named"; fail=1; }
awk -F, 'NR > 1 && $NF != "zou2013" { bad = 1 } END { exit bad }' "$agreement_dir/out/z.csv" ||
  { echo "FAIL: the CSV does not name zou2013 on every row"; fail=1; }
[[ $(awk -F, 'NR == 2 { print $19 }' "$agreement_dir/out/z.csv") != $(awk -F, 'NR == 2 { print $19 }' "$agreement_dir/out/a.csv") ]] ||
  { echo "FAIL: zou2013 and ba2007 gave the same bias on unbalanced data"; fail=1; }
check "agreement: unknown --repeated is a usage error" 2 "$bin" agreement \
  --reference "$agreement_dir/ref.csv" --measured "$agreement_dir/meas.csv" --repeated lmm

printf 'subject,finger,joint,angle_deg\nS1,index,PIP,12\nS1,index,DIP,1o\n' >"$agreement_dir/bad.csv"
check "agreement: malformed CSV is a runtime error" 1 "$bin" agreement \
  --reference "$agreement_dir/ref.csv" --measured "$agreement_dir/bad.csv"
grep -q "bad.csv line 3" /tmp/hs_cli_err.$$ || { echo "FAIL: error lacks the line"; cat /tmp/hs_cli_err.$$; fail=1; }
[[ $(wc -l </tmp/hs_cli_err.$$) == 1 ]] || { echo "FAIL: error is not one line"; fail=1; }

printf 'subject,finger,joint,angle_deg\nS1,index,PIP,12\nS1,Index,pip,13\n' >"$agreement_dir/dup.csv"
check "agreement: duplicate row is a runtime error" 1 "$bin" agreement \
  --reference "$agreement_dir/dup.csv" --measured "$agreement_dir/meas.csv"
grep -q "duplicate row.*first at line 2.*dup.csv line 3" /tmp/hs_cli_err.$$ ||
  { echo "FAIL: duplicate error"; cat /tmp/hs_cli_err.$$; fail=1; }

printf 'subject,finger,angle_deg\nS1,index,12\n' >"$agreement_dir/nojoint.csv"
check "agreement: missing column is a runtime error" 1 "$bin" agreement \
  --reference "$agreement_dir/nojoint.csv" --measured "$agreement_dir/meas.csv"
grep -q "missing column 'joint'.*nojoint.csv line 1" /tmp/hs_cli_err.$$ ||
  { echo "FAIL: missing-column error"; cat /tmp/hs_cli_err.$$; fail=1; }

check "agreement: missing --measured is a usage error" 2 "$bin" agreement \
  --reference "$agreement_dir/ref.csv"
check "agreement: unknown --ci is a usage error" 2 "$bin" agreement \
  --reference "$agreement_dir/ref.csv" --measured "$agreement_dir/meas.csv" --ci bootstrap
check "agreement: --agreement outside (0,1) is a usage error" 2 "$bin" agreement \
  --reference "$agreement_dir/ref.csv" --measured "$agreement_dir/meas.csv" --agreement 1.5
# Verdicts: a measured table with qc; wide readings are left out unless --include ok,wide, and a
# table of only wide readings is an answer that says so (a study goes on), not a failure.
awk -F, 'NR == 1 { print $0 ",ci95_low,ci95_high,qc"; next }
         { v = $5 + 2; print $0 "," v - 5 "," v + 5 "," (NR % 2 ? "wide" : "ok") }' \
  "$agreement_dir/ref.csv" >"$agreement_dir/verdicts.csv"
check "agreement: wide readings left out" 0 "$bin" agreement --reference "$agreement_dir/ref.csv" \
  --measured "$agreement_dir/verdicts.csv"
grep -q "^all  *18 " /tmp/hs_cli_out.$$ || { echo "FAIL: agreement should pair the 18 ok rows"; cat /tmp/hs_cli_out.$$; fail=1; }
grep -q "^18 readings with a value left out by their verdict" /tmp/hs_cli_out.$$ ||
  { echo "FAIL: left-out readings not counted"; fail=1; }
grep -q "95%: 18 of 18 (100%)" /tmp/hs_cli_out.$$ || { echo "FAIL: interval coverage line"; cat /tmp/hs_cli_out.$$; fail=1; }
check "agreement: --include ok,wide" 0 "$bin" agreement --reference "$agreement_dir/ref.csv" \
  --measured "$agreement_dir/verdicts.csv" --include ok,wide
grep -q "^all  *36 " /tmp/hs_cli_out.$$ || { echo "FAIL: --include ok,wide should pair all 36"; fail=1; }
awk -F, 'NR == 1 { print; next } { sub(/,ok$/, ",wide"); print }' "$agreement_dir/verdicts.csv" >"$agreement_dir/wide.csv"
check "agreement: only wide readings" 0 "$bin" agreement --reference "$agreement_dir/ref.csv" \
  --measured "$agreement_dir/wide.csv" --json "$agreement_dir/out/wide.json" --csv "$agreement_dir/out/wide.csv"
grep -q "^no pair to compare: every reading .* (36 left out); --include ok,wide" /tmp/hs_cli_out.$$ ||
  { echo "FAIL: only-wide message"; cat /tmp/hs_cli_out.$$; fail=1; }
grep -q '"left_out": 36' "$agreement_dir/out/wide.json" || { echo "FAIL: only-wide JSON"; fail=1; }
check "agreement: --include failed is a usage error" 2 "$bin" agreement --reference "$agreement_dir/ref.csv" \
  --measured "$agreement_dir/verdicts.csv" --include failed
rm -rf "$agreement_dir"
