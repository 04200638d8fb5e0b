#!/usr/bin/env python3
"""Do the 95% intervals hold the truth? Coverage, verdicts and reliability against a cohort's truth.

    bench/coverage.py TRUTH.csv SUBJECTS.json NAME=ANGLES.csv [NAME=ANGLES.csv ...]
                      [TRUTH.csv SUBJECTS.json NAME=ANGLES.csv ...] [--svg OUT.svg]

TRUTH.csv is a cohort's truth_angles.csv, SUBJECTS.json maps each subject to its pose
(bench/records/*/subjects.json, or a cohort folder's: then SUBJECT/truth/capture.json is read).
Each ANGLES.csv is an angles table with ci95_low, ci95_high and, since format 3, qc (ok, wide,
failed). Per pose group and for all joints (the thumb CMC is not measured): joints, share with a
value, share ok, the coverage of the 95% interval over every joint with one, the coverage on ok
joints alone, MAE; then Spearman's rank correlation of the interval's width with the absolute
error, and the reliability table: the share of true angles inside the central 50, 80, 90 and
95% intervals, each taken as angle +- z * (high - low) / 3.92 (the intervals are normal). --svg
draws the reliability diagram of every table. Another TRUTH.csv SUBJECTS.json pair scores the
tables after it against another cohort (both hand models in one diagram).
"""
import csv
import json
import math
import os
import statistics
import sys

LEVELS = [0.50, 0.80, 0.90, 0.95]
Z = {0.50: 0.6745, 0.80: 1.2816, 0.90: 1.6449, 0.95: 1.96}


def read_truth(path):
    """A truth_angles.csv: (subject, finger, joint) -> the true angle."""
    return {(r["subject"], r["finger"], r["joint"]): float(r["angle_deg"])
            for r in csv.DictReader(open(path)) if r["angle_deg"]}


def poses(path):
    if os.path.isdir(path):
        out = {}
        for subject in sorted(os.listdir(path)):
            capture = os.path.join(path, subject, "truth", "capture.json")
            if os.path.exists(capture):
                out[subject] = json.load(open(capture))["pose"]
        return out
    return {s: v["pose"] for s, v in json.load(open(path)).items()}


def ranks(values):
    order = sorted(range(len(values)), key=lambda i: values[i])
    r = [0.0] * len(values)
    i = 0
    while i < len(order):
        j = i
        while j + 1 < len(order) and values[order[j + 1]] == values[order[i]]:
            j += 1
        for k in range(i, j + 1):
            r[order[k]] = (i + j) / 2.0
        i = j + 1
    return r


def spearman(a, b):
    if len(a) < 3:
        return float("nan")
    ra, rb = ranks(a), ranks(b)
    ma, mb = statistics.mean(ra), statistics.mean(rb)
    num = sum((x - ma) * (y - mb) for x, y in zip(ra, rb))
    den = math.sqrt(sum((x - ma) ** 2 for x in ra) * sum((y - mb) ** 2 for y in rb))
    return num / den if den else float("nan")


def load(table, truth, pose_of):
    rows = []
    for r in csv.DictReader(open(table)):
        key = (r["subject"], r["finger"], r["joint"])
        if key not in truth or r["joint"] == "CMC":
            continue
        value = float(r["angle_deg"]) if r["angle_deg"] else None
        low = float(r["ci95_low"]) if r.get("ci95_low") else None
        high = float(r["ci95_high"]) if r.get("ci95_high") else None
        qc = r.get("qc", "")
        if qc not in ("ok", "wide", "failed"):  # a table from before format 3: "ok" or a reason
            qc = "ok" if qc == "ok" and value is not None else "failed"
        rows.append(dict(truth=truth[key], value=value, low=low, high=high, qc=qc,
                         pose=pose_of.get(r["subject"], "?")))
    return rows


def summary(rows):
    n = len(rows)
    valued = [r for r in rows if r["value"] is not None]
    with_interval = [r for r in valued if r["low"] is not None]
    ok = [r for r in with_interval if r["qc"] == "ok"]
    inside = lambda r: r["low"] <= r["truth"] <= r["high"]
    cell = "%d, %d%% valued, %d%% ok" % (n, round(100 * len(valued) / n), round(100 * len([r for r in valued if r["qc"] == "ok"]) / n))
    cov = "%d%%" % round(100 * sum(map(inside, with_interval)) / len(with_interval)) if with_interval else "-"
    cov_ok = "%d%% (%d)" % (round(100 * sum(map(inside, ok)) / len(ok)), len(ok)) if ok else "- (0)"
    mae = "%.1f" % statistics.mean(abs(r["value"] - r["truth"]) for r in valued) if valued else "-"
    return cell, cov, cov_ok, mae


