#!/usr/bin/env bash
# run_twin.sh: the MakeHuman-trained twin (afa1738a) on copies of all 39 WebXR workspaces
set -uo pipefail
cd /work/an40; mkdir -p twin_wx
for n in $(cd /work/an38/wx_all_ws; ls -d subject_*); do
  out=twin_wx; [[ -f $out/$n.done ]] && continue
  rm -rf $out/$n; cp -a $(readlink -f /work/an38/wx_all_ws/$n) $out/$n
  ph=$(readlink -f /work/an38/wx_all_cohort/$n)
  hand=$(python3 -c "import json,sys;print(json.load(open(sys.argv[1]))['hand'])" $ph/truth/capture.json)
  /usr/bin/time -f "%e %U %S" -o $out/$n.time env HANDSPLATTER_ASSETS=/work/an40/assets_twin ./hs_twin --quiet measure $ph/images --out $out/$n --subject $n --hand $hand --landmarks anatomical > $out/$n.log 2>&1 || echo "$n: $(tail -1 $out/$n.log)"
  touch $out/$n.done
done
echo all done
