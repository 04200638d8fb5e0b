#!/usr/bin/env python3
"""per_kind_factor.py TABLE_FACTOR TRUTH SUBJECTS TABLE TRUTH SUBJECTS TABLE: bench/interval_factor.py
with one factor per kind of angle (finger MCP, PIP, DIP, thumb MCP, IP) instead of one for all,
each fitted to 95% on the first cohort, the second scored at them. Run with PYTHONPATH=bench.
"""
import statistics
import sys

import interval_factor as I
from coverage import spearman

tf=float(sys.argv[1]); est=I.load(*sys.argv[2:5],tf); held=I.load(*sys.argv[5:8],tf)
kinds=sorted({r['kind'] for r in est})
F={k:I.fit([r for r in est if r['kind']==k]) for k in kinds}
print('factors',{k:round(v,2) for k,v in F.items()})
for name,rows in [('estimation',est),('held out',held)]:
    cov=lambda g: sum(abs(r['error'])<=1.96*I.sd(r,F[r['kind']]) for r in g)/len(g)
    w=[2*1.96*I.sd(r,F[r['kind']]) for r in rows]
    print(name,'all %.1f%%'%(100*cov(rows)),'Spearman %.2f'%spearman(w,[abs(r['error']) for r in rows]),'median width %.0f'%statistics.median(w))
    print('  '+' '.join('%s %.0f%%'%(p,100*cov([r for r in rows if r['pose']==p])) for p in sorted({r['pose'] for r in rows})))
