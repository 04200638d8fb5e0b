#!/usr/bin/env bash
# Camera-pose accuracy of finished `measure` workspaces against their synthetic truth: per
# subject, the views COLMAP registered (first mapping, and after the looser mappings that ran) and the
# camera centre (mm) and rotation (degrees) errors after the best similarity
# (`handsplatter inspect --truth`, sfm/pose_error.h).
#
#   bench/pose_accuracy.sh COHORT MEASURE > poses.csv
#
# COHORT holds SUBJECT/truth (synth-cohort's output), MEASURE holds SUBJECT/ workspaces or, as
# the study workflow writes them, SUBJECT/HAND/ workspaces.
set -euo pipefail
HS=${HS:-build/handsplatter}
[[ $# -eq 2 ]] || { echo "usage: bench/pose_accuracy.sh COHORT MEASURE" >&2; exit 2; }
cohort=$1 measure=$2
echo "subject,views,first_registered,registered,retries,median_centre_mm,max_centre_mm,median_rotation_deg,max_rotation_deg"
for ws in "$measure"/*/; do
  name=$(basename "$ws")
  for hand in left right; do [[ -d $ws/$hand/poses ]] && ws=$ws/$hand/; done
  [[ -f $ws/poses/.stage.json && -d $cohort/$name/truth ]] || continue
  errors=$("$HS" inspect --json --truth "$cohort/$name/truth" "$ws/poses/sparse")
  python3 - "$name" "$ws/poses/.stage.json" "$errors" <<'PY'
import json, sys
r = json.loads(sys.argv[3])["pose_error"]
stage = json.load(open(sys.argv[2]))["summary"]
views = len(r["views"]) + len(r["missing"])
first = stage.get("colmap_first_registered", len(r["views"]))
# Workspaces from before the second looser mapping recorded a flag instead of a count.
retries = stage.get("colmap_retries", 1 if stage.get("colmap_retried") else 0)
print(f"{sys.argv[1]},{views},{first},{len(r['views'])},{retries},{r['median_centre_error']:.2f},"
      f"{r['max_centre_error']:.2f},{r['median_rotation_deg']:.3f},{r['max_rotation_deg']:.3f}")
PY
done
