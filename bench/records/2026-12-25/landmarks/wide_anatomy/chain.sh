#!/usr/bin/env bash
# the wide-proportions experiment: crops, training, held-out crops, a build pinned to the model,
# the MakeHuman record cohort (rendered 2026-12-25, /work/an41/mh) measured from its landmarks on
set -uo pipefail
A=/work/an42 T=/tmp/tl2 R=/work/main B=/work/main/build
until [[ -f $A/random_wide/truth_angles.csv ]]; do sleep 10; done
echo "== crops $(date)"
rm -rf $A/crops_wide; $B/tools/landmark_crops $A/crops_wide $A/random_wide/subject_* --seed 3 --copies 4 | tail -1
wc -l $A/crops_wide/labels.jsonl; sha256sum $A/crops_wide/labels.jsonl
echo "== training $(date)"
/usr/bin/time -f "%e s wall %U user %S sys %M kB" $B/tools/tune_landmarks --train $T/crops_train $A/crops_wide --validate $T/crops_validate \
  --part net --epochs 8 --batch 16 --learning-rate 1e-4 --seed 1 --threads 2 --out $A/wide.tflite --report $A/wide_report.json > $A/train.log 2>&1
tail -4 $A/train.log
sha256sum $A/wide.tflite
echo "== MakeHuman crops $(date)"
$B/tools/landmark_errors $A/wide.tflite /work/an41/mh_crops --json $A/errors_wide.json | tail -3
echo "== pinned build $(date)"
until grep -q BUILD_DONE $A/bw.log; do sleep 10; done
sha=$(sha256sum $A/wide.tflite | cut -d' ' -f1)
sed -i "s/^[0-9a-f]*  hand_landmark_anatomical.tflite$/$sha  hand_landmark_anatomical.tflite/" $A/wt/scripts/assets.sha256
rm -f $A/assets_wide/hand_landmark_anatomical.tflite && cp $A/wide.tflite $A/assets_wide/hand_landmark_anatomical.tflite
ninja -C $A/bw handsplatter > $A/bw2.log 2>&1 || { echo "pinned build failed"; exit 1; }
echo "== MakeHuman angles $(date)"
mkdir -p $A/m_wide/measure
for ws in /work/an41/m_mp/measure/subject_??; do [[ -d $A/m_wide/measure/$(basename $ws) ]] || cp -a $ws $A/m_wide/measure/; done
cd $R && HS=$A/bw/handsplatter bench/measure_cohort.sh /work/an41/mh $A/m_wide -- --landmarks anatomical > $A/m_wide.log 2>&1
echo "== real photos $(date)"
cd $R && python3 bench/landmark_shift.py --hs $A/bw/handsplatter --json $A/shift_real_photos.json data/testdata/mediapipe/hand_640x427.jpg data/testdata/mediapipe/thumb_up_640x521.jpg data/testdata/mediapipe/thumbs_up_1920x1280.png src/handsplatter/hands/testdata/hand_mirrored_640x427.jpg src/handsplatter/hands/testdata/hand_rot180_640x427.jpg src/handsplatter/hands/testdata/two_hands_1165x427.jpg src/handsplatter/hands/testdata/no_hand_320x240.jpg > $A/shift.log 2>&1
echo "== done $(date)"
