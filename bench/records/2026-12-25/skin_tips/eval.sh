#!/usr/bin/env bash
# The shipped network and the skin-tip network from the landmarks on, on MediaPipe's workspaces:
# WebXR validation subjects 17-20 (the rule), then MakeHuman's record cohort and MRTK3's (held out).
set -uo pipefail
A=/work/an45 R=/work/main
MAIN=$R/build/handsplatter SKIN=$A/bw/handsplatter
run() {  # run COHORT MEDIAPIPE_OUT OUT HS [SUBJECTS]
  local cohort=$1 mp=$2 out=$3 hs=$4 subjects=${5:-}
  mkdir -p $out/measure
  for ws in $mp/measure/subject_??; do [[ -d $out/measure/$(basename $ws) ]] || cp -a $ws $out/measure/; done
  if [[ -n $subjects ]]; then
    (cd $R && HS=$hs bench/measure_cohort.sh $cohort $out --subjects "$subjects" -- --landmarks anatomical > $out.log 2>&1)
  else
    (cd $R && HS=$hs bench/measure_cohort.sh $cohort $out -- --landmarks anatomical > $out.log 2>&1)
  fi
  echo "== $out $(date +%T)"; tail -1 $out.log
}
V="subject_17 subject_18 subject_19 subject_20"
run /tmp/tl2/clinic $A/wx_mp $A/wx_shipped $MAIN "$V"
run /tmp/tl2/clinic $A/wx_mp $A/wx_skin $SKIN "$V"
[[ ${1:-} == validation ]] && exit 0
run /work/an41/mh /work/an41/m_mp $A/mh_shipped $MAIN
run /work/an41/mh /work/an41/m_mp $A/mh_skin $SKIN
run /work/an43/mrtk /work/an43/m_mp $A/mrtk_shipped $MAIN
run /work/an43/mrtk /work/an43/m_mp $A/mrtk_skin $SKIN
echo "== done $(date +%T)"
