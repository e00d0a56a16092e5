#!/usr/bin/env bash
# Runs every abcm fuzz target for a fixed time and fails on the first finding.
#   fuzz/run.sh BUILD_DIR [SECONDS_PER_TARGET] [TARGET...]
# BUILD_DIR was configured with -DABCM_BUILD_FUZZERS=ON (clang). New corpus entries go to
# BUILD_DIR/fuzz/work/<reader>; a finding is saved as BUILD_DIR/fuzz/findings/<reader>-*.
set -euo pipefail
build=${1:?usage: fuzz/run.sh BUILD_DIR [SECONDS] [TARGET...]}
seconds=${2:-30}
shift $(( $# >= 2 ? 2 : 1 ))
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(json yaml template png pcd ply)
dir=$build/fuzz
mkdir -p "$dir/findings"
for t in "${targets[@]}"; do
  mkdir -p "$dir/work/$t"
  echo "abcm fuzz: fuzz_$t for ${seconds} s"
  # -rss_limit_mb: the readers' documented bound is far below; -timeout: 5 s per input.
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
    "$dir/fuzz_$t" -max_total_time="$seconds" -timeout=5 -rss_limit_mb=1536 \
    -max_len=65536 -print_final_stats=1 -artifact_prefix="$dir/findings/$t-" \
    "$dir/work/$t" "$dir/corpus/$t" 2>"$dir/$t.log" || {
      tail -n 60 "$dir/$t.log"
      echo "abcm fuzz: fuzz_$t FOUND A PROBLEM (input in $dir/findings/)"
      exit 1
    }
  grep -E "stat::number_of_executed_units|stat::peak_rss_mb" "$dir/$t.log" | tr '\n' ' '
  echo
done
echo "abcm fuzz: no findings"
