#!/usr/bin/env python3
"""Which joints two angle tables of the same hands report, and why the verdicts differ.

    bench/verdicts.py BEFORE.csv AFTER.csv [--workspaces DIR --cohort COHORT]

BEFORE and AFTER are angle tables of the same subjects (`measure`'s angles.csv columns, e.g.
bench_rescore's per-method CSVs from two builds). Prints the joints each reports, the verdicts
that changed (reported -> left out and back) in how many hands, each new reason with its count,
and how many reported joints have a zero-wide interval. With --workspaces (the `measure`
workspaces, DIR/SUBJECT/result.json) and --cohort (the synth-cohort folder with the truth):
per subject, the views in which the palm detector found the hand, the capture's spread and the
MAE of AFTER's angles, sorted by detected views (how the detected-view floor was chosen).
"""
import collections
import csv
import json
import os
import sys


def load(path):
    return {(r["subject"], r["finger"], r["joint"]): r for r in csv.DictReader(open(path))}


def zero_wide(table):
    return sum(1 for r in table.values() if r["angle_deg"] and r["ci95_low"] and r["ci95_high"]
               and abs(float(r["ci95_high"]) - float(r["ci95_low"])) < 1e-9)


def main():
    args = sys.argv[1:]
    if len(args) not in (2, 6):
        sys.exit(__doc__)
    before, after = load(args[0]), load(args[1])
    opts = dict(zip(args[2::2], args[3::2]))
    changes, reasons, hands = collections.Counter(), collections.Counter(), set()
    for key, b in before.items():
        a = after.get(key)
        if a is None:
            continue
        verdict = ("reported" if b["angle_deg"] else "left out", "reported" if a["angle_deg"] else "left out")
        changes[verdict] += 1
        if verdict[0] != verdict[1]:
            hands.add(key[0])
            reasons["now reported" if a["angle_deg"] else a["qc"]] += 1
    print(f"joints: {len(before)}; reported before {sum(1 for r in before.values() if r['angle_deg'])}, "
          f"after {sum(1 for r in after.values() if r['angle_deg'])}")
    for (b, a), n in sorted(changes.items()):
        print(f"  {b} -> {a}: {n}")
    print(f"hands with a changed verdict: {len(hands)} ({' '.join(sorted(hands))})")
    print(f"reported joints with a zero-wide interval: before {zero_wide(before)}, after {zero_wide(after)}")
    for reason, n in reasons.most_common():
        print(f"  {n:3d}  {reason}")
    if "--workspaces" in opts and "--cohort" in opts:
        ws, cohort = opts["--workspaces"], opts["--cohort"]
        truth = {(r["subject"], r["finger"], r["joint"]): float(r["angle_deg"])
                 for r in csv.DictReader(open(os.path.join(cohort, "truth_angles.csv")))}
        rows = []
        for s in sorted({k[0] for k in after}):
            result = os.path.join(ws, s, "result.json")
            if not os.path.exists(result):
                continue
            c = json.load(open(result))["capture"]
            pose = json.load(open(os.path.join(cohort, s, "truth", "capture.json")))["pose"]
            errors = [abs(float(r["angle_deg"]) - truth[k]) for k, r in after.items()
                      if k[0] == s and r["angle_deg"] and k in truth]
            mae = f"MAE {sum(errors) / len(errors):5.1f} ({len(errors)} joints)" if errors else "no joint"
            rows.append((c["detected"], f"{s} {pose:14s} detected {c['detected']:2d} of {c['views']}, "
                                        f"{c['positions']} positions over {c['arc_deg']:.0f} deg, {mae}"))
        for _, line in sorted(rows):
            print("  " + line)


if __name__ == "__main__":
    main()
