#!/usr/bin/env bash
# The whole test suite from a fresh clone: set-up (idempotent); when clang is installed, a clang
# tree with AddressSanitizer + UBSan (build-fuzz/: a short run of each libFuzzer target and every
# unit test but the integration ones) and a ThreadSanitizer tree (build-tsan/: the tests of the
# parallel parts); then every unit and integration test in the release build. Every tree is built
# with HS_WERROR: a new warning in the project's own code fails the suite.
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
# As in setup.sh: ccache needs a home for its cache.
[[ -n ${HOME:-} || -n ${CCACHE_DIR:-} ]] || export CCACHE_DIR=/var/tmp/handsplatter-ccache
HS_WERROR=ON bash "$repo/scripts/setup.sh"
if command -v clang++ >/dev/null; then
  asan_dir="$repo/build-fuzz"
  cmake -S "$repo" -B "$asan_dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_COMPILER=clang++ -DHS_FUZZ_BUILD=ON -DHS_WERROR=ON >/dev/null
  cmake --build "$asan_dir" --target hs_fuzzers hs_sanitized_tests --parallel "$(nproc)"
  (cd "$asan_dir" && ctest --output-on-failure -L 'fuzz|sanitize' -j "$(nproc)")
  tsan_dir="$repo/build-tsan"
  cmake -S "$repo" -B "$tsan_dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_COMPILER=clang++ -DHS_TSAN_BUILD=ON -DHS_WERROR=ON >/dev/null
  cmake --build "$tsan_dir" --target hs_tsan_tests --parallel "$(nproc)"
  (cd "$tsan_dir" && ctest --output-on-failure -L tsan -j "$(nproc)")
fi
# Last, so its summary is the suite's closing line.
cd "$repo/build"
ctest --output-on-failure --timeout 600 -j "$(nproc)"
