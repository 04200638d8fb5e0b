#!/usr/bin/env bash
# The accuracy benchmark: the whole pipeline (COLMAP, MediaPipe, masks, splats, joints, angles)
# over a synthetic cohort, scored against the cohort's true angles.
#
#   bench/accuracy.sh OUT [--n 20] [--seed 7] [--size 960x720] [--samples 3] [--realism clinic]
#                     [--anatomy random] [--mix clinical] [--model webxr] [--factors K]
#                     [-- MEASURE OPTIONS]
#
# The cohort is clinic-like by default: varied anatomy, the clinical poses each drawn per subject,
# hand-held phone captures of a live hand in varied settings (`synth-cohort --help`). --n 0 skips
# it (e.g. to run only the factors). --model makehuman renders MakeHuman's hand instead of the
# WebXR one (mixed: the two in turn); the same --seed gives the same subjects, poses and cameras.
# With --factors K, each realism factor is also measured on its own: K subjects (the same hands
# and poses in every group) rendered as the studio did with default anatomy ("none"), then with
# only one of anatomy, handheld, phone, tremor, setting; OUT/factors/F/ like OUT itself.
#
# OUT/cohort      the rendered cohort (reused when it is already there)
# OUT/study       the study workflow's output (`handsplatter study`): OUT/study/hands/S/HAND one
#                 `measure` workspace per subject, the cohort's table, agreement, Table I, study.html;
#                 re-runs redo only what changed ($CORES hands at once, default all cores)
# OUT/methods/M   per method (triangulation+refinement+definition): the cohort's angles, the
#                 agreement report (.txt) and its statistics (.agreement.csv)
# OUT/poses/      the same per pose of the cohort (rest, random, hyperextended) for three methods
# OUT/table1_*.txt  the paper's Table I (`handsplatter sweep`) for the paper's and our methods
# OUT/registered.csv  views COLMAP registered per subject (the pipeline needs >= 90%)
# OUT/pose_accuracy.csv  per subject, COLMAP's camera centre and rotation errors against the truth
#                 after a similarity (bench/pose_accuracy.sh)
# OUT/summary.md  the tables BENCHMARKS.md quotes
#
# Only the photos are given to `measure`, plus the hand (left/right), which a clinician knows.
set -euo pipefail

HS=${HS:-build/handsplatter}
usage() {
  echo "usage: bench/accuracy.sh OUT [--n N] [--seed S] [--size WxH] [--samples K] [--realism R]" \
       "[--anatomy A] [--mix M] [--model webxr|makehuman|mixed] [--factors K] [-- MEASURE OPTIONS]" >&2
  exit 2
}
[[ $# -ge 1 ]] || usage
OUT=$1; shift
N=20 SEED=7 SIZE=960x720 SAMPLES=3 REALISM=clinic ANATOMY=random MIX=clinical MODEL=webxr FACTORS=0
CORES=${CORES:-$(nproc)}
while [[ $# -gt 0 ]]; do
  case $1 in
    --n) N=$2; shift 2 ;;
    --seed) SEED=$2; shift 2 ;;
    --size) SIZE=$2; shift 2 ;;
    --samples) SAMPLES=$2; shift 2 ;;
    --realism) REALISM=$2; shift 2 ;;
    --anatomy) ANATOMY=$2; shift 2 ;;
    --mix) MIX=$2; shift 2 ;;
    --model) MODEL=$2; shift 2 ;;
    --factors) FACTORS=$2; shift 2 ;;
    --) shift; break ;;
    *) usage ;;
  esac
done
# The study measures with --splats (its Table I sweep needs the cloud), so every method is scored,
# the paper's and the cloud refinements too (the default method's angles are the same with and
# without them: measure_test checks it).
MEASURE_ARGS=("$@")
[[ -x $HS ]] || { echo "accuracy.sh: $HS not found (build first: bash scripts/setup.sh)" >&2; exit 1; }

# render DIR N REALISM ANATOMY: the cohort, unless it is already complete.
render() {
  [[ -f $1/truth_angles.csv ]] && return
  rm -rf "$1"
  "$HS" synth-cohort --n "$2" --seed "$SEED" --size "$SIZE" --samples "$SAMPLES" --realism "$3" \
    --anatomy "$4" --mix "$MIX" --model "$MODEL" --out "$1"
}

