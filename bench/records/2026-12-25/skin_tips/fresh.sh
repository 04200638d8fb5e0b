#!/usr/bin/env bash
# The second stage: the fresh WebXR set (seed 4001) with MediaPipe, then both networks from the landmarks on.
set -uo pipefail
A=/work/an45 R=/work/main
(cd $R && HS=$R/build/handsplatter bench/measure_cohort.sh $A/fresh $A/f_mp > $A/f_mp.log 2>&1); echo "== f_mp $(date +%T)"
for m in shipped:$R/build/handsplatter skin:$A/bw/handsplatter; do
  n=${m%%:*} hs=${m#*:}; mkdir -p $A/f_$n/measure
  for ws in $A/f_mp/measure/subject_??; do [[ -d $A/f_$n/measure/$(basename $ws) ]] || cp -a $ws $A/f_$n/measure/; done
  (cd $R && HS=$hs bench/measure_cohort.sh $A/fresh $A/f_$n -- --landmarks anatomical > $A/f_$n.log 2>&1); echo "== f_$n $(date +%T)"
done
