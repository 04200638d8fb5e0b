#!/usr/bin/env bash
# The shipped recipe (scripts/train_landmarks.sh's tune_landmarks line) on the skin-tip crops.
set -euo pipefail
o=/work/an45
/work/main/build/tools/tune_landmarks --train $o/crops_train $o/crops_random --validate $o/crops_validate \
  --part net --epochs 8 --batch 16 --learning-rate 1e-4 --seed 1 --threads 2 \
  --out $o/skin_tips.tflite --report $o/skin_tips_report.json