# measure_all COHORT OUTDIR: the cohort (its study.csv) through the study workflow into
# OUTDIR/study (`handsplatter study`: resumable, only what changed is redone), scored against the
# truth; hands that failed to OUTDIR/failures.txt, registered views to OUTDIR/registered.csv.
measure_all() {
  local cohort=$1 out=$2
  "$HS" study "$cohort/study.csv" --out "$out/study" --reference "$cohort/truth_angles.csv" \
    --cores "$CORES" --measure "${MEASURE_ARGS[*]}" ||
    echo "accuracy.sh: the study workflow reported a failure (see above); scoring what finished" >&2
  python3 - "$out" "$cohort" <<'PY'
import csv, json, os, sys
out, cohort = sys.argv[1], sys.argv[2]
with open(os.path.join(out, "failures.txt"), "w") as failures, \
     open(os.path.join(out, "registered.csv"), "w") as registered:
    registered.write("subject,registered,views\n")
    for h in csv.DictReader(open(os.path.join(cohort, "study.csv"))):
        ws = os.path.join(out, "study", "hands", h["subject"], h["hand"])
        views = len(os.listdir(os.path.join(cohort, h["photos"])))
        try:
            outcome = json.load(open(os.path.join(ws, "outcome.json")))
        except (OSError, ValueError):
            outcome = {"status": "not run", "error": "the workflow did not reach it"}
        if outcome["status"] != "measured":
            failures.write(f"{h['subject']}: {outcome['error']}\n")
        try:
            poses = json.load(open(os.path.join(ws, "result.json")))["stages"]["poses"]
            registered.write(f"{h['subject']},{poses['registered']},{poses['total']}\n")
        except (OSError, KeyError, ValueError):
            registered.write(f"{h['subject']},0,{views}\n")
PY
}

# registration OUTDIR: one line on the registered views.
registration() {
  awk -F, 'NR > 1 { n++; r += $2; v += $3; if ($2 < 0.9 * $3) low++; if (min == "" || $2 / $3 < min) min = $2 / $3 }
    END { printf "registered %d of %d views (%.1f%%); lowest subject %.0f%%; subjects below 90%%: %d\n",
          r, v, 100 * r / v, 100 * min, low }' "$1/registered.csv"
}

if ((FACTORS > 0)); then
  factor_rows=()
  for factor in none anatomy handheld phone tremor setting; do
    dir=$OUT/factors/$factor
    case $factor in
      none) render "$dir/cohort" "$FACTORS" studio default ;;
      anatomy) render "$dir/cohort" "$FACTORS" studio random ;;
      *) render "$dir/cohort" "$FACTORS" "$factor" default ;;
    esac
    measure_all "$dir/cohort" "$dir"
    [[ -f $dir/study/cohort/angles.csv ]] || continue
    cp "$dir/study/cohort/angles.csv" "$dir/default.csv"
    "$HS" -q agreement --reference "$dir/cohort/truth_angles.csv" --measured "$dir/default.csv" \
      --csv "$dir/default.agreement.csv" > "$dir/default.txt"
    factor_rows+=("$(awk -F, -v f="$factor" -v reg="$(registration "$dir")" 'NR > 1 && $1 == "all" {
        printf "| %s | %d | %+.1f | %.1f to %.1f | %.1f | %s |", f, $3, $4, $8, $9, $30, reg }' "$dir/default.agreement.csv")")
  done
  common=()
  for factor in none anatomy handheld phone tremor setting; do
    dir=$OUT/factors/$factor
    [[ -f $dir/default.csv ]] && common+=("$factor=$dir/default.csv,$dir/cohort/truth_angles.csv")
  done
  {
    echo "Realism factors, each on its own ($FACTORS subjects each, seed $SEED, $SIZE, mix $MIX; default method)"
    echo
    echo "| factor | joints | bias | 95% limits of agreement | MAE | registration |"
    echo "| --- | --- | --- | --- | --- | --- |"
    printf '%s\n' "${factor_rows[@]}"
    echo
    echo "The same, on the joints every factor's group measured (QC excludes different joints in each):"
    echo
    python3 "$(dirname "${BASH_SOURCE[0]}")/common_joints.py" "${common[@]}"
  } > "$OUT/factors.md"
  cat "$OUT/factors.md"
fi
((N > 0)) || exit 0

COHORT=$OUT/cohort
TRUTH=$COHORT/truth_angles.csv
mkdir -p "$OUT/methods"
render "$COHORT" "$N" "$REALISM" "$ANATOMY"
measure_all "$COHORT" "$OUT"
HS=$HS bash "$(dirname "$0")/pose_accuracy.sh" "$COHORT" "$OUT/study/hands" > "$OUT/pose_accuracy.csv"