def reliability(rows):
    usable = [r for r in rows if r["value"] is not None and r["low"] is not None]
    out = {}
    for level in LEVELS:
        hits = 0
        for r in usable:
            half = Z[level] * (r["high"] - r["low"]) / 3.92
            hits += abs(r["truth"] - r["value"]) <= half
        out[level] = hits / len(usable) if usable else float("nan")
    return out


def svg(curves, path):
    w, h, m = 360, 360, 50
    x = lambda v: m + (v - 0.4) / 0.6 * (w - 2 * m)
    y = lambda v: h - m - (v - 0.0) / 1.0 * (h - 2 * m)
    colours = ["#06c", "#c60", "#393", "#939", "#333"]
    parts = ['<svg xmlns="http://www.w3.org/2000/svg" width="%d" height="%d" font-family="sans-serif" font-size="11">' % (w, h),
             '<rect width="100%" height="100%" fill="white"/>',
             '<line x1="%.1f" y1="%.1f" x2="%.1f" y2="%.1f" stroke="#aaa" stroke-dasharray="4 3"/>' % (x(0.4), y(0.4), x(1.0), y(1.0))]
    for t in (0.4, 0.6, 0.8, 1.0):
        parts.append('<text x="%.1f" y="%.1f" text-anchor="middle">%d%%</text>' % (x(t), h - m + 16, round(100 * t)))
    for t in (0.0, 0.2, 0.4, 0.6, 0.8, 1.0):
        parts.append('<text x="%.1f" y="%.1f" text-anchor="end">%d%%</text>' % (m - 6, y(t) + 4, round(100 * t)))
        parts.append('<line x1="%.1f" y1="%.1f" x2="%.1f" y2="%.1f" stroke="#eee"/>' % (m, y(t), w - m, y(t)))
    parts.append('<text x="%.1f" y="%d" text-anchor="middle">nominal coverage</text>' % (w / 2, h - 10))
    parts.append('<text x="14" y="%.1f" text-anchor="middle" transform="rotate(-90 14 %.1f)">true angle inside</text>' % (h / 2, h / 2))
    for k, (name, rel) in enumerate(curves):
        c = colours[k % len(colours)]
        pts = " ".join("%.1f,%.1f" % (x(l), y(rel[l])) for l in LEVELS)
        parts.append('<polyline points="%s" fill="none" stroke="%s" stroke-width="2"/>' % (pts, c))
        for l in LEVELS:
            parts.append('<circle cx="%.1f" cy="%.1f" r="3" fill="%s"/>' % (x(l), y(rel[l]), c))
        parts.append('<text x="%.1f" y="%.1f" text-anchor="end" fill="%s">%s</text>' % (w - m, y(0.3) + 14 * k, c, name))
    parts.append("</svg>")
    open(path, "w").write("\n".join(parts) + "\n")


def main():
    args = sys.argv[1:]
    out_svg = None
    if "--svg" in args:
        i = args.index("--svg")
        out_svg = args[i + 1]
        del args[i:i + 2]
    if len(args) < 3 or "=" in args[0] or "=" in args[1]:
        sys.exit(__doc__)
    tables = []
    i = 0
    while i < len(args):
        if "=" not in args[i]:
            if i + 1 >= len(args) or "=" in args[i + 1]:
                sys.exit(__doc__)
            truth = read_truth(args[i])
            pose_of = poses(args[i + 1])
            i += 2
            continue
        name, path = args[i].split("=", 1)
        tables.append((name, load(path, truth, pose_of)))
        i += 1
    groups = sorted({r["pose"] for _, rows in tables for r in rows})
    print("Per cell: joints, share with a value, share ok | coverage of the 95% interval (every joint "
          "with one) | coverage on ok joints (their count) | MAE on every joint with a value\n")
    print("| group | " + " | ".join("%s: joints | coverage | ok coverage | MAE" % n for n, _ in tables) + " |")
    print("| --- |" + " --- | --- | --- | --- |" * len(tables))
    for g in ["all"] + groups:
        cells = []
        for _, rows in tables:
            sel = [r for r in rows if g == "all" or r["pose"] == g]
            cells.append(" | ".join(summary(sel)) if sel else " | | | ")
        print("| %s | %s |" % (g, " | ".join(cells)))
    print("\n| table | Spearman(width, abs error) | " + " | ".join("%d%%" % round(100 * l) for l in LEVELS) + " |")
    print("| --- | --- |" + " --- |" * len(LEVELS))
    curves = []
    for name, rows in tables:
        usable = [r for r in rows if r["value"] is not None and r["low"] is not None]
        rho = spearman([r["high"] - r["low"] for r in usable], [abs(r["value"] - r["truth"]) for r in usable])
        rel = reliability(rows)
        curves.append((name, rel))
        print("| %s | %.2f | %s |" % (name, rho, " | ".join("%d%%" % round(100 * rel[l]) for l in LEVELS)))
    if out_svg:
        svg(curves, out_svg)


if __name__ == "__main__":
    main()
