#!/usr/bin/env python3
"""put_table.py TABLE.txt: a one-off build's shared_error.cc, from the repository root.

Replaces the shares and the correlations of src/handsplatter/handfit/shared_error.cc by the C++
rows of `bench/shared_error.py ... --table` (TABLE.txt) and the factor by 1.0 (interval_factor.py
applies the factor when scoring). Build bench_rescore, re-score, then `git checkout` the file.
"""
import sys

path = "src/handsplatter/handfit/shared_error.cc"
rows = [l for l in open(sys.argv[1]).read().splitlines() if l.startswith("    {{{")]
share, corr = rows[:9], rows[9:]
assert len(share) == 9 and len(corr) == 6, sys.argv[1]
out, si, ci = [], 0, 0
for line in open(path).read().split("\n"):
    if line.startswith("    {{{") and si < 9:
        out.append(share[si]); si += 1
    elif line.startswith("        {{{") and ci < 6:
        out.append("    " + corr[ci]); ci += 1
    else:
        out.append(line)
text = "\n".join(out)
assert "kIndependenceScale = 0.79;" in text and si == 9 and ci == 6
open(path, "w").write(text.replace("kIndependenceScale = 0.79;", "kIndependenceScale = 1.0;"))
