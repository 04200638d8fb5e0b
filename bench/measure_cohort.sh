#!/usr/bin/env bash
# One configuration of `measure` over a rendered cohort, for comparing configurations on the
# default method (e.g. COLMAP's matching before and after a change, or the same one twice for
# the run-to-run noise): every subject's photos measured with the given options, their
# angles.csv gathered, and per subject the views registered, the poses stage's time, the whole
# run's wall and CPU time and COLMAP's camera error against the truth.
#
#   bench/measure_cohort.sh COHORT OUT [--subjects "subject_01 subject_05"] [-- MEASURE OPTIONS]
#
# COHORT is a `synth-cohort` folder of photos or of videos (`--video`: each subject's video is
# measured instead of its images/); OUT/measure/S the workspaces (a re-run resumes them),
# OUT/angles.csv the angles of every subject, OUT/runs.csv the per-subject figures. Score with
# bench/score_methods.py COHORT common A=OUT1/angles.csv B=OUT2/angles.csv.
set -euo pipefail
HS=${HS:-build/handsplatter}
usage() { echo "usage: bench/measure_cohort.sh COHORT OUT [--subjects LIST] [-- MEASURE OPTIONS]" >&2; exit 2; }
[[ $# -ge 2 ]] || usage
cohort=$1 out=$2
shift 2
subjects=""
while [[ $# -gt 0 ]]; do
  case $1 in
    --subjects) subjects=$2; shift 2 ;;
    --) shift; break ;;
    *) usage ;;
  esac
done
[[ -f $cohort/truth_angles.csv ]] || { echo "measure_cohort.sh: $cohort is not a synth-cohort folder" >&2; exit 1; }
[[ -n $subjects ]] || subjects=$(cd "$cohort" && ls -d subject_* | tr '\n' ' ')
mkdir -p "$out/measure"
echo "subject,registered,views,poses_s,wall_s,cpu_s,median_centre_mm,max_centre_mm,median_rotation_deg,max_rotation_deg" > "$out/runs.csv"
first=1
for name in $subjects; do
  dir=$cohort/$name
  hand=$(grep -o '"hand": *"[a-z]*"' "$dir/truth/capture.json" | head -1 | grep -o 'left\|right')
  input=$dir/images
  if [[ ! -d $input ]]; then
    input=""
    for v in "$dir"/*.mp4 "$dir"/*.mov "$dir"/*.mkv; do [[ -f $v ]] && { input=$v; break; }; done
  fi
  [[ -n $input ]] || { echo "measure_cohort.sh: $dir has neither images/ nor a video" >&2; exit 1; }
  echo "== $name ($hand hand)" >&2
  # Exit 1 with a whole workspace is a hand measured with no joint (its reasons are in
  # angles.csv); without result.json the run itself failed and the subject is left out.
  if ! /usr/bin/time -f '%e %U %S' -o "$out/measure/$name.time" \
    "$HS" --quiet measure "$input" --out "$out/measure/$name" --subject "$name" --hand "$hand" "$@" \
    > "$out/measure/$name.log" 2>&1; then
    echo "measure_cohort.sh: $name: measure failed: $(tail -n 1 "$out/measure/$name.log")" >&2
    [[ -f $out/measure/$name/result.json ]] || continue
  fi
  "$HS" inspect --json --truth "$dir/truth" "$out/measure/$name/poses/sparse" > "$out/measure/$name.poses.json"
  python3 - "$out/measure/$name" "$name" >> "$out/runs.csv" <<'PY'
import json, sys
ws, name = sys.argv[1:]
r = json.load(open(ws + "/result.json"))
views = len(r["stages"]["images"]["names"])  # the photos, or the frames taken from a video
wall, user, system = (float(x) for x in open(ws + ".time").read().split()[-3:])  # after any "Command exited" line
e = json.load(open(ws + ".poses.json"))["pose_error"]
print(f"{name},{r['stages']['poses']['registered']},{views},{r['timings_s']['poses']:.1f},{wall:.1f},"
      f"{user + system:.1f},{e['median_centre_error']:.2f},{e['max_centre_error']:.2f},"
      f"{e['median_rotation_deg']:.3f},{e['max_rotation_deg']:.3f}")
PY
  if [[ $first == 1 ]]; then cat "$out/measure/$name/angles.csv"; first=0
  else tail -n +2 "$out/measure/$name/angles.csv"; fi
done > "$out/angles.csv"
column -s, -t < "$out/runs.csv"
