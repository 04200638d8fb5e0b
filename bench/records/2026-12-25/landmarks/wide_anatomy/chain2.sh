#!/usr/bin/env bash
# training noise: the shipped recipe and the wide one again with --seed 2 (batch order), each
# measured on the MakeHuman record cohort as chain.sh did
set -uo pipefail
A=/work/an42 T=/tmp/tl2 R=/work/main B=/work/main/build
run() {  # run NAME RANDOM-CROPS
  local name=$1 random=$2
  echo "== training $name $(date)"
  /usr/bin/time -f "%e s wall %U user %S sys %M kB" $B/tools/tune_landmarks --train $T/crops_train $random --validate $T/crops_validate \
    --part net --epochs 8 --batch 16 --learning-rate 1e-4 --seed 2 --threads 2 --out $A/$name.tflite --report $A/${name}_report.json > $A/train_$name.log 2>&1
  tail -1 $A/train_$name.log; sha256sum $A/$name.tflite
  $B/tools/landmark_errors $A/$name.tflite /work/an41/mh_crops --json $A/errors_$name.json > /dev/null
  local sha=$(sha256sum $A/$name.tflite | cut -d' ' -f1)
  sed -i "s/^[0-9a-f]*  hand_landmark_anatomical.tflite$/$sha  hand_landmark_anatomical.tflite/" $A/wt/scripts/assets.sha256
  rm -f $A/assets_wide/hand_landmark_anatomical.tflite && cp $A/$name.tflite $A/assets_wide/hand_landmark_anatomical.tflite
  ninja -C $A/bw handsplatter > $A/bw_$name.log 2>&1 || { echo "pinned build failed"; return 1; }
  echo "== MakeHuman angles $name $(date)"
  mkdir -p $A/m_$name/measure
  for ws in /work/an41/m_mp/measure/subject_??; do [[ -d $A/m_$name/measure/$(basename $ws) ]] || cp -a $ws $A/m_$name/measure/; done
  (cd $R && HS=$A/bw/handsplatter bench/measure_cohort.sh /work/an41/mh $A/m_$name -- --landmarks anatomical > $A/m_$name.log 2>&1)
}
run shipped_s2 $T/crops_random
run wide_s2 $A/crops_wide
echo "== done $(date)"
