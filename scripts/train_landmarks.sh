#!/usr/bin/env bash
# Regenerates the anatomical landmark model (data/models/README.md) from a clean checkout, in
# one go: renders the training hand's captures, crops them as the palm detector frames a view,
# fine-tunes MediaPipe's full landmark model on them and writes the model with its report.
#
#   scripts/train_landmarks.sh [WORK]        (default WORK: build/train_landmarks)
#
# Environment: HS_TRAIN_HAND=webxr|makehuman (default webxr: the shipped model's), HS_BUILD_DIR
# (default build/, built by scripts/setup.sh with libtorch-dev). The renders are resumable:
# a cohort whose truth_angles.csv exists is kept, so a re-run after an interruption goes on.
# Writes WORK/hand_landmark_anatomical.tflite and WORK/report.json; nothing in data/ (copy the
# model there and pin its sha256 in scripts/assets.sha256 to ship it).
# Wall time on the 2-core machine: BENCHMARKS.md, "Landmarks at the joints".
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${HS_BUILD_DIR:-$repo/build}"
work="${1:-$build/train_landmarks}"
hand="${HS_TRAIN_HAND:-webxr}"
hs="$build/handsplatter"
for tool in "$hs" "$build/tools/landmark_crops" "$build/tools/tune_landmarks"; do
  [[ -x $tool ]] || { echo "train_landmarks.sh: $tool is missing: run scripts/setup.sh (with libtorch-dev)" >&2; exit 1; }
done
mkdir -p "$work"

render() {  # render NAME SYNTH-COHORT-OPTIONS...
  local out="$work/$1"; shift
  [[ -f $out/truth_angles.csv ]] && { echo "== $out: rendered before, kept"; return; }
  rm -rf "$out"
  echo "== rendering $out"
  "$hs" -q synth-cohort --model "$hand" --out "$out" "$@"
}
# The clinic cohort (the record cohort's command and seed: every clinical pose family), and
# random poses with a wider spread and fewer views a subject (more hands, more poses).
render clinic --n 20 --seed 7 --size 960x720 --samples 3 --realism clinic --anatomy random --mix clinical --captures 1
render random --n 24 --seed 301 --size 960x720 --samples 2 --realism clinic --anatomy random --mix random \
  --pose-spread 10 --views 12

# The fingertips are labelled where each distal phalanx's axis leaves the skin (--tips skin), not
# at the rig's tip nodes: data/models/README.md, "Why the fingertips are at the end of the finger".
crops() {  # crops NAME SEED COPIES CAPTURE...
  local out="$work/crops_$1" seed=$2 copies=$3; shift 3
  rm -rf "$out"
  "$build/tools/landmark_crops" "$out" "$@" --seed "$seed" --copies "$copies" --tips skin | tail -n 1
}
c="$work/clinic"
# Subjects 17-20 of the clinic cohort are the validation set (same hand, subjects never trained on).
crops train "1" 4 "$c"/subject_0* "$c"/subject_1[0-6]
crops random "3" 4 "$work"/random/subject_*
crops validate "2" 1 "$c"/subject_1[7-9] "$c"/subject_20

"$build/tools/tune_landmarks" --train "$work/crops_train" "$work/crops_random" --validate "$work/crops_validate" \
  --part net --epochs 8 --batch 16 --learning-rate 1e-4 --seed 1 --threads 2 \
  --out "$work/hand_landmark_anatomical.tflite" --report "$work/report.json"
