#!/usr/bin/env bash
# The accuracy benchmark: the whole pipeline (COLMAP, MediaPipe, masks, splats, joints, angles)
# over a synthetic cohort, scored against the cohort's true angles.
#
#   bench/accuracy.sh OUT [--n 20] [--seed 7] [--size 960x720] [--samples 3] [-- MEASURE OPTIONS]
#
# OUT/cohort      the rendered cohort (reused when it is already there)
# OUT/measure/S   one `measure` workspace per subject (re-runs reuse every unchanged stage)
# OUT/methods/M   per method (triangulation+refinement+definition): the cohort's angles, the
#                 agreement report (.txt) and its statistics (.agreement.csv)
# OUT/poses/      the same per pose of the cohort (rest, random, hyperextended) for three methods
# OUT/table1_*.txt  the paper's Table I (`handsplatter sweep`) for the paper's and our methods
# OUT/summary.md  the tables BENCHMARKS.md quotes
#
# Only the photos are given to `measure`, plus the hand (left/right), which a clinician knows.
set -euo pipefail

HS=${HS:-build/handsplatter}
usage() { echo "usage: bench/accuracy.sh OUT [--n N] [--seed S] [--size WxH] [--samples K] [-- MEASURE OPTIONS]" >&2; exit 2; }
[[ $# -ge 1 ]] || usage
OUT=$1; shift
N=20 SEED=7 SIZE=960x720 SAMPLES=3
while [[ $# -gt 0 ]]; do
  case $1 in
    --n) N=$2; shift 2 ;;
    --seed) SEED=$2; shift 2 ;;
    --size) SIZE=$2; shift 2 ;;
    --samples) SAMPLES=$2; shift 2 ;;
    --) shift; break ;;
    *) usage ;;
  esac
done
MEASURE_ARGS=("$@")
[[ -x $HS ]] || { echo "accuracy.sh: $HS not found (build first: bash scripts/setup.sh)" >&2; exit 1; }

COHORT=$OUT/cohort
TRUTH=$COHORT/truth_angles.csv
mkdir -p "$OUT/measure" "$OUT/methods"
if [[ ! -f $TRUTH ]]; then
  rm -rf "$COHORT"
  "$HS" synth-cohort --n "$N" --seed "$SEED" --size "$SIZE" --samples "$SAMPLES" --out "$COHORT"
fi

: > "$OUT/failures.txt"
for subject_dir in "$COHORT"/subject_*/; do
  name=$(basename "$subject_dir")
  hand=$(grep -o '"hand": *"[a-z]*"' "$subject_dir/truth/capture.json" | head -1 | grep -o 'left\|right')
  echo "== $name ($hand hand)"
  if ! "$HS" measure "$subject_dir/images" --out "$OUT/measure/$name" --subject "$name" --hand "$hand" \
       "${MEASURE_ARGS[@]}"; then
    echo "$name: measure failed (see $OUT/measure/$name)" | tee -a "$OUT/failures.txt"
  fi
done

shopt -s nullglob
tables=("$OUT"/measure/*/angles_all.csv)
[[ ${#tables[@]} -gt 0 ]] || { echo "accuracy.sh: no subject was measured" >&2; exit 1; }
methods=$(awk -F, 'FNR > 1 { print $6 }' "${tables[@]}" | sort -u)
for m in $methods; do
  awk -F, -v m="$m" 'NR == 1 || (FNR > 1 && $6 == m)' "${tables[@]}" > "$OUT/methods/$m.csv"
  "$HS" -q agreement --reference "$TRUTH" --measured "$OUT/methods/$m.csv" \
    --csv "$OUT/methods/$m.agreement.csv" > "$OUT/methods/$m.txt"
done

# Per pose (rest, random, hyperextended: each subject's truth/capture.json) for the default
# method, the paper's control and robust + paper.
default=$(awk -F, 'FNR == 2 { print $6; exit }' "$OUT"/measure/*/angles.csv)
mkdir -p "$OUT/poses"
poses=$(grep -ho '"pose": *"[a-z]*"' "$COHORT"/subject_*/truth/capture.json | grep -o '"[a-z]*"$' | tr -d '"' | sort -u)
for pose in $poses; do
  subjects=$(grep -l "\"pose\": *\"$pose\"" "$COHORT"/subject_*/truth/capture.json | sed 's#.*/\(subject_[^/]*\)/truth/capture.json#\1#' | paste -sd' ')
  for m in "$default" paper+none+paper robust+none+paper; do
    awk -F, -v list="$subjects" 'BEGIN { n = split(list, s, " "); for (i = 1; i <= n; i++) keep[s[i]] = 1 }
      NR == 1 || keep[$1]' "$OUT/methods/$m.csv" > "$OUT/poses/$pose.$m.csv"
    "$HS" -q agreement --reference "$TRUTH" --measured "$OUT/poses/$pose.$m.csv" \
      --csv "$OUT/poses/$pose.$m.agreement.csv" > "$OUT/poses/$pose.$m.txt"
  done
done

workspaces=()
for t in "${tables[@]}"; do workspaces+=("$(dirname "$t")"); done
"$HS" -q sweep "${workspaces[@]}" --reference "$TRUTH" --triangulation paper --definition paper \
  > "$OUT/table1_paper.txt"
"$HS" -q sweep "${workspaces[@]}" --reference "$TRUTH" --triangulation robust --definition anatomical \
  > "$OUT/table1_robust_anatomical.txt"

# One row per method (all joints), then the default method per finger and per joint.
row() {  # agreement.csv grouping -> markdown rows
  awk -F, -v grouping="$2" -v label="$3" 'NR > 1 && $1 == grouping {
      gsub(/"/, "", $2)
      rm = ($21 == "" ? "-" : sprintf("%.1f to %.1f", $21, $24))
      printf "| %s | %s | %d | %+.1f | %.1f to %.1f | %s | %.1f | %.0f%% |\n", label, $2, $3, $4, $8, $9, rm, $30, 100 * $32
    }' "$1"
}
{
  echo "Cohort: $COHORT ($(ls -d "$COHORT"/subject_*/ | wc -l) subjects); measured: ${#tables[@]}; failures: $(wc -l < "$OUT/failures.txt")"
  echo "Measure options: ${MEASURE_ARGS[*]:-(defaults)}; default method: $default"
  echo
  echo "| method | group | n | bias | 95% limits of agreement | same, repeated measures | MAE | within 5° |"
  echo "| --- | --- | --- | --- | --- | --- | --- | --- |"
  for m in $methods; do row "$OUT/methods/$m.agreement.csv" all "$m"; done
  echo
  echo "| method | group | n | bias | 95% limits of agreement | same, repeated measures | MAE | within 5° |"
  echo "| --- | --- | --- | --- | --- | --- | --- | --- |"
  row "$OUT/methods/$default.agreement.csv" finger "$default"
  row "$OUT/methods/$default.agreement.csv" joint "$default"
  echo
  echo "| method | pose | n | bias | 95% limits of agreement | same, repeated measures | MAE | within 5° |"
  echo "| --- | --- | --- | --- | --- | --- | --- | --- |"
  for pose in $poses; do
    for m in "$default" paper+none+paper robust+none+paper; do
      row "$OUT/poses/$pose.$m.agreement.csv" all "$m" | sed "s/| all |/| $pose |/"
    done
  done
} > "$OUT/summary.md"
cat "$OUT/summary.md"
