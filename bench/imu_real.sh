#!/usr/bin/env bash
# bench/imu_real.sh — `ctopt imu` on real recordings with optical ground truth, scored with the BROAD
# benchmark's error definitions (Laidig et al., Data 6(7), 72, 2021): one row per trial with the batch
# estimate (total, heading, inclination RMSE during motion, degrees), offline VQF's total where known,
# our Madgwick baseline and the batch run's wall time, then the mean. docs/IMU.md ("Real recordings")
# shows a run.
#
#   bench/imu_real.sh DIR                   # DIR/<trial>.csv + DIR/<trial>.truth.csv (+ DIR/score.py)
#   bench/imu_real.sh --check DIR           # also enforce the bounds of docs/IMU.md (exit 1 if missed)
#   bench/imu_real.sh --ctopt build/release/app/ctopt --out /tmp/est DIR -- --no-mag
#   bench/imu_real.sh --reference-rate 0 DIR  # the estimates on the IMU's own time stamps
#
# The truth's time base (docs/IMU.md "The truth's time base"): BROAD synchronized its optical truth to
# the IMU by matching the gyro with the optical strapdown rate (Laidig et al. 2021, Appendix B), whose
# sample stands for the preceding optical interval, where a digital gyro's sample stands for the
# preceding IMU interval. On BROAD's time base the IMU's motion is therefore (1/f_ref − h)/2 earlier
# than its stamps say (h the trial's median sample interval, f_ref the reference's rate, 120 Hz for
# BROAD's optical system): every run gets `--clock-offset` that much (both methods); the table shows it.
#
# The layout is that of the converted BROAD trials (README.md "Real recordings"): `<trial>.csv` is
# `ctopt imu` input, `<trial>.truth.csv` holds `t,qx,qy,qz,qw,moving` (q_SE, ENU, the benchmark's
# movement flag). If DIR has score.py it scores (the benchmark's own script); otherwise the same
# definitions are computed here. Needs python3 with numpy (Debian: python3-numpy).
#
# --check bounds (docs/IMU.md, issue 23 item 1): mean total <= 1.9 deg, mean inclination <= 0.45 deg,
# and every trial whose offline-VQF total is known (the table below, or DIR/vqf_totals.csv with
# lines `trial,total`) at most 1.3 x VQF's. Arguments after `--` go to every batch run.
# Exit codes: 0 done (and the bounds hold with --check), 1 a bound is missed or a run failed,
# 2 bad usage, 77 DIR is empty (CTest's skip code: run_if_data below).
set -uo pipefail

usage() {
  cat <<'EOF'
usage: bench/imu_real.sh [--check] [--ctopt PATH] [--out DIR] [--no-madgwick] DIR [-- ctopt-imu-options]
  DIR             trials as DIR/<trial>.csv and DIR/<trial>.truth.csv
  --check         exit 1 unless mean total <= 1.9 deg, mean inclination <= 0.45 deg and every
                  trial with a known offline-VQF total is within 1.3 x of it
  --ctopt PATH    the ctopt program (default: build/release/app/ctopt, then ctopt on PATH)
  --out DIR       keep the estimates there (default: a temporary directory, removed)
  --no-madgwick   skip the filter baseline column
  --reference-rate HZ
                  sample rate of the reference whose strapdown rate the IMU was synchronized to,
                  Hz (default: 120, BROAD's optical system); every run gets --clock-offset
                  (1/HZ - h)/2, h the trial's median sample interval; 0 = none (the IMU's stamps)
EOF
}

