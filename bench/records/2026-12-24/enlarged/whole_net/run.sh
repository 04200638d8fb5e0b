#!/usr/bin/env bash
# run.sh: the whole network (443830dc) on copies of the 39-subject workspaces: WebXR subjects it was
# not trained on (r17-r20, fresh, estimation) first, then all 39 MakeHuman subjects.
# HS, ASSETS: the binary pinned to the model and its assets; TAG: the output folders' prefix
# (../../landmarks/clean_checkout/intervals/: HS=/work/an39/hs_repro ASSETS=/work/an39/assets_repro TAG=net2).
HS=${HS:-./hs} ASSETS=${ASSETS:-/work/an40/assets} TAG=${TAG:-net}
set -uo pipefail
cd /work/an40
one() { # SRC_WS_LINKS COHORT_LINKS OUT NAME
  local ws=$1 co=$2 out=$3 n=$4
  [[ -f $out/$n/angles.csv && -f $out/$n.done ]] && return
  rm -rf $out/$n; cp -a $(readlink -f $ws/$n) $out/$n
  local ph=$(readlink -f $co/$n)
  hand=$(python3 -c "import json,sys;print(json.load(open(sys.argv[1]))['hand'])" $ph/truth/capture.json)
  /usr/bin/time -f "%e %U %S" -o $out/$n.time env HANDSPLATTER_ASSETS=$ASSETS $HS --quiet measure $ph/images --out $out/$n --subject $n --hand $hand --landmarks anatomical > $out/$n.log 2>&1 || echo "$n: $(tail -1 $out/$n.log)"
  touch $out/$n.done
}
mkdir -p ${TAG}_wx ${TAG}_mh
for n in subject_r17 subject_r18 subject_r19 subject_r20 $(cd /work/an38/wx_all_ws; ls -d subject_f* subject_e*); do
  one /work/an38/wx_all_ws /work/an38/wx_all_cohort ${TAG}_wx $n; done
echo wx done
for n in $(cd /work/an38/mh_all_ws; ls -d subject_*); do
  one /work/an38/mh_all_ws /work/an38/mh_all_cohort ${TAG}_mh $n; done
echo all done
