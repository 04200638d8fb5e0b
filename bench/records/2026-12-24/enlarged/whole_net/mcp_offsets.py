#!/usr/bin/env python3
"""mcp_offsets.py COHORT WORKSPACES SUBJECTS.json POSE: where a landmark model puts the fingers' points.

For the subjects of COHORT in pose group POSE (SUBJECTS.json, ../gather.py's), each finger
landmark of WORKSPACES/SUBJECT/landmarks/landmarks.jsonl triangulated through the TRUE cameras
(bench/landmark_offsets.py) against the rig's joint centre: the mean offset in mm along, across
and sideways of its landmark frame (bench/shared_error.py's), per kind (MCP, PIP, DIP, tip).
Run from the repository root with PYTHONPATH=bench.
"""
import glob
import json
import os
import statistics
import sys

from landmark_offsets import FINGERS, landmark_rays, sub, dot, triangulate, true_cameras
from shared_error import landmark_frame

cohort, workspaces, subjects_json, pose = sys.argv[1:5]
subjects = json.load(open(subjects_json))
offsets = {}
for subject_dir in sorted(glob.glob(os.path.join(cohort, "subject_*"))):
    subject = os.path.basename(subject_dir)
    found = glob.glob(os.path.join(workspaces, subject, "landmarks", "landmarks.jsonl"))
    if subjects.get(subject, {}).get("pose") != pose or not found:
        continue
    poses, intrinsics = true_cameras(os.path.join(subject_dir, "truth"))
    rays = landmark_rays(found[0], poses, intrinsics)
    joints = [j["xyz"] for j in json.load(open(os.path.join(subject_dir, "truth", "joints3d.json")))["mediapipe21"]]
    for finger, ids in FINGERS.items():
        if finger == "thumb":
            continue
        for k, l in enumerate(ids):
            if len(rays[l]) >= 3:
                error = sub(triangulate(rays[l]), joints[l])
                offsets.setdefault(["MCP", "PIP", "DIP", "tip"][k], []).append(
                    [dot(axis, error) for axis in landmark_frame(joints, l)])
for kind, v in offsets.items():
    print("%s %s (%d): %s mm along / across / sideways" %
          (pose, kind, len(v), " / ".join("%+.1f" % statistics.mean(x[i] for x in v) for i in range(3))))
