#!/usr/bin/env python3
"""The landmark error every view shares, as the hand fit's intervals model it (issue 36).

    bench/shared_error.py COHORT WORKSPACES ANGLES.csv [--table]

COHORT is a `synth-cohort` folder, WORKSPACES its finished `measure` workspaces (SUBJECT/ or
SUBJECT/HAND/), ANGLES.csv the fit's angles of every joint with QC off (`bench_rescore ...
--max-interval 1000`), which give each finger's curl as the tool sees it. Each landmark is
triangulated through the TRUE cameras (bench/landmark_offsets.py), so what is left against the
true joint centre is the error all views share. Printed per kind of landmark and curl class:
the RMS of one component of that error (the 3-D error's RMS length over sqrt 3), as a share of
the hand's palm length (wrist to middle MCP), the scale-free number handfit/shared_error.cc
holds. --table prints the rows as C++ initialisers.
"""
import csv
import glob
import json
import math
import os
import statistics
import sys

from landmark_offsets import FINGERS, landmark_rays, sub, dot, triangulate, true_cameras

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
        for l, kind, curl in points:
            if len(rays[l]) < 3:
                continue
            error = sub(triangulate(rays[l]), joints[l])
            cells.setdefault((kind, curl_class(curl)), []).append(dot(error, error) / 3 / palm ** 2)
    print("RMS of one component of the shared landmark error, share of the palm length (n)\n")
    print("| kind | curl < %d | %d-%d | >= %d |" % (CURL_EDGES[0], CURL_EDGES[0], CURL_EDGES[1], CURL_EDGES[1]))
    print("| --- | --- | --- | --- |")
    for kind in KINDS:
        row = []
        for c in range(len(CURL_EDGES) + 1):
            v = cells.get((kind, c))
            row.append("%.3f (%d)" % (math.sqrt(statistics.mean(v)), len(v)) if v else "")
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
                values.append("%.3f" % math.sqrt(statistics.mean(v)) if v else "nan")
            print("    {%s},  // %s" % (", ".join(values), kind))


if __name__ == "__main__":
    main()
