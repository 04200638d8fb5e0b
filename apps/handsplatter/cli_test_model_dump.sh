# `handsplatter model-dump` (sourced by cli_test.sh: uses check, $bin, $fail).
assets="$(dirname "$0")/../../assets"
photo="$(dirname "$0")/../../data/testdata/mediapipe/thumb_up_640x521.jpg"
check "model-dump: operator list" 0 "$bin" model-dump "$assets/hand_landmark_lite.tflite"
grep -q "^op 0 DEQUANTIZE v2 | in: .*:FLOAT16(const) | out: " /tmp/hs_cli_out.$$ ||
  { echo "FAIL: model-dump: first op line"; fail=1; }
grep -q "^input input_1\[1,224,224,3\]$" /tmp/hs_cli_out.$$ || { echo "FAIL: model-dump: input line"; fail=1; }
[[ $(grep -c "^output " /tmp/hs_cli_out.$$) == 4 ]] || { echo "FAIL: model-dump: outputs"; fail=1; }
# A Pixabay photo a packager may strip (data/testdata/mediapipe/SOURCES.md): skipped, not failed.
if [[ -f $photo ]]; then
check "model-dump: layer values on a photo" 0 "$bin" model-dump "$assets/palm_detection_lite.tflite" \
  --image "$photo"
grep -q "^value [0-9]* CONCATENATION Identity_1\[1,2016,1\] min " /tmp/hs_cli_out.$$ ||
  { echo "FAIL: model-dump: score layer line"; fail=1; }
if grep "^value " /tmp/hs_cli_out.$$ | grep -qi "nan"; then echo "FAIL: model-dump: NaN in a layer"; fail=1; fi
check "model-dump: not a model" 1 "$bin" model-dump "$photo"
grep -q "^handsplatter: not a TFLite model (no TFL3 file identifier): .*thumb_up_640x521.jpg at byte 4$" /tmp/hs_cli_err.$$ ||
  { echo "FAIL: model-dump: error line"; cat /tmp/hs_cli_err.$$; fail=1; }
else
  echo "SKIP: model-dump on a photo ($photo absent)"
fi
check "model-dump: missing model argument" 2 "$bin" model-dump
