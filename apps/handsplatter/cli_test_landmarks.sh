# `handsplatter landmarks` (sourced by cli_test.sh: uses check, $bin, $fail).
# A Pixabay photo a packager may strip (data/testdata/mediapipe/SOURCES.md): skipped, not failed.
photo="$(dirname "$0")/../../data/testdata/mediapipe/thumb_up_640x521.jpg"
own_images="$(dirname "$0")/../../src/handsplatter/hands/testdata"
if [[ -f $photo ]]; then
check "landmarks: two photos" 0 "$bin" landmarks --model lite "$photo" "$own_images/no_hand_320x240.jpg"
[[ $(wc -l </tmp/hs_cli_out.$$) == 2 ]] || { echo "FAIL: landmarks: not one line per image"; fail=1; }
python3 - /tmp/hs_cli_out.$$ <<'PY' || { echo "FAIL: landmarks: output schema"; fail=1; }
import json, sys
first, second = [json.loads(l) for l in open(sys.argv[1])]
assert list(first) == ["image", "width", "height", "hands"], list(first)
assert (first["width"], first["height"]) == (640, 521)
hand, = first["hands"]
assert list(hand) == ["handedness", "landmarks", "world_landmarks"]
assert list(hand["handedness"]) == ["index", "score", "label"]
assert hand["handedness"]["label"] == "Right" and hand["handedness"]["index"] == 1
assert len(hand["landmarks"]) == 21 and all(len(p) == 3 for p in hand["landmarks"])
assert len(hand["world_landmarks"]) == 21
assert second["hands"] == [], second
PY
else
  echo "SKIP: landmarks: two photos ($photo absent)"
fi
check "landmarks: unreadable image fails at the end" 1 "$bin" landmarks --model lite \
  /nonexistent.jpg "$own_images/no_hand_320x240.jpg"
grep -q '"error"' /tmp/hs_cli_out.$$ && grep -q 'no_hand_320x240.jpg","width":320' /tmp/hs_cli_out.$$ \
  || { echo "FAIL: landmarks: error line or the later image missing"; cat /tmp/hs_cli_out.$$; fail=1; }
tail -n 1 /tmp/hs_cli_err.$$ | grep -q "^handsplatter: 1 of 2 images could not be read" \
  || { echo "FAIL: landmarks: final error line"; cat /tmp/hs_cli_err.$$; fail=1; }
# The anatomical model: the same hands (the palm detector is MediaPipe's; presence, handedness
# and world points were distilled towards MediaPipe's while its points were trained), its own
# points: the joint centres, moved off MediaPipe's but on the hand.
check "landmarks: anatomical, same hands as MediaPipe" 0 "$bin" landmarks --landmarks anatomical \
  "$own_images/two_hands_1165x427.jpg" "$own_images/no_hand_320x240.jpg"
cp /tmp/hs_cli_out.$$ /tmp/hs_cli_anatomical.$$
check "landmarks: MediaPipe's on the same images" 0 "$bin" landmarks "$own_images/two_hands_1165x427.jpg" \
  "$own_images/no_hand_320x240.jpg"
python3 - /tmp/hs_cli_out.$$ /tmp/hs_cli_anatomical.$$ <<'PY' || { echo "FAIL: landmarks: anatomical against MediaPipe"; fail=1; }
import json, math, sys
mp, an = ([json.loads(l) for l in open(p)] for p in sys.argv[1:])
assert [len(r["hands"]) for r in mp] == [2, 0] and [len(r["hands"]) for r in an] == [2, 0], (mp, an)
for a, b in zip(mp[0]["hands"], an[0]["hands"]):
    assert a["handedness"]["label"] == b["handedness"]["label"], (a["handedness"], b["handedness"])
    assert max(math.dist(p, q) for p, q in zip(a["world_landmarks"], b["world_landmarks"])) < 0.05  # metres
    palm = math.dist(a["landmarks"][0][:2], a["landmarks"][9][:2])
    moves = [math.dist(p[:2], q[:2]) / palm for p, q in zip(a["landmarks"], b["landmarks"])]
    assert 0.05 < moves[0] < 0.5, moves[0]                           # the wrist moves to the rig's wrist joint
    assert all(m < 0.5 for m in moves), moves                        # nothing leaves the hand
PY
rm -f /tmp/hs_cli_anatomical.$$
check "landmarks: anatomical needs the full model" 2 "$bin" landmarks --model lite --landmarks anatomical x.jpg
check "landmarks: --max-hands 0 is a usage error" 2 "$bin" landmarks --max-hands 0 x.jpg
check "landmarks: --model must be full or lite" 2 "$bin" landmarks --model huge x.jpg
check "landmarks: needs an image" 2 "$bin" landmarks
dump_dir=$(mktemp -d /tmp/hs_cli_landmarks.XXXXXX)
check "landmarks: --dump" 0 "$bin" landmarks --model lite --dump "$dump_dir" "$own_images/two_hands_1165x427.jpg"
for f in 000_two_hands_1165x427/palm_input.png 000_two_hands_1165x427/crop_0.png \
         000_two_hands_1165x427/crop_1.png 000_two_hands_1165x427/trace.json; do
  [[ -s $dump_dir/$f ]] || { echo "FAIL: landmarks: --dump did not write $f"; fail=1; }
done
python3 -c "import json,sys; t=json.load(open(sys.argv[1])); assert len(t['rects']) == 2 and len(t['palms'][0]['keypoints']) == 7, t" \
  "$dump_dir/000_two_hands_1165x427/trace.json" || { echo "FAIL: landmarks: trace.json"; fail=1; }
rm -rf "$dump_dir"
