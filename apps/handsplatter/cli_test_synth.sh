# `handsplatter synth` and `synth-cohort` (sourced by cli_test.sh: uses check, $bin, $fail).
synth_dir=$(mktemp -d)
check "synth: tiny capture" 0 "$bin" -q synth --out "$synth_dir/cap" --views 2 --size 64x48 \
  --samples 1 --seed 3 --pose hook --hand right --skin-tone 6 --subject-scale 0.9
for f in images/view_000.png images/view_001.png truth/cameras.txt truth/images.txt \
         truth/points3D.txt truth/masks/view_001.png truth/joints3d.json truth/landmarks2d.json \
         truth/angles.csv truth/hand_mesh.ply truth/capture.json; do
  [[ -f $synth_dir/cap/$f ]] || { echo "FAIL: synth: $f missing"; fail=1; }
done
head -1 "$synth_dir/cap/truth/angles.csv" | grep -qx "subject,hand,finger,joint,angle_deg" \
  || { echo "FAIL: synth: angles.csv header"; fail=1; }
grep -q "^synthetic,right,index,PIP," "$synth_dir/cap/truth/angles.csv" \
  || { echo "FAIL: synth: angles.csv rows"; fail=1; }
check "synth: an existing capture is not overwritten" 1 "$bin" synth --out "$synth_dir/cap" --size 64x48
check "synth: unknown pose is a usage error" 2 "$bin" synth --out "$synth_dir/x" --pose dab
check "synth: bad size is a usage error" 2 "$bin" synth --out "$synth_dir/x" --size 640by480
check "synth: skin tone 7 is a usage error" 2 "$bin" synth --out "$synth_dir/x" --skin-tone 7
grep -q ": --skin-tone$" /tmp/hs_cli_err.$$ || { echo "FAIL: synth: the skin-tone error names its flag"; cat /tmp/hs_cli_err.$$; fail=1; }
check "synth: a 8x8 image is a usage error" 2 "$bin" synth --out "$synth_dir/x" --size 8x8
grep -q "image size must be between.*: --size$" /tmp/hs_cli_err.$$ || { echo "FAIL: synth: the size error names --size"; cat /tmp/hs_cli_err.$$; fail=1; }
check "synth-cohort: no subjects is a usage error" 2 "$bin" synth-cohort --out "$synth_dir/x" --n 0
grep -q ": --n$" /tmp/hs_cli_err.$$ || { echo "FAIL: synth-cohort: the size error names --n"; cat /tmp/hs_cli_err.$$; fail=1; }
check "synth: --hand must be left or right" 2 "$bin" synth --out "$synth_dir/x" --hand both
echo '{"index": {"PIP": 175}}' >"$synth_dir/impossible.json"
check "synth: an impossible pose file is an error" 1 "$bin" synth --out "$synth_dir/x" \
  --size 64x48 --pose "$synth_dir/impossible.json"
grep -q "impossible" /tmp/hs_cli_err.$$ || { echo "FAIL: synth: impossible pose message"; fail=1; }
[[ ! -e $synth_dir/x ]] || { echo "FAIL: synth: a failed run left a folder"; fail=1; }
# A clinic-style capture: JPEG photos whose EXIF an independent reader (ImageMagick) sees.
check "synth: clinic realism" 0 "$bin" -q synth --out "$synth_dir/clinic" --views 4 --size 64x48 \
  --samples 1 --seed 8 --realism clinic --anatomy random --pose tabletop --pose-spread 5
for f in images/view_000.jpg images/view_003.jpg truth/masks/view_003.png truth/view_poses.json; do
  [[ -f $synth_dir/clinic/$f ]] || { echo "FAIL: synth clinic: $f missing"; fail=1; }
done
if command -v identify >/dev/null; then
  make=$(identify -format '%[EXIF:Make]' "$synth_dir/clinic/images/view_000.jpg" 2>/dev/null)
  orient=$(identify -format '%[EXIF:Orientation]' "$synth_dir/clinic/images/view_000.jpg" 2>/dev/null)
  [[ -n $make && $orient =~ ^[1368]$ ]] \
    || { echo "FAIL: synth clinic: EXIF make '$make' orientation '$orient'"; fail=1; }
fi
grep -q '"realism": "clinic"' "$synth_dir/clinic/truth/capture.json" \
  || { echo "FAIL: synth clinic: capture.json realism"; fail=1; }
# A video sweep: the file ffprobe (an independent reader) sees as H.264 with the rotation tag
# and the frame count asked for, and the truth per frame.
check "synth: video sweep" 0 "$bin" -q synth --out "$synth_dir/video" --size 64x48 --samples 1 \
  --video sweep.mp4 --video-seconds 1 --video-fps 6 --video-rotation 90 --realism handheld
for f in sweep.mp4 truth/frames.json truth/masks/frame_00005.png truth/cameras.txt; do
  [[ -f $synth_dir/video/$f ]] || { echo "FAIL: synth video: $f missing"; fail=1; }
done
[[ ! -e $synth_dir/video/images && ! -e $synth_dir/video/.frames ]] \
  || { echo "FAIL: synth video: photos or frames left beside the video"; fail=1; }
grep -c "frame_0000[0-5].png" "$synth_dir/video/truth/images.txt" | grep -qx 6 \
  || { echo "FAIL: synth video: one true camera per frame"; fail=1; }
