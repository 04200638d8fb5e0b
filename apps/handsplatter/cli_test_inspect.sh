# `handsplatter inspect` (sourced by cli_test.sh: uses check, $bin, $fail).
inspect_dir=$(mktemp -d /tmp/hs_cli_inspect.XXXXXX)
mkdir -p "$inspect_dir/sparse"
cat >"$inspect_dir/sparse/cameras.txt" <<'TXT'
# CAMERA_ID, MODEL, WIDTH, HEIGHT, PARAMS[]
1 PINHOLE 640 480 500 501 320 240
2 SIMPLE_RADIAL 800 600 700 400 300 0.01
TXT
cat >"$inspect_dir/sparse/images.txt" <<'TXT'
1 1 0 0 0 0 0 4 1 a.jpg
10 20 7 30 40 -1
2 1 0 0 0 1 0 4 2 b.jpg
11 21 7 31 41 8
TXT
cat >"$inspect_dir/sparse/points3D.txt" <<'TXT'
7 0 0 0 255 0 0 0.5 1 0 2 0
8 1 1 1 0 255 0 1.5 2 1
TXT
check "inspect: COLMAP model" 0 "$bin" inspect "$inspect_dir/sparse"
grep -q "^cameras: 2" /tmp/hs_cli_out.$$ && grep -q "^images: 2" /tmp/hs_cli_out.$$ \
  && grep -q "^mean track length: 1.5" /tmp/hs_cli_out.$$ \
  && grep -q "^mean reprojection error (px): 1$" /tmp/hs_cli_out.$$ \
  && grep -q "1: PINHOLE 640x480 params 500 501 320 240" /tmp/hs_cli_out.$$ \
  || { echo "FAIL: inspect: COLMAP summary"; cat /tmp/hs_cli_out.$$; fail=1; }
check "inspect: COLMAP model --json" 0 "$bin" inspect --json "$inspect_dir/sparse"
python3 - /tmp/hs_cli_out.$$ <<'PY' || { echo "FAIL: inspect: COLMAP json"; fail=1; }
import json, sys
r = json.load(open(sys.argv[1]))
assert r["kind"] == "colmap_model" and r["images"] == 2 and r["points3d"] == 2, r
assert r["mean_track_length"] == 1.5 and r["mean_reprojection_error"] == 1.0, r
assert r["cameras"][1] == {"id": 2, "model": "SIMPLE_RADIAL", "width": 800, "height": 600,
                           "params": [700, 400, 300, 0.01]}, r["cameras"]
PY

cat >"$inspect_dir/splats.ply" <<'TXT'
ply
format ascii 1.0
comment Brush 1.0 order, SH degree 0
element vertex 2
property float x
property float y
property float z
property float scale_0
property float scale_1
property float scale_2
property float opacity
property float rot_0
property float rot_1
property float rot_2
property float rot_3
property float f_dc_0
property float f_dc_1
property float f_dc_2
end_header
-1 2 3 0 0 0 0 1 0 0 0 0.1 0.2 0.3
4 -5 6 0 0 0 0 1 0 0 0 0.1 0.2 0.3
TXT
check "inspect: splat PLY --json" 0 "$bin" inspect --json "$inspect_dir/splats.ply"
python3 - /tmp/hs_cli_out.$$ <<'PY' || { echo "FAIL: inspect: splat json"; fail=1; }
import json, sys
r = json.load(open(sys.argv[1]))
assert r["kind"] == "splat_ply" and r["splats"] == 2 and r["sh_degree"] == 0, r
assert r["property_order"] == "brush-1.0" and r["format"] == "ascii", r
assert r["bounding_box"] == {"min": [-1, -5, 3], "max": [4, 2, 6]}, r
PY
check "inspect: splat PLY" 0 "$bin" inspect "$inspect_dir/splats.ply"
grep -q "^property order: brush-1.0" /tmp/hs_cli_out.$$ \
  || { echo "FAIL: inspect: splat text"; cat /tmp/hs_cli_out.$$; fail=1; }

printf 'ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n' \
  >"$inspect_dir/mesh.ply"
check "inspect: mesh PLY --json" 0 "$bin" inspect --json "$inspect_dir/mesh.ply"
grep -q '"kind":"mesh_ply"' /tmp/hs_cli_out.$$ && grep -q '"triangles":1' /tmp/hs_cli_out.$$ \
  || { echo "FAIL: inspect: mesh json"; cat /tmp/hs_cli_out.$$; fail=1; }

printf 'ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n' \
  >"$inspect_dir/bad_mesh.ply"
check "inspect: mesh with a bad face fails" 1 "$bin" inspect "$inspect_dir/bad_mesh.ply"
grep -q "refers to vertex 7 of 3" /tmp/hs_cli_err.$$ || { echo "FAIL: inspect: bad face error"; cat /tmp/hs_cli_err.$$; fail=1; }
printf 'ply\nformat ascii 1.0\nelement vertex 2\nproperty double x\nproperty double y\nproperty double z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n0 0 0 1 2 3\n1 2 3 4 5 6\n' \
  >"$inspect_dir/points.ply"
