#!/usr/bin/env bash
# MakeHuman's retakes of subjects 01-10 (the record's retake set), rendered with today's renderer,
# measured with MediaPipe, then from the landmarks on with the node-tip model (7a7c1296, /work/main/build
# before the ship) and v2 (12763e3d, /work/an45/bw).
set -uo pipefail
A=/work/an46 R=/work/main
HS0=$R/build/handsplatter
echo "== render $(date +%T)"
/usr/bin/time -f "%e s wall %U user %S sys" $HS0 -q synth-cohort --model makehuman --out $A/mhr --n 10 --seed 7 --size 960x720 \
  --samples 3 --realism clinic --anatomy random --mix clinical --captures 2 --first-capture 2 > $A/render.log 2>&1
echo "== mp $(date +%T)"
(cd $R && HS=$HS0 bench/measure_cohort.sh $A/mhr $A/r_mp > $A/r_mp.log 2>&1)
for m in shipped:$HS0 v2:/work/an45/bw/handsplatter; do
  n=${m%%:*} hs=${m#*:}; rm -rf $A/r_$n; mkdir -p $A/r_$n/measure
  for ws in $A/r_mp/measure/subject_*; do cp -a $ws $A/r_$n/measure/; done
  (cd $R && HS=$hs bench/measure_cohort.sh $A/mhr $A/r_$n -- --landmarks anatomical > $A/r_$n.log 2>&1); echo "== r_$n $(date +%T)"
done
echo "== done $(date +%T)"
