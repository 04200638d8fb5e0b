#!/usr/bin/env python3
"""Scores a synthetic capture against the official MediaPipe solution's landmarks.

    node oracle.js --complexity 1 CAPTURE/images/view_*.png > oracle.jsonl
    scripts/synth_realism.py CAPTURE oracle.jsonl

Prints the share of views with a hand found and, over the views where it was, the median 2-D
distance (pixels, scaled to a 1280-pixel-wide image) between MediaPipe's landmarks and the
capture's truth (truth/landmarks2d.json), in three groups: PIP/DIP/thumb IP/tips (whose
definitions agree), and wrist and MCPs (whose definitions differ: MediaPipe's wrist sits ~3 cm
and its MCPs ~1 cm distal of the rig's joints). Only landmarks the truth marks as not occluded
count. Then, per landmark, the median offset along its bone (MediaPipe minus truth, in the
image, + distal) and across it, and the group median once each landmark's median offset along
the bone is taken out: how much of the error is a steady difference of joint definitions rather
than scatter. Uses only the standard library.
"""
import json
import math
import os
import statistics
import sys

NAMES = ["wrist", "thumb_cmc", "thumb_mcp", "thumb_ip", "thumb_tip"] + [
    f"{finger}_{joint}" for finger in ("index", "middle", "ring", "small")
    for joint in ("mcp", "pip", "dip", "tip")]

GROUPS = {
    "pip_dip_ip_tip": [3, 4, 6, 7, 8, 10, 11, 12, 14, 15, 16, 18, 19, 20],
    "wrist": [0],
    "mcp": [2, 5, 9, 13, 17],
}


def main():
    capture, oracle_path = sys.argv[1], sys.argv[2]
    truth = json.load(open(os.path.join(capture, "truth", "landmarks2d.json")))
    width, height = truth["width"], truth["height"]
    scale = 1280.0 / width
    views = {v["image"]: v for v in truth["views"]}
    found = 0
    total = 0
    errors = {g: [] for g in GROUPS}
    offsets = {i: [] for i in GROUPS["pip_dip_ip_tip"]}  # (along, across) per landmark
    per_view = []
    for line in open(oracle_path):
        result = json.loads(line)
        name = os.path.basename(result["image"])
        if name not in views:
            continue
        total += 1
        if not result["hands"]:
            per_view.append((name, views[name]["arc_deg"], None))
            continue
        found += 1
        marks = result["hands"][0]["landmarks"]
        view_err = []
        for group, indices in GROUPS.items():
            for i in indices:
                t = views[name]["landmarks"][i]
                if t["occluded"] or t["xy"] is None:
                    continue
                # Oracle x, y are normalised to the image; truth is corner-origin pixels, the
                # same convention MediaPipe's normalised coordinates use.
                dx = marks[i][0] * width - t["xy"][0]
                dy = marks[i][1] * height - t["xy"][1]
                e = scale * (dx * dx + dy * dy) ** 0.5
                errors[group].append(e)
                if group == "pip_dip_ip_tip":
                    view_err.append(e)
                    parent = views[name]["landmarks"][i - 1]["xy"]
                    if parent is not None:
                        bx, by = t["xy"][0] - parent[0], t["xy"][1] - parent[1]
                        length = math.hypot(bx, by) or 1.0
                        offsets[i].append((scale * (dx * bx + dy * by) / length,
                                           scale * (dy * bx - dx * by) / length))
        per_view.append((name, views[name]["arc_deg"],
                         statistics.median(view_err) if view_err else float("nan")))
    for name, arc, err in per_view:
        print(f"{name} arc {arc:6.1f}  " + ("no hand" if err is None else f"median {err:6.1f} px"))
    print(f"hand found in {found}/{total} views ({100.0 * found / max(total, 1):.0f}%)")
    for group, values in errors.items():
        if values:
            print(f"{group}: median {statistics.median(values):.1f} px (n={len(values)}, at 1280 px width)")
    steady_removed = []
    for i, pairs in offsets.items():
        if not pairs:
            continue
        along = statistics.median(a for a, _ in pairs)
        across = statistics.median(c for _, c in pairs)
        left = [math.hypot(a - along, c) for a, c in pairs]
        steady_removed += left
        print(f"  {NAMES[i]:11s} n={len(pairs):2d}  along the bone {along:+6.1f} px  across {across:+6.1f} px"
              f"  error with the along offset taken out {statistics.median(left):5.1f} px")
    if steady_removed:
        print(f"pip_dip_ip_tip with each landmark's median offset along its bone taken out: "
              f"median {statistics.median(steady_removed):.1f} px (n={len(steady_removed)})")


if __name__ == "__main__":
    main()
