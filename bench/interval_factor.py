#!/usr/bin/env python3
"""The one factor of handfit/shared_error.cc, fitted on one hand's cohort, reported on another.

    bench/interval_factor.py TABLE_FACTOR TRUTH SUBJECTS TABLE [TRUTH SUBJECTS TABLE]

Each TABLE is bench_rescore's angles table of a cohort (TRUTH its truth_angles.csv, SUBJECTS
its subjects.json or cohort folder, as bench/coverage.py reads them), made with the factor TABLE_FACTOR in shared_error.cc. The shared SD scales
linearly with the factor, so one table gives the intervals at any factor: the first cohort's
95% coverage fixes it (bisection), the second, if given, is scored at it (the held-out hand):
coverage overall and per pose group, Spearman(width, |error|), the ok share, the median width
and the nominal 50/80/90/95% against observed. Joints that failed have no interval and do not
count (as in bench/coverage.py).
"""
import csv
import math
import statistics
import sys

from coverage import LEVELS, Z, poses, read_truth, spearman


def load(truth_csv, subjects_json, table_csv, table_factor):
    truth = read_truth(truth_csv)
    pose = poses(subjects_json)
    rows = []
    for r in csv.DictReader(open(table_csv)):
        key = (r["subject"], r["finger"], r["joint"])
        if r["qc"] == "failed" or not r["angle_deg"] or key not in truth:
            continue
        rows.append({"error": float(r["angle_deg"]) - truth[key], "views": float(r["sd_views_deg"]),
                     "shared": float(r["sd_shared_deg"]) / table_factor, "pose": pose[r["subject"]],
                     "kind": ("thumb " if r["finger"] == "thumb" else "") + r["joint"]})
    return rows


def sd(row, factor):
    return math.hypot(row["views"], factor * row["shared"])


def coverage(rows, factor, z=1.96):
    return sum(abs(r["error"]) <= z * sd(r, factor) for r in rows) / len(rows)


def fit(rows):
    low, high = 0.0, 10.0
    for _ in range(60):
        mid = (low + high) / 2
        low, high = (mid, high) if coverage(rows, mid) < 0.95 else (low, mid)
    return high


def report(rows, factor):
    widths = [2 * 1.96 * sd(r, factor) for r in rows]
    print("all joints with a value: %d, coverage %.1f%%, Spearman(width, |error|) %.2f, ok %.0f%%, median width %.1f deg"
          % (len(rows), 100 * coverage(rows, factor), spearman(widths, [abs(r["error"]) for r in rows]),
             100 * sum(w <= 15 for w in widths) / len(widths), statistics.median(widths)))
    print("nominal %s -> observed %s" % (" / ".join("%.0f%%" % (100 * l) for l in LEVELS),
                                         " / ".join("%.0f%%" % (100 * coverage(rows, factor, Z[l])) for l in LEVELS)))
    print("| pose | joints | coverage | median width |\n| --- | --- | --- | --- |")
    for pose in sorted({r["pose"] for r in rows}):
        group = [r for r in rows if r["pose"] == pose]
        print("| %s | %d | %.0f%% | %.0f |" % (pose, len(group), 100 * coverage(group, factor),
                                              statistics.median(2 * 1.96 * sd(r, factor) for r in group)))


def main():
    args = sys.argv[1:]
    if len(args) not in (4, 7):
        sys.exit(__doc__)
    table_factor = float(args[0])
    fitted = load(*args[1:4], table_factor)
    factor = fit(fitted)
    print("factor fitted on %s: %.3f\n" % (args[3], factor))
    report(fitted, factor)
    if len(args) == 7:
        print("\nheld out, %s:\n" % args[6])
        report(load(*args[4:7], table_factor), factor)


if __name__ == "__main__":
    main()
