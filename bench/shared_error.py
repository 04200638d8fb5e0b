#!/usr/bin/env python3
"""The landmark error every view shares, as the hand fit's intervals model it (issue 36).

    bench/shared_error.py COHORT WORKSPACES ANGLES.csv [--table]

COHORT is a `synth-cohort` folder, WORKSPACES its finished `measure` workspaces (SUBJECT/ or
SUBJECT/HAND/), ANGLES.csv the fit's angles of every joint with QC off (`bench_rescore ...
--max-interval 1000`), which give each finger's curl as the tool sees it. Each landmark is
triangulated through the TRUE cameras (bench/landmark_offsets.py), so what is left against the
true joint centre is the error all views share. Printed per kind of landmark and curl class:
the RMS of that error along, across and sideways of the landmark's frame (`landmark_frame` of
handfit/shared_error.h, here from the true joints), as a share of the hand's palm length (wrist
to middle MCP), the scale-free numbers handfit/shared_error.cc holds. --table prints the rows as
C++ initialisers.
"""
import csv
import glob
import json
import math
import os
import statistics
import sys

from landmark_offsets import FINGERS, landmark_rays, sub, dot, cross, unit, triangulate, true_cameras

# The kinds and curl classes of handfit/shared_error.h, in its order.
KINDS = ["wrist", "thumb CMC", "thumb MCP", "thumb IP", "thumb tip", "MCP", "PIP", "DIP", "tip"]
CURL_EDGES = [60, 150]  # degrees of summed flexion of the finger (MCP + PIP + DIP, thumb MCP + IP)
MIN_SAMPLES = 5


def kind_of(finger, j):
    if finger == "thumb":
        return ["thumb CMC", "thumb MCP", "thumb IP", "thumb tip"][j]
    return ["MCP", "PIP", "DIP", "tip"][j]


def curl_class(curl):
    return sum(curl >= e for e in CURL_EDGES)


def landmark_frame(joints, l):
    """landmark_frame of handfit/shared_error.cc: rows along, across, sideways."""
    lateral = unit(sub(joints[5], joints[17]))
    normal = unit(cross(sub(joints[5], joints[0]), sub(joints[17], joints[0])))
    side, other = (normal, lateral) if 1 <= l <= 4 else (lateral, normal)
    if l == 0:
        along = unit(sub(joints[9], joints[0]))
    else:
        i = (l - 1) % 4
        along = unit(sub(joints[l], joints[0 if i == 0 else l - 1]))
        if i < 3:
            nxt = unit(sub(joints[l + 1], joints[l]))
            along = unit([along[k] + nxt[k] for k in range(3)])

    def perpendicular(v):
        return [v[k] - dot(v, along) * along[k] for k in range(3)]
    sideways = perpendicular(side)
    if math.sqrt(dot(sideways, sideways)) < 0.3:
        sideways = perpendicular(other)
    sideways = unit(sideways)
    return [along, cross(sideways, along), sideways]


def rms(samples):
    return [math.sqrt(statistics.mean(x[k] ** 2 for x in samples)) for k in range(3)]


def print_correlations(cells, digits):
    """Between the four landmarks of a digit, per axis: the mean product of their errors, each
    standardised by its kind and curl class's RMS (uncentred, as the intervals need the second
    moment), pooled over the curl classes; the thumb apart from the fingers."""
    for thumb in (True, False):
        chosen = [d for d in digits if (d[0] == "thumb") == thumb]
        kinds = KINDS[1:5] if thumb else KINDS[5:]
        rows = []
        for axis in range(3):
            z = [[d[2][i][axis] / rms(cells[(kinds[i], d[1])])[axis] for i in range(4)] for d in chosen]
            rows.append([[statistics.mean(x[i] * x[j] for x in z) for j in range(4)] for i in range(4)])
        print("    // %s, %d digits" % ("thumb" if thumb else "fingers", len(chosen)))
        for axis, r in enumerate(rows):
            print("    {{%s}},  // %s" % (", ".join("{%s}" % ", ".join("%.2f" % v for v in row) for row in r),
                                       ["along", "across", "sideways"][axis]))


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    if len(args) != 3:
        sys.exit(__doc__)
    cohort, workspaces, angles_csv = args
    angles = {}
    for r in csv.DictReader(open(angles_csv)):
        if r["angle_deg"] and r["joint"] in ("MCP", "PIP", "DIP", "IP"):
            key = (r["subject"], r["finger"])
            angles.setdefault(key, []).append(float(r["angle_deg"]))
    cells = {}
    digits = []  # (finger, curl class, its four landmarks' errors) for the correlations
    for subject_dir in sorted(glob.glob(os.path.join(cohort, "subject_*"))):
        subject = os.path.basename(subject_dir)
        truth = os.path.join(subject_dir, "truth")
        found = (glob.glob(os.path.join(workspaces, subject, "landmarks", "landmarks.jsonl")) +
                 glob.glob(os.path.join(workspaces, subject, "*", "landmarks", "landmarks.jsonl")))
        if not found or not os.path.exists(os.path.join(truth, "joints3d.json")):
            continue
        poses, intrinsics = true_cameras(truth)
        rays = landmark_rays(found[0], poses, intrinsics)
        joints = [j["xyz"] for j in json.load(open(os.path.join(truth, "joints3d.json")))["mediapipe21"]]
        palm = math.sqrt(dot(sub(joints[9], joints[0]), sub(joints[9], joints[0])))
        # A finger's curl needs all of its angles; a wrist takes its hand's most curled finger.
        curls = {f: sum(angles[(subject, f)]) for f in FINGERS if len(angles.get((subject, f), [])) >= 2}
        if not curls:
            continue
        points = [(0, "wrist", max(curls.values()))]
        for finger, ids in FINGERS.items():
            if finger in curls:
                points += [(l, kind_of(finger, j), curls[finger]) for j, l in enumerate(ids)]
        errors = {}
        for l, kind, curl in points:
            if len(rays[l]) < 3:
                continue
            error = sub(triangulate(rays[l]), joints[l])
            errors[l] = [dot(axis, error) / palm for axis in landmark_frame(joints, l)]
            cells.setdefault((kind, curl_class(curl)), []).append(errors[l])
        for finger, ids in FINGERS.items():
            if finger in curls and all(l in errors for l in ids):
                digits.append((finger, curl_class(curls[finger]), [errors[l] for l in ids]))
    print("RMS of the shared landmark error along / across / sideways, share of the palm length (n)\n")
    print("| kind | curl < %d | %d-%d | >= %d |" % (CURL_EDGES[0], CURL_EDGES[0], CURL_EDGES[1], CURL_EDGES[1]))
    print("| --- | --- | --- | --- |")
    for kind in KINDS:
        row = []
        for c in range(len(CURL_EDGES) + 1):
            v = cells.get((kind, c))
            row.append("%s (%d)" % (" / ".join("%.3f" % x for x in rms(v)), len(v)) if v else "")
        print("| %s | %s |" % (kind, " | ".join(row)))
    if "--table" in sys.argv:
        for kind in KINDS:
            values = []
            for c in range(len(CURL_EDGES) + 1):
                # A class with fewer than MIN_SAMPLES landmarks takes the class below's value.
                v = cells.get((kind, c), [])
                if len(v) < MIN_SAMPLES and values:
                    values.append(values[-1])
                    continue
                values.append("{%s}" % ", ".join("%.3f" % x for x in rms(v)) if v else "{nan, nan, nan}")
            print("    {{%s}},  // %s" % (", ".join(values), kind))
        print_correlations(cells, digits)


if __name__ == "__main__":
    main()
