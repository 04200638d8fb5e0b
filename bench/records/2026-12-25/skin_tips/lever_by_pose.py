#!/usr/bin/env python3
"""lever_by_pose.py NODE_CROPS SKIN_CROPS COHORT: per pose and digit kind, the skin tip's distance
from the DIP (thumb IP) against the node tip's, in the crops (both folders cropped from the same
captures with the same seed, so their lines pair up). How the fist-label fault was found: every
pose reads about 1.8 for the fingers but a fist, whose tips the first-hit rule put short."""
import collections
import json
import math
import sys

node, skin, cohort = sys.argv[1:4]
a = [json.loads(line) for line in open(node + "/labels.jsonl")]
b = [json.loads(line) for line in open(skin + "/labels.jsonl")]
pose, ratios = {}, collections.defaultdict(list)
for x, y in zip(a, b):
    c = x["capture"]
    if c not in pose:
        pose[c] = json.load(open(f"{cohort}/{c}/truth/capture.json"))["pose"]
    for tip in (4, 8, 12, 16, 20):
        dip, at_node, at_skin = x["xy"][tip - 1], x["xy"][tip], y["xy"][tip]
        if dip and at_node and at_skin and math.dist(dip, at_node) > 5:
            ratios[(pose[c], "thumb" if tip == 4 else "finger")].append(math.dist(dip, at_skin) / math.dist(dip, at_node))
for key in sorted(ratios):
    v = sorted(ratios[key])
    print("%-14s %-6s %4d  median %.2f  10%% %.2f  90%% %.2f" % (*key, len(v), v[len(v) // 2], v[len(v) // 10], v[9 * len(v) // 10]))
