#!/usr/bin/env bash
# Measure a set render.sh made with the default method (MEASURE OPTIONS after the folder), and
# gather its truth_angles.csv, subjects.json and angles.csv for bench/coverage.py: measure.sh OUT [OPTIONS].
set -euo pipefail
HS=${HS:-build/handsplatter}
dir=$1; shift
mkdir -p $dir/measure
for s in $(cd $dir && ls -d subject_?? ); do
  hand=$(python3 -c "import json;print(json.load(open('$dir/$s/truth/capture.json'))['hand'])")
  [[ -f $dir/measure/$s/angles.csv ]] || $HS --quiet measure $dir/$s/images --out $dir/measure/$s --subject $s --hand $hand "$@" > $dir/measure/$s.log 2>&1 || echo "$s: $(tail -1 $dir/measure/$s.log)"
done
python3 - $dir <<'PY'
import csv,glob,json,os,sys
d=sys.argv[1]
rows=[];truth=[];subjects={}
for s in sorted(os.path.basename(p) for p in glob.glob(d+'/subject_??')):
    cap=json.load(open(f'{d}/{s}/truth/capture.json')); subjects[s]={'pose':cap['pose'],'hand':cap['hand']}
    for r in csv.DictReader(open(f'{d}/{s}/truth/angles.csv')):
        truth.append({'subject':s,'hand':cap['hand'],'finger':r['finger'],'joint':r['joint'],'angle_deg':r['angle_deg']})
    p=f'{d}/measure/{s}/angles.csv'
    if os.path.exists(p): rows+=list(csv.DictReader(open(p)))
json.dump(subjects,open(d+'/subjects.json','w'),indent=1)
with open(d+'/truth_angles.csv','w',newline='') as f:
    w=csv.DictWriter(f,fieldnames=['subject','hand','finger','joint','angle_deg']); w.writeheader(); w.writerows(truth)
with open(d+'/angles.csv','w',newline='') as f:
    w=csv.DictWriter(f,fieldnames=list(rows[0].keys())); w.writeheader(); w.writerows(rows)
PY
