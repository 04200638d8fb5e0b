#!/usr/bin/env bash
# Photos to angles, timed: renders the speed capture once (24 views at 1280 x 960, `synth
# --seed 1`, the rest pose), then runs `measure` on it three times in fresh workspaces and prints
# each run's wall and CPU time, every stage's wall time and the median of each, and the default
# method's agreement with the capture's truth.
#
#   bench/measure_speed.sh OUT [measure options...]
#
# OUT/capture is rendered when missing and reused after; OUT/run1..3 are replaced. Take the
# figure on an idle machine: nothing else running beside it.
set -euo pipefail
HS=${HS:-build/handsplatter}
[[ $# -ge 1 ]] || { echo "usage: bench/measure_speed.sh OUT [measure options...]" >&2; exit 2; }
out=$1
shift
mkdir -p "$out"
if [[ ! -f $out/capture/truth/angles.csv ]]; then
  rm -rf "$out/capture"
  "$HS" --quiet synth --seed 1 --out "$out/capture"
fi
for run in 1 2 3; do
  rm -rf "$out/run$run"
  /usr/bin/time -f '%e %U %S' -o "$out/run$run.time" \
    "$HS" --quiet measure "$out/capture/images" --out "$out/run$run" --subject synthetic "$@" \
    > "$out/run$run.log"
  "$HS" inspect --json --truth "$out/capture/truth" "$out/run$run/poses/sparse" > "$out/run$run.poses.json"
done
python3 - "$out" <<'PY'
import json, statistics, sys
out = sys.argv[1]
runs = [json.load(open(f"{out}/run{k}/result.json")) for k in (1, 2, 3)]
times = [open(f"{out}/run{k}.time").read().split() for k in (1, 2, 3)]
order = ["images", "poses", "landmarks", "masks", "splats", "cloud", "joints_and_angles"]
stages = [s for s in order if s in runs[0]["timings_s"]] + \
         [s for s in runs[0]["timings_s"] if s not in order]
print("| | run 1 | run 2 | run 3 | median |")
print("| --- | --- | --- | --- | --- |")
for stage in stages:
    values = [r["timings_s"].get(stage, 0.0) for r in runs]
    print(f"| {stage} | " + " | ".join(f"{v:.1f} s" for v in values) +
          f" | {statistics.median(values):.1f} s |")
wall = [float(t[0]) for t in times]
cpu = [float(t[1]) + float(t[2]) for t in times]
system = [float(t[2]) for t in times]
print("| whole run, wall | " + " | ".join(f"{v:.1f} s" for v in wall) + f" | {statistics.median(wall):.1f} s |")
print("| whole run, CPU (user + system) | " + " | ".join(f"{v:.1f} s" for v in cpu) +
      f" | {statistics.median(cpu):.1f} s |")
print("| of which system | " + " | ".join(f"{v:.1f} s" for v in system) +
      f" | {statistics.median(system):.1f} s |")
truth = {}
for line in open(f"{out}/capture/truth/angles.csv").read().splitlines()[1:]:
    f = line.split(",")
    truth[(f[2], f[3])] = float(f[4])
for k, r in enumerate(runs, 1):
    errors = [a["angle_deg"] - truth[(a["finger"], a["joint"])] for a in r["angles"]
              if a["angle_deg"] is not None and (a["finger"], a["joint"]) in truth]
    poses = r["stages"]["poses"]
    pose = json.load(open(f"{out}/run{k}.poses.json"))["pose_error"]
    print(f"run {k}: {poses['registered']}/{poses['total']} views registered (camera centres "
          f"median {pose['median_centre_error']:.2f} mm, max {pose['max_centre_error']:.2f} mm; rotations "
          f"median {pose['median_rotation_deg']:.3f} deg, max {pose['max_rotation_deg']:.3f} deg), "
          f"{len(errors)} joints, bias {statistics.mean(errors):+.1f} deg, "
          f"MAE {statistics.mean(abs(e) for e in errors):.1f} deg")
PY
