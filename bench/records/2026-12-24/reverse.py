#!/usr/bin/env python3
"""The reverse direction of BENCHMARKS "Intervals that cover": the shared-error table estimated
on MakeHuman (`bench/shared_error.py` on the MakeHuman cohort; its rows replaced kShare in
handfit/shared_error.cc for one bench_rescore run of both cohorts at a310327, the factor left at
0.47), the factor fitted on MakeHuman, coverage reported on WebXR. sd_shared scales linearly
with the factor, so the tables' sd_shared_deg / 0.47 is the table's own SD.

    python3 bench/records/2026-12-24/reverse.py     (from the repository root)
"""
import csv, json, math, os, statistics as st, sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..'))
from coverage import spearman  # bench/coverage.py
R='bench/records/2026-12-23/'
def load(model, d):
    truth={(r['subject'],r['finger'],r['joint']):float(r['angle_deg']) for r in csv.DictReader(open(R+model+'/truth_angles.csv'))}
    pose={s:v['pose'] for s,v in json.load(open(R+model+'/subjects.json')).items()}
    out=[]
    for r in csv.DictReader(open(d)):
        k=(r['subject'],r['finger'],r['joint'])
        if not r['angle_deg'] or not r['sd_views_deg'] or k not in truth: continue
        out.append(dict(e=float(r['angle_deg'])-truth[k], v=float(r['sd_views_deg']), s=float(r['sd_shared_deg'])/0.47, pose=pose[r['subject']]))
    return out
def cov(D,k,z=1.96): return sum(abs(x['e'])<=z*math.hypot(x['v'],k*x['s']) for x in D)/len(D)
def solve(D):
    lo,hi=0,3
    for _ in range(50):
        mid=(lo+hi)/2
        if cov(D,mid)<0.95: lo=mid
        else: hi=mid
    return hi
B=load('makehuman','bench/records/2026-12-24/reverse/makehuman_table_on_makehuman.csv')
A=load('webxr','bench/records/2026-12-24/reverse/makehuman_table_on_webxr.csv')
k=solve(B); print('factor fitted on MakeHuman: %.3f (MakeHuman coverage %.3f)'%(k,cov(B,k)))
w=[3.92*math.hypot(x['v'],k*x['s']) for x in A]
print('WebXR held out: all %.1f%%, Spearman %.2f, ok %.0f%%, reliability %s'%(100*cov(A,k),spearman(w,[abs(x['e']) for x in A]),100*sum(v<=15 for v in w)/len(w),' '.join('%.0f%%'%(100*cov(A,k,z)) for z in (0.6745,1.2816,1.6449,1.96))))
for p in sorted(set(x['pose'] for x in A)):
    d=[x for x in A if x['pose']==p]; print('| %s | %d | %.0f%% | %.0f |'%(p,len(d),100*cov(d,k),st.median(3.92*math.hypot(x['v'],k*x['s']) for x in d)))
