#!/usr/bin/env bash
# The default build runs on an older CPU than the one that built it (issue 35):
#   1. no instruction of the binary's own code uses a register its target lacks (objdump),
#   2. under qemu's user-mode emulation of a Nehalem (2008: SSE4.2, no AVX) it runs: --version,
#      and MediaPipe Hands on a photo (the interpreter's kernels, OpenCV, Eigen);
#   3. the emulation itself is proven to refuse AVX2 (a one-line AVX2 program dies of SIGILL
#      under it), so step 2 cannot pass vacuously.
# Usage: portable_test.sh BINARY MARCH CXX
set -uo pipefail
bin=$1 march=$2 cxx=$3
here="$(cd "$(dirname "$0")" && pwd)"
fail=0
asm=$(mktemp /tmp/hs_portable.XXXXXX)
trap 'rm -rf "$asm" "$asm".d' EXIT
objdump -d --no-show-raw-insn "$bin" >"$asm" || { echo "FAIL: objdump $bin"; exit 1; }
zmm=$(grep -c '%zmm' "$asm"); ymm=$(grep -c '%ymm' "$asm")
echo "instructions on zmm (AVX-512): $zmm, on ymm (AVX): $ymm, target $march"
[[ $zmm == 0 ]] || { echo "FAIL: AVX-512 instructions in a $march build"; fail=1; }
if [[ $march == x86-64 || $march == x86-64-v2 ]]; then
  [[ $ymm == 0 ]] || { echo "FAIL: AVX instructions in a $march build"; fail=1; }
fi
if ! command -v qemu-x86_64 >/dev/null; then
  echo "SKIP: qemu-x86_64 absent (Debian package qemu-user, installed by scripts/setup.sh)"
  exit $fail
fi
cpu=Nehalem
if [[ $march == x86-64-v3 ]]; then cpu=Haswell; fi
mkdir -p "$asm".d
printf '#include <immintrin.h>\nint main(int c, char**) { volatile __m256i a = _mm256_set1_epi32(c); a = _mm256_add_epi32(a, a); return 0; }\n' >"$asm".d/avx2.cc
"$cxx" -O1 -mavx2 -o "$asm".d/avx2 "$asm".d/avx2.cc || { echo "FAIL: cannot build the AVX2 probe"; exit 1; }
(qemu-x86_64 -cpu Nehalem "$asm".d/avx2) 2>/dev/null
probe=$?
[[ $probe == 132 ]] || { echo "FAIL: qemu -cpu Nehalem ran an AVX2 program (exit $probe): it proves nothing"; exit 1; }
echo "qemu -cpu Nehalem refuses AVX2: exit $probe (SIGILL)"
qemu-x86_64 -cpu $cpu "$bin" --version || { echo "FAIL: --version under qemu -cpu $cpu"; fail=1; }
photo="$here/../../data/testdata/mediapipe/thumb_up_640x521.jpg"
[[ -f $photo ]] || photo="$here/../../src/handsplatter/hands/testdata/two_hands_1165x427.jpg"
out=$(qemu-x86_64 -cpu $cpu "$bin" landmarks --model lite "$photo") ||
  { echo "FAIL: landmarks under qemu -cpu $cpu"; fail=1; }
python3 -c 'import json,sys; l=json.loads(sys.argv[1]); assert len(l["hands"]) >= 1 and len(l["hands"][0]["landmarks"]) == 21, l' "$out" ||
  { echo "FAIL: landmarks under qemu -cpu $cpu found no hand"; fail=1; }
[[ $fail == 0 ]] && echo "PASS: the $march build runs on a $cpu"
exit $fail
