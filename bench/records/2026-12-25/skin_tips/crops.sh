#!/usr/bin/env bash
# The shipped recipe's crops (scripts/train_landmarks.sh) with --tips skin, from the kept renders.
set -euo pipefail
b=/work/main/build; w=/tmp/tl2; c=$w/clinic; o=/work/an45
crops() { local out="$o/crops_$1" seed=$2 copies=$3; shift 3; rm -rf "$out"; "$b/tools/landmark_crops" "$out" "$@" --seed "$seed" --copies "$copies" --tips skin | tail -n 1; }
crops train 1 4 "$c"/subject_0* "$c"/subject_1[0-6]
crops random 3 4 "$w"/random/subject_*
crops validate 2 1 "$c"/subject_1[7-9] "$c"/subject_20
