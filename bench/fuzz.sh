#!/usr/bin/env bash
# Every libFuzzer target for MINUTES each, one after another (one core), in the clang
# ASan + UBSan tree (build-fuzz/, configured here if missing).
#
#   bench/fuzz.sh MINUTES [OUT] [--jobs N] [--update-corpus]
#
# Each target starts from its committed seeds plus what earlier runs found (kept in
# OUT/corpus/<target>, default OUT = build-fuzz/fuzz-campaign). A crash, leak or timeout is
# kept as OUT/<target>/crash-* (libFuzzer's artifact) and makes the script exit 1 after the
# other targets ran. OUT/summary.tsv gets one line per target: executions, exec/s, coverage
# (cov: edges, ft: features), corpus size, findings. --update-corpus merges into each committed
# seed folder (libFuzzer -merge=1) only the finds that add coverage, so the repo's corpus stays
# small; review the diff before committing it.
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

usage() { echo "usage: bench/fuzz.sh MINUTES [OUT] [--jobs N] [--update-corpus]" >&2; exit 2; }
minutes="" out="" jobs=1 update=0
while (($#)); do
  case $1 in
    --jobs) [[ $# -ge 2 ]] || usage; jobs=$2; shift 2 ;;
    --update-corpus) update=1; shift ;;
    -h|--help) usage ;;
    *) if [[ -z $minutes ]]; then minutes=$1; elif [[ -z $out ]]; then out=$1; else usage; fi; shift ;;
  esac
done
[[ $minutes =~ ^[0-9]+([.][0-9]+)?$ ]] || { echo "bench/fuzz.sh: MINUTES must be a number, got '$minutes'" >&2; exit 2; }
[[ $jobs =~ ^[1-9][0-9]*$ ]] || { echo "bench/fuzz.sh: --jobs must be a positive integer, got '$jobs'" >&2; exit 2; }
command -v clang++ >/dev/null || { echo "bench/fuzz.sh: needs clang++ (Debian package clang)" >&2; exit 1; }

tree="$repo/build-fuzz"
out="${out:-$tree/fuzz-campaign}"
if [[ ! -f $tree/CMakeCache.txt ]]; then
  cmake -S "$repo" -B "$tree" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_COMPILER=clang++ -DHS_FUZZ_BUILD=ON >/dev/null
fi
cmake --build "$tree" --target hs_fuzzers --parallel "$(nproc)"
mkdir -p "$out"
seconds=$(awk -v m="$minutes" 'BEGIN { printf "%d", m * 60 }')

# The targets and their committed seed folders, as ctest runs them (hs_fuzzer in HsHelpers).
mapfile -t lines < <(cd "$tree" && ctest -L fuzz --show-only=json-v1 | python3 -c '
import json, sys
for t in json.load(sys.stdin)["tests"]:
    cmd = t["command"]
    seeds = cmd[-1] if len(cmd) > 1 and not cmd[-1].startswith("-") else ""
    print(cmd[0] + "\t" + seeds)')
((${#lines[@]})) || { echo "bench/fuzz.sh: no fuzz targets in $tree" >&2; exit 1; }

printf 'target\tseconds\texecutions\texec_per_s\tcov\tft\tcorpus\tfindings\n' >"$out/summary.tsv"
failed=0
for line in "${lines[@]}"; do
  binary=${line%%$'\t'*} seeds=${line#*$'\t'}
  name=$(basename "$binary")
  corpus="$out/corpus/$name" artifacts="$out/$name"
  mkdir -p "$corpus" "$artifacts"
  log="$out/$name.log"
  echo "== $name: $minutes min, $jobs job(s)"
  status=0
  args=(-max_total_time="$seconds" -rss_limit_mb=2048 -timeout=30 -print_final_stats=1
        -artifact_prefix="$artifacts/" "$corpus")
  [[ -n $seeds ]] && args+=("$seeds")
  if ((jobs > 1)); then args=(-fork="$jobs" "${args[@]}"); fi
  "$binary" "${args[@]}" >"$log" 2>&1 || status=$?
  findings=$(find "$artifacts" -maxdepth 1 -type f \( -name 'crash-*' -o -name 'leak-*' -o -name 'timeout-*' -o -name 'oom-*' \) | wc -l)
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | tail -1 | grep -o '[0-9]*$' || true)
  rate=$(grep -o 'stat::average_exec_per_sec: *[0-9]*' "$log" | tail -1 | grep -o '[0-9]*$' || true)
  last=$(grep -E '^#[0-9]+' "$log" | tail -1 || true)
  cov=$(grep -o 'cov: [0-9]*' <<<"$last" | grep -o '[0-9]*' || true)
  ft=$(grep -o 'ft: [0-9]*' <<<"$last" | grep -o '[0-9]*' || true)
  size=$(find "$corpus" -type f | wc -l)
  printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$name" "$seconds" "${execs:-?}" "${rate:-?}" \
    "${cov:-?}" "${ft:-?}" "$size" "$findings" >>"$out/summary.tsv"
  if ((status != 0 || findings > 0)); then
    echo "   FOUND something (exit $status, $findings artifact(s)): see $log and $artifacts" >&2
    failed=1
  fi
  if ((update)) && [[ -n $seeds ]]; then
    # -merge=1 into the seed folder keeps every seed and adds only finds with new coverage.
    before=$(find "$seeds" -type f | wc -l)
    "$binary" -merge=1 -rss_limit_mb=2048 "$seeds" "$corpus" >>"$log" 2>&1
    echo "   corpus: $before -> $(find "$seeds" -type f | wc -l) files, $(du -sh "$seeds" | cut -f1) in $seeds"
  fi
done
column -t -s $'\t' "$out/summary.tsv"
exit $failed
