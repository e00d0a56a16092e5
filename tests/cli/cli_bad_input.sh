#!/usr/bin/env bash
# CLI tests of issue 15: every `abcm` subcommand under missing, unreadable and malformed
# inputs and out-of-range options. Each case checks the exit code (2: the command line is
# wrong, 1: the data are), that the message names the problem, and that no output file (or
# temporary) is left behind.
#   tests/cli/cli_bad_input.sh ABCM_BINARY SUBCOMMAND
set -uo pipefail
abcm=${1:?usage: cli_bad_input.sh ABCM_BINARY SUBCOMMAND}
cmd=${2:?usage: cli_bad_input.sh ABCM_BINARY SUBCOMMAND}
work=$(mktemp -d "${TMPDIR:-/tmp}/abcm_cli_${cmd}_XXXXXX")
trap 'rm -rf "$work"' EXIT
failures=0

# expect CODE PATTERN [--no-output FILE] -- ARGS...: runs `abcm ARGS`, checks the exit code,
# that stderr matches PATTERN (grep -E), and that FILE (if given) and FILE.tmp do not exist.
expect() {
  local code=$1 pattern=$2 absent=""
  shift 2
  if [ "$1" = "--no-output" ]; then
    absent=$2
    shift 2
  fi
  [ "$1" = "--" ] && shift
  "$abcm" "$@" >"$work/stdout" 2>"$work/stderr"
  local got=$?
  local ok=1
  [ "$got" -eq "$code" ] || ok=0
  [ -z "$pattern" ] || grep -Eq -- "$pattern" "$work/stderr" || ok=0
  if [ -n "$absent" ] && { [ -e "$absent" ] || [ -e "$absent.tmp" ]; }; then ok=0; fi
  if [ "$ok" -eq 1 ]; then
    echo "ok   abcm $* -> $got"
  else
    echo "FAIL abcm $*: exit $got (expected $code), stderr:"
    sed 's/^/       /' "$work/stderr"
    echo "       expected /$pattern/${absent:+, no $absent}"
    failures=$((failures + 1))
  fi
}

# Inputs: a missing file, a directory, garbage, a truncated file, a hostile PNG header.
missing=$work/missing.pcd
mkdir -p "$work/dir.pcd" "$work/dir.json"
printf 'this is not a point cloud\n' >"$work/garbage.pcd"
printf 'ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n' >"$work/truncated.ply"
# 16384 x 16383 RGBA: the header alone (with its CRC) is refused by ReadLimits::max_pixels.
printf '\211PNG\r\n\032\n\000\000\000\rIHDR\000\000@\000\000\000?\377\010\006\000\000\000\127\054\033\212' \
  >"$work/huge.png"
printf '{"category": "pants", "center": [0, 0, 0], "center": [1, 1, 1]}' >"$work/dup.json"
printf '{"category": "robe"}' >"$work/robe.json"
printf 'VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nHEIGHT 2\nDATA ascii\n0 0 0\n' \
  >"$work/short.pcd"
printf 'VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nHEIGHT 1\nDATA ascii\n0 0 1\n' \
  >"$work/ok.pcd"
mkdir -p "$work/clouds"
cp "$work/garbage.pcd" "$work/clouds/frame_0000.pcd"
out=$work/out

