#!/usr/bin/env bash
# Tests of bench/imu_real.sh on a tiny fixture (a 3 s, 100 Hz recording of a sensor at rest, aligned
# with East-North-Up, and its truth): the clock offset it passes to ctopt imu, (1/f_ref − h)/2 with
# h = 0.01 s (−0.833 ms at the default 120 Hz, 0 with --reference-rate 0), the table, a trial whose
# sample interval cannot be found (exit 1), and its usage errors with their messages and exit status 2.
#
# Usage: imu_real_script_test.sh BENCH_SCRIPT CTOPT   (exit 0 pass, 1 fail)
set -uo pipefail
script=$1
ctopt=$2
dir=$(mktemp -d)
scored=$(mktemp -d)
short=$(mktemp -d)
trap 'rm -rf "$dir" "$scored" "$short"' EXIT
awk 'BEGIN { print "t,gx,gy,gz,ax,ay,az,mx,my,mz"; for (k = 0; k <= 300; k++) printf "%.2f,0,0,0,0,0,9.81,0,20,-40\n", k * 0.01 }' >"$dir/rest.csv"
awk 'BEGIN { print "t,qx,qy,qz,qw,moving"; for (k = 0; k <= 300; k++) printf "%.2f,0,0,0,1,1\n", k * 0.01 }' >"$dir/rest.truth.csv"
failures=0
expect() {  # expect NAME WANTED_STATUS WANTED_TEXT -- COMMAND...
  local name=$1 status=$2 text=$3
  shift 4
  local out rc
  out=$("$@" 2>&1)
  rc=$?
  if [[ $rc != "$status" ]]; then
    echo "FAIL $name: exit $rc, expected $status; output:"$'\n'"$out"
    failures=$((failures + 1))
  elif [[ $out != *"$text"* ]]; then
    echo "FAIL $name: no '$text' in:"$'\n'"$out"
    failures=$((failures + 1))
  else
    echo "ok   $name"
  fi
}
row='rest                                             0.00    0.00  0.00     -     -'
expect "the scores of the fixture" 0 "$row" -- bash "$script" --no-madgwick --ctopt "$ctopt" "$dir"
expect "default reference rate: -0.833 ms" 0 "   -0.833"$'\n' -- bash "$script" --no-madgwick --ctopt "$ctopt" "$dir"
expect "reference rate 0: no offset" 0 "    0.000" -- \
  bash "$script" --no-madgwick --reference-rate 0 --ctopt "$ctopt" "$dir"
expect "reference rate 200 Hz: -2.5 ms" 0 "   -2.500" -- \
  bash "$script" --no-madgwick --reference-rate 200 --ctopt "$ctopt" "$dir"
expect "bad reference rate" 2 "--reference-rate 'x': expected a rate in Hz >= 0 (0 = no clock offset)" -- \
  bash "$script" --reference-rate x --ctopt "$ctopt" "$dir"
expect "own --clock-offset with a reference rate" 2 \
  "--clock-offset after '--' and --reference-rate 120: give --reference-rate 0 to pass your own --clock-offset" -- \
  bash "$script" --ctopt "$ctopt" "$dir" -- --clock-offset 0.001
expect "own --clock-offset with --reference-rate 0" 0 "    0.000" -- \
  bash "$script" --no-madgwick --reference-rate 0 --ctopt "$ctopt" "$dir" -- --clock-offset 0.001
# DIR/score.py, the benchmark's scorer: called in-process where it has score(est, truth) and a main
# guard, run as a program otherwise (both fakes, so that the row shows which one scored).
cp "$dir/rest.csv" "$dir/rest.truth.csv" "$scored/"
printf 'def score(est, truth):\n    return 1.25, 1.0, 0.5\n\nif __name__ == "__main__":\n    raise SystemExit("not as a program")\n' >"$scored/score.py"
expect "score.py with score(): in-process" 0 \
  'rest                                             1.25    1.00  0.50' -- \
  bash "$script" --no-madgwick --ctopt "$ctopt" "$scored"
printf 'print("total 2.50  heading 2.00  inclination 1.00 deg")\n' >"$scored/score.py"
expect "score.py without score(): its command line" 0 \
  'rest                                             2.50    2.00  1.00' -- \
  bash "$script" --no-madgwick --ctopt "$ctopt" "$scored"
printf 't,gx,gy,gz,ax,ay,az\n0.00,0,0,0,0,0,9.81\n' >"$short/one.csv"
printf 't,qx,qy,qz,qw,moving\n0.00,0,0,0,1,1\n' >"$short/one.truth.csv"
expect "one sample: no clock offset, exit 1" 1 \
  "cannot read the sample times of '$short/one.csv': fewer than two samples" -- \
  bash "$script" --no-madgwick --ctopt "$ctopt" "$short"
expect "no DIR: skipped" 77 "skipped: no DIR of real recordings given" -- bash "$script" --ctopt "$ctopt"
if ((failures > 0)); then
  echo "$failures of the checks failed"
  exit 1
fi
