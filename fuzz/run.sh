#!/usr/bin/env bash
# Runs every abcm fuzz target for a fixed time and fails on any finding.
#   fuzz/run.sh BUILD_DIR [SECONDS_PER_TARGET] [TARGET...]
# BUILD_DIR was configured with -DABCM_BUILD_FUZZERS=ON (clang). New corpus entries go to
# BUILD_DIR/fuzz/work/<reader>; a finding is saved as BUILD_DIR/fuzz/findings/<reader>-*.
# ABCM_FUZZ_JOBS targets run at once (default: the number of cores); each gets its full time.
set -euo pipefail
build=${1:?usage: fuzz/run.sh BUILD_DIR [SECONDS] [TARGET...]}
seconds=${2:-30}
shift $(( $# >= 2 ? 2 : 1 ))
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(json yaml template png pcd ply)
jobs=${ABCM_FUZZ_JOBS:-$(nproc 2>/dev/null || echo 1)}
dir=$build/fuzz
mkdir -p "$dir/findings"

# one target; its exit status is the fuzzer's
fuzz_one() {
  local t=$1
  mkdir -p "$dir/work/$t"
  # -rss_limit_mb: the readers' documented bound is far below; -timeout: 5 s per input.
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
    "$dir/fuzz_$t" -max_total_time="$seconds" -timeout=5 -rss_limit_mb=1536 \
    -max_len=65536 -print_final_stats=1 -artifact_prefix="$dir/findings/$t-" \
    "$dir/work/$t" "$dir/corpus/$t" 2>"$dir/$t.log"
}

failed=()
report() {  # report <target> <status>
  if [ "$2" -ne 0 ]; then
    tail -n 60 "$dir/$1.log"
    echo "abcm fuzz: fuzz_$1 FOUND A PROBLEM (input in $dir/findings/)"
    failed+=("$1")
  else
    echo "abcm fuzz: fuzz_$1 for ${seconds} s: $(grep -E "stat::number_of_executed_units|stat::peak_rss_mb" "$dir/$1.log" | tr '\n' ' ')"
  fi
}
for ((i = 0; i < ${#targets[@]}; i += jobs)); do
  pids=()
  batch=("${targets[@]:i:jobs}")
  for t in "${batch[@]}"; do
    fuzz_one "$t" &
    pids+=($!)
  done
  for k in "${!batch[@]}"; do
    status=0
    wait "${pids[$k]}" || status=$?
    report "${batch[$k]}" "$status"
  done
done
[ ${#failed[@]} -eq 0 ] || { echo "abcm fuzz: findings in ${failed[*]}"; exit 1; }
echo "abcm fuzz: no findings"