check "inspect: point cloud" 0 "$bin" inspect "$inspect_dir/points.ply"
grep -q "^point cloud " /tmp/hs_cli_out.$$ && grep -q "^vertices: 2 (coloured)" /tmp/hs_cli_out.$$ \
  || { echo "FAIL: inspect: point cloud text"; cat /tmp/hs_cli_out.$$; fail=1; }

cat >"$inspect_dir/transforms.json" <<'TXT'
{"fl_x": 500, "fl_y": 500, "cx": 320, "cy": 240, "w": 640, "h": 480,
 "frames": [{"file_path": "a.png", "transform_matrix": [[1,0,0,0],[0,1,0,0],[0,0,1,5],[0,0,0,1]]},
            {"file_path": "b.png", "transform_matrix": [[1,0,0,1],[0,1,0,0],[0,0,1,5],[0,0,0,1]]}]}
TXT
check "inspect: transforms.json" 0 "$bin" inspect "$inspect_dir/transforms.json"
grep -q "^frames: 2" /tmp/hs_cli_out.$$ && grep -q "camera PINHOLE 640x480 params 500 500 320 240 (2 frames)" /tmp/hs_cli_out.$$ \
  || { echo "FAIL: inspect: transforms text"; cat /tmp/hs_cli_out.$$; fail=1; }

# Poses against a truth: the same three cameras in a world twice as large, one turned 90 degrees.
mkdir -p "$inspect_dir/found" "$inspect_dir/truth"
printf '1 PINHOLE 640 480 500 500 320 240\n' >"$inspect_dir/found/cameras.txt"
cp "$inspect_dir/found/cameras.txt" "$inspect_dir/truth/"
printf '1 1 0 0 0 0 0 4 1 a.png\n\n2 1 0 0 0 -1 0 4 1 b.png\n\n3 1 0 0 0 0 -1 4 1 c.png\n\n' \
  >"$inspect_dir/found/images.txt"
printf '1 1 0 0 0 0 0 8 1 a.jpg\n\n2 1 0 0 0 -2 0 8 1 b.jpg\n\n3 0.7071067811865476 0 0 0.7071067811865476 2 0 8 1 c.jpg\n\n4 1 0 0 0 5 5 8 1 d.jpg\n\n' \
  >"$inspect_dir/truth/images.txt"
: >"$inspect_dir/found/points3D.txt"; : >"$inspect_dir/truth/points3D.txt"
check "inspect: poses against a truth" 0 "$bin" inspect --json --truth "$inspect_dir/truth" "$inspect_dir/found"
python3 - /tmp/hs_cli_out.$$ <<'PY' || { echo "FAIL: inspect: pose error json"; cat /tmp/hs_cli_out.$$; fail=1; }
import json, sys
r = json.load(open(sys.argv[1]))["pose_error"]
assert abs(r["scale"] - 2) < 1e-9 and r["missing"] == ["d.jpg"], r
rot = {v["name"]: v["rotation_deg"] for v in r["views"]}
assert abs(rot["c.png"] - 90) < 1e-6 and rot["a.png"] < 1e-6 and rot["b.png"] < 1e-6, rot
assert r["max_centre_error"] < 1e-9, r
PY
check "inspect: --truth on a PLY fails" 1 "$bin" inspect --truth "$inspect_dir/truth" "$inspect_dir/points.ply"
grep -q "poses can be compared only between COLMAP models" /tmp/hs_cli_err.$$ \
  || { echo "FAIL: inspect: --truth on a PLY"; cat /tmp/hs_cli_err.$$; fail=1; }

mkdir -p "$inspect_dir/mapper/0" && cp "$inspect_dir/sparse/"*.txt "$inspect_dir/mapper/0/"
check "inspect: mapper output folder points at its model" 1 "$bin" inspect "$inspect_dir/mapper"
grep -q "the model is in its subfolder 0" /tmp/hs_cli_err.$$ || { echo "FAIL: inspect: subfolder hint"; cat /tmp/hs_cli_err.$$; fail=1; }
check "inspect: missing path fails" 1 "$bin" inspect "$inspect_dir/nonexistent"
[[ $(cat /tmp/hs_cli_err.$$) == "handsplatter: no such file or folder: $inspect_dir/nonexistent" ]] \
  || { echo "FAIL: inspect: missing-path error line"; cat /tmp/hs_cli_err.$$; fail=1; }
printf '7 0 0 0 255 0 0 oops\n' >"$inspect_dir/sparse/points3D.txt"
check "inspect: malformed model fails with file and line" 1 "$bin" inspect "$inspect_dir/sparse"
grep -q "^handsplatter: ERROR is not a number: 'oops': .*points3D.txt line 1$" /tmp/hs_cli_err.$$ \
  || { echo "FAIL: inspect: malformed-model error line"; cat /tmp/hs_cli_err.$$; fail=1; }
check "inspect: needs a path" 2 "$bin" inspect
rm -rf "$inspect_dir"
