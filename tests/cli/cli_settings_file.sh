#!/usr/bin/env bash
# `abcm track --config-file FILE` (docs/user-guide.md, "Settings files"): a settings file gives
# the same run as the same options on the command line, the command line wins over the file,
# the tracker's settings (--tracker-*) change the run, and a bad file is a usage error (exit 2)
# naming the problem. Also `abcm track --help` (CLI11) lists the options with their defaults.
#   tests/cli/cli_settings_file.sh ABCM_BINARY
set -uo pipefail
abcm=${1:?usage: cli_settings_file.sh ABCM_BINARY}
work=$(mktemp -d "${TMPDIR:-/tmp}/abcm_cli_settings_XXXXXX")
trap 'rm -rf "$work"' EXIT
failures=0
fail() {
  echo "FAIL $*"
  failures=$((failures + 1))
}
# the per-frame boundary errors and S of a metrics.json (no timings)
errors() { grep -oE '"(boundary_error_mm|s)": [-0-9.e]+' "$1"; }

# --help: per subcommand, with defaults and the tracker settings
"$abcm" track --help >"$work/help" 2>&1 || fail "abcm track --help exits $?"
for want in "usage: abcm track" "--frames" "--tracker-range" "0.025" "--config" "Tracker settings"; do
  grep -q -- "$want" "$work/help" || fail "abcm track --help does not show '$want'"
done

world=(--garment pants --scenario lift --seed 3 --frames 3)
"$abcm" track "${world[@]}" --out "$work/default.json" >/dev/null 2>"$work/err" ||
  fail "the default run: $(cat "$work/err")"
"$abcm" track "${world[@]}" --points 24 --tracker-range 0.05 --tracker-icp false \
  --out "$work/cmdline.json" >/dev/null 2>"$work/err" || fail "the command-line run: $(cat "$work/err")"
cat >"$work/settings.ini" <<'INI'
# abcm track settings
garment = pants
scenario = lift
seed = 3
frames = 5
[track]
points = 24
tracker-range = 0.05
tracker-icp = false
INI
# frames = 5 in the file, --frames 3 on the command line: the command line wins
"$abcm" track --config-file "$work/settings.ini" --frames 3 --out "$work/file.json" \
  >/dev/null 2>"$work/err" || fail "the settings-file run: $(cat "$work/err")"
errors "$work/cmdline.json" >"$work/cmdline.txt"
errors "$work/file.json" >"$work/file.txt"
errors "$work/default.json" >"$work/default.txt"
[ -s "$work/cmdline.txt" ] || fail "no frames in the command-line run's metrics.json"
frames=$(grep -c '"frame":' "$work/file.json")
[ "$frames" -eq 3 ] || fail "--frames 3 on the command line did not win over frames = 5 ($frames frames)"
cmp -s "$work/cmdline.txt" "$work/file.txt" ||
  fail "the settings file and the same options on the command line differ: $(diff "$work/cmdline.txt" "$work/file.txt" | head -4)"
cmp -s "$work/default.txt" "$work/cmdline.txt" &&
  fail "--points 24 --tracker-range 0.05 --tracker-icp false changed nothing"
[ "$failures" -eq 0 ] && echo "ok   settings file = command line, the command line wins, the settings act"

# bad files: exit 2 and a message naming the problem
expect2() {
  local pattern=$1
  shift
  "$abcm" track "$@" >/dev/null 2>"$work/err"
  local got=$?
  if [ "$got" -ne 2 ] || ! grep -Eq -- "$pattern" "$work/err"; then
    fail "abcm track $*: exit $got (expected 2), stderr: $(cat "$work/err") (expected /$pattern/)"
  else
    echo "ok   abcm track $* -> 2"
  fi
}
printf 'frames = abc\n' >"$work/bad_value.ini"
expect2 "--frames: 'abc' is not an integer" --config-file "$work/bad_value.ini"
printf 'tracker-range = 5\n' >"$work/out_of_range.ini"
expect2 "--tracker-range must be in \[0.001, 1\]" --garment pants --scenario lift \
  --config-file "$work/out_of_range.ini"
printf 'tracker-icp = maybe\n' >"$work/bad_bool.ini"
expect2 "--tracker-icp: unknown value 'maybe'" --config-file "$work/bad_bool.ini"
printf 'no-such-option = 1\n' >"$work/bad_key.ini"
expect2 "unknown key .no-such-option." --config-file "$work/bad_key.ini"
printf '[sim]\nframes = 3\n' >"$work/bad_section.ini"
expect2 "a section \[sim\]" --config-file "$work/bad_section.ini"
expect2 "missing.ini" --config-file "$work/missing.ini"
# only abcm track reads settings files
"$abcm" sim --config-file "$work/settings.ini" --out "$work/sim" >/dev/null 2>"$work/err"
got=$?
{ [ "$got" -eq 2 ] && grep -q "unknown option '--config-file'" "$work/err"; } ||
  fail "abcm sim --config-file: exit $got, stderr: $(cat "$work/err")"
[ "$failures" -eq 0 ] || { echo "$failures case(s) failed"; exit 1; }
echo "all cases passed"