shopt -s nullglob
tables=("$OUT"/study/hands/*/*/angles_all.csv)
[[ ${#tables[@]} -gt 0 ]] || { echo "accuracy.sh: no subject was measured" >&2; exit 1; }
# The method column found by its name (angles_all.csv has gained columns before).
methods=$(awk -F, 'FNR == 1 { for (i = 1; i <= NF; i++) if ($i == "method") c = i; next } { print $c }' \
  "${tables[@]}" | sort -u)
for m in $methods; do
  awk -F, -v m="$m" 'FNR == 1 { for (i = 1; i <= NF; i++) if ($i == "method") c = i }
    NR == 1 || (FNR > 1 && $c == m)' "${tables[@]}" > "$OUT/methods/$m.csv"
  # A method whose every joint QC excluded has nothing to score (row() prints a dash row).
  "$HS" -q agreement --reference "$TRUTH" --measured "$OUT/methods/$m.csv" \
    --csv "$OUT/methods/$m.agreement.csv" > "$OUT/methods/$m.txt" 2>&1 ||
    rm -f "$OUT/methods/$m.agreement.csv"
done

# Per pose (each subject's truth/capture.json) for the default
# method, the paper's control and robust + paper.
default=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "method") c = i; next } { print $c; exit }' \
  "$OUT/study/cohort/angles.csv")
mkdir -p "$OUT/poses"
poses=$(grep -ho '"pose": *"[a-z]*"' "$COHORT"/subject_*/truth/capture.json | grep -o '"[a-z]*"$' | tr -d '"' | sort -u)
for pose in $poses; do
  subjects=$(grep -l "\"pose\": *\"$pose\"" "$COHORT"/subject_*/truth/capture.json | sed 's#.*/\(subject_[^/]*\)/truth/capture.json#\1#' | paste -sd' ')
  for m in "$default" paper+none+paper robust+none+paper; do
    awk -F, -v list="$subjects" 'BEGIN { n = split(list, s, " "); for (i = 1; i <= n; i++) keep[s[i]] = 1 }
      NR == 1 || keep[$1]' "$OUT/methods/$m.csv" > "$OUT/poses/$pose.$m.csv"
    # A pose whose every joint QC excluded for a method has nothing to score.
    "$HS" -q agreement --reference "$TRUTH" --measured "$OUT/poses/$pose.$m.csv" \
      --csv "$OUT/poses/$pose.$m.agreement.csv" > "$OUT/poses/$pose.$m.txt" 2>&1 \
      || rm -f "$OUT/poses/$pose.$m.agreement.csv"
  done
done

workspaces=()
for t in "${tables[@]}"; do workspaces+=("$(dirname "$t")"); done
cp "$OUT/study/sweep/table1.txt" "$OUT/table1_paper.txt"  # the study's sweep: the paper's methods
"$HS" -q sweep "${workspaces[@]}" --reference "$TRUTH" --triangulation robust --definition anatomical \
  > "$OUT/table1_robust_anatomical.txt"

# One row per method (all joints), then the default method per finger and per joint.
row() {  # agreement.csv grouping -> markdown rows (a dash row when there is nothing to score)
  [[ -f $1 ]] || { printf '| %s | %s | 0 | - | - | - | - | - |\n' "$3" "$2"; return; }
  awk -F, -v grouping="$2" -v label="$3" 'NR > 1 && $1 == grouping {
      gsub(/"/, "", $2)
      rm = ($21 == "" ? "-" : sprintf("%.1f to %.1f", $21, $24))
      printf "| %s | %s | %d | %+.1f | %.1f to %.1f | %s | %.1f | %.0f%% |\n", label, $2, $3, $4, $8, $9, rm, $30, 100 * $32
    }' "$1"
}
{
  echo "Cohort: $COHORT ($(ls -d "$COHORT"/subject_*/ | wc -l) subjects, hand model $MODEL, realism $REALISM, anatomy $ANATOMY, mix $MIX); measured: ${#tables[@]}; failures: $(wc -l < "$OUT/failures.txt")"
  echo "COLMAP: $(registration "$OUT")"
  python3 - "$OUT/pose_accuracy.csv" <<'PY'
import csv, statistics, sys
rows = list(csv.DictReader(open(sys.argv[1])))
if rows:
    print(f"Camera poses after a similarity: median over subjects of each subject's median centre error "
          f"{statistics.median(float(r['median_centre_mm']) for r in rows):.2f} mm (worst view "
          f"{max(float(r['max_centre_mm']) for r in rows):.1f} mm), rotation "
          f"{statistics.median(float(r['median_rotation_deg']) for r in rows):.2f}° (worst view "
          f"{max(float(r['max_rotation_deg']) for r in rows):.2f}°); looser mappings ran on "
          f"{sum(int(r['retries']) > 0 for r in rows)} of {len(rows)} subjects")
PY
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
  if [[ -f $OUT/factors.md ]]; then echo; cat "$OUT/factors.md"; fi
} > "$OUT/summary.md"
cat "$OUT/summary.md"
