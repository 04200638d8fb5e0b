#!/usr/bin/env bash
# v2 (skin tips, fixed fist labels) from the landmarks on: the fresh WebXR set (the rule), then
# WebXR 17-20, MakeHuman and MRTK3 (the shipped model's runs of eval.sh and fresh.sh are reused).
set -uo pipefail
A=/work/an45 R=/work/main
sha=$(sha256sum $A/skin_tips.tflite | cut -d' ' -f1)
sed -i "s/^[0-9a-f]*  hand_landmark_anatomical.tflite/$sha  hand_landmark_anatomical.tflite/" $A/wt/scripts/assets.sha256
cp $A/skin_tips.tflite $A/assets/hand_landmark_anatomical.tflite
ninja -C $A/bw handsplatter > $A/bw_v2.log 2>&1 || { echo "build failed"; exit 1; }
SKIN=$A/bw/handsplatter
run() {  # run COHORT MEDIAPIPE_OUT OUT [SUBJECTS]
  local cohort=$1 mp=$2 out=$3 subjects=${4:-}
  rm -rf $out; mkdir -p $out/measure
  for ws in $mp/measure/subject_??; do cp -a $ws $out/measure/; done
  local args=(); [[ -n $subjects ]] && args=(--subjects "$subjects")
  (cd $R && HS=$SKIN bench/measure_cohort.sh $cohort $out "${args[@]}" -- --landmarks anatomical > $out.log 2>&1)
  echo "== $out $(date +%T)"; tail -1 $out.log
}
run $A/fresh $A/f_mp $A/f_skin2
[[ ${1:-} == fresh ]] && exit 0
run /tmp/tl2/clinic $A/wx_mp $A/wx_skin2 "subject_17 subject_18 subject_19 subject_20"
run /work/an41/mh /work/an41/m_mp $A/mh_skin2
run /work/an43/mrtk /work/an43/m_mp $A/mrtk_skin2
echo "== done $(date +%T)"