check=0
ctopt=""
out=""
madgwick=1
reference_rate=120
dir=""
extra=()
while (($# > 0)); do
  case $1 in
    --check) check=1 ;;
    --ctopt) ctopt=${2:-}; shift ;;
    --out) out=${2:-}; shift ;;
    --no-madgwick) madgwick=0 ;;
    --reference-rate) reference_rate=${2:-}; shift ;;
    -h | --help) usage; exit 0 ;;
    --) shift; extra=("$@"); break ;;
    -*) echo "bench/imu_real.sh: unknown option '$1'" >&2; usage >&2; exit 2 ;;
    *)
      if [[ -n $dir ]]; then echo "bench/imu_real.sh: a second DIR '$1'" >&2; exit 2; fi
      dir=$1 ;;
  esac
  shift
done
if [[ -z $dir ]]; then
  echo "bench/imu_real.sh: skipped: no DIR of real recordings given (set CTOPT_IMU_REAL_DIR for the CTest)" >&2
  exit 77
fi
if [[ ! -d $dir ]]; then
  echo "bench/imu_real.sh: '$dir' is not a directory, expected DIR/<trial>.csv and DIR/<trial>.truth.csv" >&2
  exit 2
fi
if ! [[ $reference_rate =~ ^[0-9]+([.][0-9]+)?$ ]]; then
  echo "bench/imu_real.sh: --reference-rate '$reference_rate': expected a rate in Hz >= 0 (0 = no clock offset)" >&2
  exit 2
fi
for a in "${extra[@]}"; do
  if [[ $a == --clock-offset* && $reference_rate != 0 ]]; then
    echo "bench/imu_real.sh: --clock-offset after '--' and --reference-rate $reference_rate: give --reference-rate 0 to pass your own --clock-offset" >&2
    exit 2
  fi
done
here=$(cd "$(dirname "$0")/.." && pwd)
if [[ -z $ctopt ]]; then
  if [[ -x $here/build/release/app/ctopt ]]; then ctopt=$here/build/release/app/ctopt; else ctopt=$(command -v ctopt || true); fi
fi
if [[ -z $ctopt || ! -x $ctopt ]]; then
  echo "bench/imu_real.sh: no ctopt program (--ctopt PATH, or build it: cmake --build build/release --target ctopt_cli)" >&2
  exit 2
fi
python=""
for p in python3 /usr/bin/python3; do
  if command -v "$p" >/dev/null 2>&1 && "$p" -c 'import numpy' >/dev/null 2>&1; then python=$p; break; fi
done
if [[ -z $python ]]; then
  echo "bench/imu_real.sh: needs python3 with numpy (Debian: apt-get install python3-numpy)" >&2
  exit 2