if command -v ffprobe >/dev/null; then
  probe=$(ffprobe -loglevel error -show_streams "$synth_dir/video/sweep.mp4")
  grep -q "codec_name=h264" <<<"$probe" && grep -q "nb_frames=6" <<<"$probe" && grep -q "rotation=90" <<<"$probe" \
    && grep -q "^width=48" <<<"$probe" \
    || { echo "FAIL: synth video: ffprobe sees $(tr '\n' ' ' <<<"$probe" | head -c 400)"; fail=1; }
fi
check "synth: a video name with a folder is a usage error" 2 "$bin" synth --out "$synth_dir/x" \
  --video sub/sweep.mp4
check "synth: a video rotation of 45 is a usage error" 2 "$bin" synth --out "$synth_dir/x" \
  --video sweep.mp4 --video-rotation 45
check "synth: unknown realism is a usage error" 2 "$bin" synth --out "$synth_dir/x" --realism cinema
check "synth: unknown anatomy is a usage error" 2 "$bin" synth --out "$synth_dir/x" --anatomy giant
echo '{"girth": {"index": [1, 1, 9, 1]}}' >"$synth_dir/fat.json"
check "synth: an impossible anatomy file is an error" 1 "$bin" synth --out "$synth_dir/x" \
  --size 64x48 --anatomy "$synth_dir/fat.json"
grep -q "girth.index\[2\]" /tmp/hs_cli_err.$$ || { echo "FAIL: synth: anatomy message"; fail=1; }
check "synth-cohort: unknown mix is a usage error" 2 "$bin" synth-cohort --out "$synth_dir/x" --mix odd
check "synth-cohort: two subjects" 0 "$bin" -q synth-cohort --n 2 --seed 5 --out "$synth_dir/cohort" \
  --views 2 --size 48x36 --samples 1
[[ -f $synth_dir/cohort/subject_02/truth/angles.csv ]] || { echo "FAIL: synth-cohort: subject_02"; fail=1; }
[[ $(wc -l <"$synth_dir/cohort/truth_angles.csv") == 31 ]] \
  || { echo "FAIL: synth-cohort: truth_angles.csv should hold 2 x 15 rows"; fail=1; }
check "synth-cohort: a retake of each subject" 0 "$bin" -q synth-cohort --n 1 --seed 5 --captures 2 \
  --out "$synth_dir/retakes" --views 2 --size 48x36 --samples 1
cmp -s <(cut -d, -f3- "$synth_dir/retakes/subject_01/truth/angles.csv") \
       <(cut -d, -f3- "$synth_dir/retakes/subject_01_retake2/truth/angles.csv") \
  || { echo "FAIL: synth-cohort: a retake has other true angles"; fail=1; }
grep -q "^subject_01_retake2,.*,index,PIP," "$synth_dir/retakes/truth_angles.csv" \
  || { echo "FAIL: synth-cohort: retake rows"; fail=1; }
# The retakes alone, later: the same photos as the cohort rendered with its first captures.
check "synth-cohort: only the retakes" 0 "$bin" -q synth-cohort --n 1 --seed 5 --captures 2 \
  --first-capture 2 --out "$synth_dir/only_retakes" --views 2 --size 48x36 --samples 1
[[ ! -e $synth_dir/only_retakes/subject_01 ]] && \
  cmp -s "$synth_dir/retakes/subject_01_retake2/images/view_001.png" "$synth_dir/only_retakes/subject_01_retake2/images/view_001.png" \
  || { echo "FAIL: synth-cohort --first-capture 2: not the same retake alone"; fail=1; }
check "synth-cohort: a first capture past the captures is a usage error" 2 "$bin" synth-cohort \
  --out "$synth_dir/x" --captures 2 --first-capture 3
grep -q ": --first-capture$" /tmp/hs_cli_err.$$ || { echo "FAIL: synth-cohort: the error names --first-capture"; cat /tmp/hs_cli_err.$$; fail=1; }
# Two hand models: the same subject, pose and camera, another mesh; an unknown model is refused.
check "synth: MakeHuman's hand" 0 "$bin" -q synth --model makehuman --pose fist --out "$synth_dir/mh" \
  --views 2 --size 48x36 --samples 1
grep -q '"model": "makehuman"' "$synth_dir/mh/truth/capture.json" \
  || { echo "FAIL: synth --model makehuman: capture.json"; fail=1; }
grep -q "^synthetic,left,index,PIP,100.0000$" "$synth_dir/mh/truth/angles.csv" \
  || { echo "FAIL: synth --model makehuman: a fist's truth"; cat "$synth_dir/mh/truth/angles.csv"; fail=1; }
check "synth: an unknown model is a usage error" 2 "$bin" synth --model mano --out "$synth_dir/x"
grep -q "model must be webxr or makehuman" /tmp/hs_cli_err.$$ || { echo "FAIL: synth: model message"; fail=1; }
check "synth-cohort: mixed models" 0 "$bin" -q synth-cohort --n 2 --seed 5 --model mixed --out "$synth_dir/mixed" \
  --views 2 --size 48x36 --samples 1
grep -q '"model": "webxr"' "$synth_dir/mixed/subject_01/truth/capture.json" && \
  grep -q '"model": "makehuman"' "$synth_dir/mixed/subject_02/truth/capture.json" \
  || { echo "FAIL: synth-cohort --model mixed: the models in turn"; fail=1; }
check "synth-cohort: an unknown model is a usage error" 2 "$bin" synth-cohort --model mano --out "$synth_dir/x"
rm -rf "$synth_dir"
