#!/usr/bin/env bash
# Issue 15, item 4: `abcm sim` and `abcm track` with the same scenario, seed and options
# simulate the same world. The reported case: `dress`, seed 11, the true waist S of frame 40
# (0.429 in `abcm sim`, "0.454" in `abcm track`: that was frame 41, metrics.json frames[40]).
# Compares the true S of every opening and frame, as both commands write it, digit for digit,
# and that both consoles number the frames as the folders frame_NNNN and metrics.json do.
#   tests/cli/cli_same_world.sh ABCM_BINARY
set -euo pipefail
abcm=${1:?usage: cli_same_world.sh ABCM_BINARY}
work=$(mktemp -d "${TMPDIR:-/tmp}/abcm_cli_same_world_XXXXXX")
trap 'rm -rf "$work"' EXIT
frames=41  # frames 0..40
"$abcm" sim --garment pants --scenario dress --seed 11 --frames $frames --out "$work/sim" \
  >"$work/sim.log"
"$abcm" track --garment pants --scenario dress --seed 11 --frames $((frames - 1)) \
  --out "$work/metrics.json" >"$work/track.log"
# true S per opening and frame: ground_truth.json has frames 0..40, metrics.json 1..40
grep -o '"opening_size": [-0-9.e][-0-9.e]*' "$work/sim/ground_truth.json" | sed 's/.*: //' | tail -n +4 \
  >"$work/sim_s"
grep -o '"s_true": [-0-9.e][-0-9.e]*' "$work/metrics.json" | sed 's/.*: //' >"$work/track_s"
n=$(wc -l <"$work/track_s")
if [ "$n" -ne $(((frames - 1) * 3)) ] || ! cmp -s "$work/sim_s" "$work/track_s"; then
  echo "FAIL: the true S of abcm sim and abcm track differ ($n values):"
  diff "$work/sim_s" "$work/track_s" | head -20
  exit 1
fi
waist40=$(sed -n "$(((40 - 1) * 3 + 1))p" "$work/track_s")
echo "ok   true S of 3 openings x 40 frames identical; waist at frame 40: $waist40"
case "$waist40" in 0.429*) ;; *) echo "FAIL: waist S at frame 40 is $waist40, not 0.429"; exit 1 ;; esac
# the consoles: frame 40 is frame_0040 in abcm sim's and "frame  40" in abcm track's
grep -q "^frame   40 (41 of 41).*S(waist)=0.429.*frame_0040$" "$work/sim.log" ||
  { echo "FAIL: abcm sim's console does not number frame_0040 as frame 40:"; grep frame_0040 "$work/sim.log"; exit 1; }
grep -q "^frame  40/40" "$work/track.log" ||
  { echo "FAIL: abcm track's console has no frame 40:"; tail -5 "$work/track.log"; exit 1; }
echo "ok   both consoles number the frames from 0, as frame_NNNN and metrics.json"