fi
trials=()
for truth in "$dir"/*.truth.csv; do
  [[ -e $truth ]] || continue
  name=$(basename "$truth" .truth.csv)
  [[ -e $dir/$name.csv ]] && trials+=("$name")
done
if ((${#trials[@]} == 0)); then
  echo "bench/imu_real.sh: skipped: no <trial>.csv with <trial>.truth.csv in '$dir'" >&2
  exit 77
fi
if [[ -z $out ]]; then
  out=$(mktemp -d)
  trap 'rm -rf "$out"' EXIT
fi
mkdir -p "$out/batch" "$out/madgwick"

failed=0
: >"$out/times.txt"
# The clock offset of every trial, (1/f_ref − h)/2 with h the median sample interval of the trial (its
# first column, after the header), from one interpreter: a line "offset" or "error MESSAGE" per trial.
declare -A offsets=()
if [[ $reference_rate != 0 ]]; then
  i=0
  while IFS= read -r line; do
    offsets[${trials[$i]}]=$line
    i=$((i + 1))
  done < <("$python" - "$reference_rate" "${trials[@]/#/$dir/}" <<'PYEOF'
import sys
import numpy as np
rate = float(sys.argv[1])
for stem in sys.argv[2:]:
    try:
        t = np.loadtxt(stem + ".csv", delimiter=",", skiprows=1, usecols=0, ndmin=1)
        if t.size < 2:
            raise ValueError("fewer than two samples")
        print("%.9f" % ((1.0 / rate - float(np.median(np.diff(t)))) / 2.0))
    except Exception as e:  # one line per trial, whatever went wrong
        print("error " + " ".join(str(e).split()))
PYEOF
  )
fi
for name in "${trials[@]}"; do
  clock=()
  offset=0
  if [[ $reference_rate != 0 ]]; then
    offset=${offsets[$name]:-error no answer from $python}
    if [[ $offset == error* ]]; then
      echo "bench/imu_real.sh: cannot read the sample times of '$dir/$name.csv': ${offset#error }" >&2
      failed=1
      continue
    fi
    clock=(--clock-offset "$offset")
  fi
  start=$(date +%s.%N)
  if ! "$ctopt" imu --input "$dir/$name.csv" --output "$out/batch/$name.csv" "${clock[@]}" "${extra[@]}" >"$out/batch/$name.log" 2>&1; then
    echo "bench/imu_real.sh: ctopt imu failed on $name (log: $out/batch/$name.log):" >&2
    sed -n '1,40p' "$out/batch/$name.log" >&2
    failed=1
  fi
  end=$(date +%s.%N)
  echo "$name $start $end $offset" >>"$out/times.txt"
  if ((madgwick)); then
    "$ctopt" imu --method madgwick --input "$dir/$name.csv" --output "$out/madgwick/$name.csv" "${clock[@]}" >"$out/madgwick/$name.log" 2>&1 ||
      echo "bench/imu_real.sh: ctopt imu --method madgwick failed on $name" >&2
  fi
done

"$python" - "$dir" "$out" "$check" "${trials[@]}" <<'PYEOF'
import csv, os, subprocess, sys
import numpy as np
dir_, out, check = sys.argv[1], sys.argv[2], sys.argv[3] == "1"
trials = sys.argv[4:]
# Offline VQF (Laidig & Seel 2023, v2.1.1, default parameters) with the benchmark's scorer, total RMSE.
vqf = {"01_undisturbed_slow_rotation_A": 3.37, "04_undisturbed_slow_rotation_with_breaks_A": 1.85,
       "06_undisturbed_fast_rotation_A": 4.11, "08_undisturbed_fast_rotation_with_breaks_A": 2.27,
       "10_undisturbed_slow_translation_A": 2.09, "15_undisturbed_fast_translation_A": 2.80,
       "24_disturbed_tapping_A": 1.16, "26_disturbed_phone_vibration_A": 1.47,
       "28_disturbed_stationary_magnet_A": 2.38, "32_disturbed_attached_magnet_1cm": 1.71}
extra = os.path.join(dir_, "vqf_totals.csv")
if os.path.exists(extra):
    for row in csv.reader(open(extra)):
        if len(row) == 2 and not row[0].startswith("#"):
            vqf[row[0].strip()] = float(row[1])

def read_q(path):
    rows = list(csv.DictReader(open(path)))
    return rows, np.array([[float(r[c]) for c in ("qx", "qy", "qz", "qw")] for r in rows])

def errors(est_path, truth_path):
    # The benchmark's definitions (BROAD's broad_utils.py): d = q_ES,est ⊗ q_ES,true⁻¹, q_ES = conj(q_SE).
    rows, tq = read_q(truth_path)
    moving = np.array([r["moving"] == "1" for r in rows])
    _, eq = read_q(est_path)
    if len(eq) != len(tq):
        raise SystemExit(f"{est_path}: {len(eq)} rows, the truth has {len(tq)}")
    def to_es(q):
        q = q / np.linalg.norm(q, axis=1)[:, None]
        return np.column_stack([q[:, 3], -q[:, 0], -q[:, 1], -q[:, 2]])
    a, b = to_es(eq), to_es(tq)
    w1, x1, y1, z1 = a.T
    w2, x2, y2, z2 = (b * np.array([1, -1, -1, -1])).T
    d = np.column_stack([w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2, w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
                         w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2, w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2])
    d /= np.linalg.norm(d, axis=1)[:, None]
    total = 2 * np.arccos(np.clip(np.abs(d[:, 0]), 0, 1))
    heading = 2 * np.arctan(np.abs(d[:, 3] / d[:, 0]))
    incl = 2 * np.arccos(np.clip(np.sqrt(d[:, 0] ** 2 + d[:, 3] ** 2), 0, 1))
    m = moving & np.all(np.isfinite(tq), axis=1) & np.all(np.isfinite(eq), axis=1)
    return tuple(float(np.rad2deg(np.sqrt(np.mean(e[m] ** 2)))) for e in (total, heading, incl))

scorer = os.path.join(dir_, "score.py")
# The benchmark's own script: its score(est, truth) in this interpreter where it has one and runs its
# command line only under `if __name__ == "__main__"` (no python3 start per file); otherwise its command
# line, "total X  heading Y  inclination Z deg".
scorer_module = None
if os.path.exists(scorer):
    source = open(scorer).read()
    if "def score(" in source and "__name__" in source:
        import importlib.util
        spec = importlib.util.spec_from_file_location("broad_score", scorer)
        scorer_module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(scorer_module)
def score(est, truth):
    if scorer_module is not None:
        return tuple(float(x) for x in scorer_module.score(est, truth))
    if os.path.exists(scorer):
        text = subprocess.run([sys.executable, scorer, est, truth], check=True, capture_output=True, text=True).stdout
        f = text.split()
        return float(f[1]), float(f[3]), float(f[5])
    return errors(est, truth)

times, offsets = {}, {}
for line in open(os.path.join(out, "times.txt")):
    name, a, b, o = line.split()
    times[name] = float(b) - float(a)
    offsets[name] = float(o)
print(f"{'trial':46s} {'total':>6s} {'heading':>7s} {'incl':>5s} {'VQF':>5s} {'ratio':>5s} {'Madgwick':>8s} {'time s':>6s} {'clock ms':>8s}")
rows, problems = [], []
for name in trials:
    est = os.path.join(out, "batch", name + ".csv")
    truth = os.path.join(dir_, name + ".truth.csv")
    if not os.path.exists(est):
        print(f"{name:46s} {'(no estimate)':>20s}")
        problems.append(f"{name}: no estimate")
        continue
    t, h, i = score(est, truth)
    mw = os.path.join(out, "madgwick", name + ".csv")
    mws = f"{score(mw, truth)[0]:8.2f}" if os.path.exists(mw) else f"{'-':>8s}"
    v = vqf.get(name)
    ratio = f"{t / v:5.2f}" if v else f"{'-':>5s}"
    vs = f"{v:5.2f}" if v else f"{'-':>5s}"
    print(f"{name:46s} {t:6.2f} {h:7.2f} {i:5.2f} {vs} {ratio} {mws} {times.get(name, float('nan')):6.1f} {1e3 * offsets.get(name, float('nan')):8.3f}")
    rows.append((t, h, i))
    if v and t > 1.3 * v:
        problems.append(f"{name}: total {t:.2f} deg > 1.3 x VQF's {v:.2f} deg")
if rows:
    m = np.mean(rows, axis=0)
    print(f"{'mean of ' + str(len(rows)) + ' trials':46s} {m[0]:6.2f} {m[1]:7.2f} {m[2]:5.2f}")
    if m[0] > 1.9:
        problems.append(f"mean total {m[0]:.2f} deg > 1.9 deg")
    if m[2] > 0.45:
        problems.append(f"mean inclination {m[2]:.2f} deg > 0.45 deg")
if check and problems:
    print("bounds missed:\n  " + "\n  ".join(problems))
    sys.exit(1)
if check:
    print("bounds hold: mean total <= 1.9 deg, mean inclination <= 0.45 deg, every trial <= 1.3 x VQF")
PYEOF
status=$?
if ((failed)); then exit 1; fi
exit $status