case "$cmd" in
  main)
    expect 2 "usage: abcm" --
    expect 2 "unknown command 'nosuch'" -- nosuch
    ;;
  convert)
    expect 2 "usage: abcm convert" -- convert
    expect 2 "unknown option '--bogus'" -- convert a.pcd b.pcd --bogus
    expect 2 "--encoding: unknown value 'zip'" --no-output "$out.pcd" -- \
      convert "$work/short.pcd" "$out.pcd" --encoding zip
    expect 2 "--depth-unit must be positive" -- convert a.png b.pcd --depth-unit -1
    expect 2 "--depth-unit: 'abc' is not a number" -- convert a.png b.pcd --depth-unit abc
    expect 2 "positive focal lengths" -- convert a.png b.pcd --intrinsics 0,1,2,3
    expect 2 "needs --intrinsics" -- convert "$work/huge.png" "$out.pcd"
    expect 2 "unknown input type" -- convert "$work/x.txt" "$out.pcd"
    expect 2 "unknown output type" --no-output "$out.txt" -- convert "$work/short.pcd" "$out.txt"
    expect 1 "cannot open" --no-output "$out.ply" -- convert "$missing" "$out.ply"
    expect 1 "dir.pcd: is a directory" --no-output "$out.ply" -- \
      convert "$work/dir.pcd" "$out.ply"
    expect 1 "garbage.pcd: PCD header line 1: unknown PCD header keyword" \
      --no-output "$out.ply" -- convert "$work/garbage.pcd" "$out.ply"
    expect 1 "short.pcd: PCD ascii data" --no-output "$out.ply" -- \
      convert "$work/short.pcd" "$out.ply"
    expect 1 "truncated.ply: PLY header has no end_header" --no-output "$out.pcd" -- \
      convert "$work/truncated.ply" "$out.pcd"
    expect 1 "huge.png: .*ReadLimits::max_pixels" --no-output "$out.pcd" -- \
      convert "$work/huge.png" "$out.pcd" --intrinsics 500,500,320,240
    expect 1 "out.ply: cannot open the file for writing" -- \
      convert "$work/ok.pcd" "$work/no/such/dir/out.ply"
    expect 0 "" --no-output "$out.pcd.tmp" -- convert "$work/ok.pcd" "$out.pcd" --encoding ascii
    [ -s "$out.pcd" ] || { echo "FAIL convert wrote no $out.pcd"; failures=$((failures + 1)); }
    ;;
  init)
    expect 2 "--color is required" -- init
    expect 2 "--size: unknown value 'huge'" -- init --color "$missing" --size huge
    expect 2 "--depth needs --intrinsics" -- init --color a.png --depth b.png
    expect 2 "--intrinsics: '1,x' is not a comma-separated list" -- init --intrinsics 1,x
    expect 1 "cannot open" --no-output "$out.json" -- init --color "$missing" --out "$out.json"
    expect 1 "garbage.pcd: not a PNG file" --no-output "$out.json" -- \
      init --color "$work/garbage.pcd" --out "$out.json"
    expect 1 "huge.png: .*ReadLimits::max_pixels" --no-output "$out.json" -- \
      init --color "$work/huge.png" --out "$out.json"
    ;;
  sim)
    expect 2 "are required" -- sim
    expect 2 "--garment: unknown value 'robe'" --no-output "$out" -- \
      sim --garment robe --scenario lift --out "$out"
    expect 2 "--scenario: unknown value 'fly'" --no-output "$out" -- \
      sim --garment pants --scenario fly --out "$out"
    expect 2 "--frames must be >= 1" --no-output "$out" -- \
      sim --garment pants --scenario lift --out "$out" --frames 0
    expect 2 "--frames: '1e9' is not an integer" -- sim --frames 1e9
    expect 2 "--seed: '-1' is not a non-negative integer" -- sim --seed -1
    expect 2 "--pcd must be" --no-output "$out" -- \
      sim --garment pants --scenario lift --out "$out" --pcd zip
    expect 2 "--size: unknown value 'xl'" --no-output "$out" -- \
      sim --garment pants --scenario lift --out "$out" --size xl
    printf 'x' >"$work/file"
    expect 1 "error|exists|directory|Not a directory|cannot" -- \
      sim --garment pants --scenario lift --out "$work/file/sub" --frames 1
    # --rosbag: an unwritable bag is an error (exit 1); without librosbag, a usage error
    if "$abcm" sim --garment pants --scenario lift --frames 1 --rosbag "$work/ok.bag" >/dev/null 2>&1; then
      expect 1 "abcm sim: .*(Error|error|open|directory)" -- \
        sim --garment pants --scenario lift --frames 1 --rosbag "$work/file/x.bag"
    else
      expect 2 "built without librosbag" -- sim --garment pants --scenario lift --rosbag "$work/x.bag"
    fi
    ;;
  track)
    expect 2 "are required" -- track
    expect 2 "go together" -- track --clouds "$work/clouds"
    expect 2 "--frames >= 1" -- track --garment pants --scenario lift --frames 0
    expect 2 "--occlusion in" -- track --garment pants --scenario lift --occlusion 1.5
    expect 2 "--garment: unknown value 'robe'" -- track --garment robe --scenario lift
    expect 2 "--scenario: unknown value 'fly'" -- track --garment pants --scenario fly
    expect 2 "unknown --config 'x'" -- track --garment pants --scenario lift --config x
    expect 2 "unknown camera 'side'" -- track --garment pants --scenario lift --camera side
    expect 1 "cannot open" --no-output "$out.json" -- \
      track --clouds "$work/clouds" --model "$work/missing.json" --out "$out.json"
    expect 1 "dup.json:1:[0-9]+: duplicate key \"center\"" --no-output "$out.json" -- \
      track --clouds "$work/clouds" --model "$work/dup.json" --out "$out.json"
    expect 1 "robe.json:1:[0-9]+: unknown garment category" --no-output "$out.json" -- \
      track --clouds "$work/clouds" --model "$work/robe.json" --out "$out.json"
    expect 1 "dir.json" --no-output "$out.json" -- \
      track --clouds "$work/clouds" --model "$work/dir.json" --out "$out.json"
    ;;
  dress)
    expect 2 "--trials must be >= 1" --no-output "$out/trials.json" -- \
      dress --trials 0 --out "$out"
    expect 2 "--trials: 'many' is not an integer" -- dress --trials many
    expect 2 "unknown option" -- dress --frames 10
    ;;
  demo)
    expect 2 "--frames must be >= 1" --no-output "$out/metrics.json" -- demo --frames 0 --out "$out"
    expect 2 "--seed: 'x' is not a non-negative integer" -- demo --seed x
    expect 2 "unknown option" -- demo --bogus
    ;;
  *)
    echo "unknown subcommand $cmd"
    exit 2
    ;;
esac
[ "$failures" -eq 0 ] || { echo "$failures case(s) failed"; exit 1; }
echo "all cases passed"
