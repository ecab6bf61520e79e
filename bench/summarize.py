#!/usr/bin/env python3
"""Compact summary of a bench/run results folder (Google Benchmark JSON files).

    python3 bench/summarize.py results/bench/2026-12-16T18-40-00Z

Prints one table per executable: benchmark name, time with its unit (for the spacecraft benchmarks
the time per LM iteration) and the counters that matter (time split, sizes, memory, bit identity),
then for spacecraft_bench's BM_Scaling the check of docs/PERFORMANCE.md's targets: time per
iteration against the linear extrapolation from T = 1 h at the same rate, and peak RSS against 2 GB.
Repetition aggregates (mean/median/stddev) are shown when present. Exit code 1 if the folder holds
no readable JSON file or a benchmark reported an error (Google Benchmark's SkipWithError, e.g. a
yardstick whose result check failed: each is also named on stderr), 2 for bad usage.
"""
import glob
import json
import os
import re
import sys

# Counters shown when a benchmark has them, in this order (name in the table, counter, format).
COLUMNS = [
    ("iter_ms", "iter_ms", "{:.3f}"),
    ("cpu_ms", "cpu_iter_ms", "{:.3f}"),
    ("eval%", "eval_share", "{:.0%}"),
    ("asm%", "assembly_share", "{:.0%}"),
    ("lin%", "linear_share", "{:.0%}"),
    ("setup_ms", "setup_ms", "{:.1f}"),
    ("build_ms", "build_ms", "{:.1f}"),
    ("lm_its", "lm_iterations", "{:.0f}"),
    ("acc", "lm_accepted", "{:.0f}"),
    ("blocks", "residual_blocks", "{:.0f}"),
    ("peakRSS_MB", "peak_rss_MB", "{:.0f}"),
    ("bitid", "bit_identical", "{:.0f}"),
    ("rms_deg", "rms_deg", "{:.4f}"),
]
TARGET_RSS_MB = 2000.0
TARGET_EXTRAPOLATION = 1.2


def load(folder):
    runs = {}
    for path in sorted(glob.glob(os.path.join(folder, "*.json"))):
        exe = os.path.basename(path).split(".")[0]
        try:
            with open(path) as f:
                data = json.load(f)
        except (OSError, ValueError) as e:
            print(f"summarize: cannot read {path}: {e}", file=sys.stderr)
            continue
        runs.setdefault(exe, []).extend(data.get("benchmarks", []))
    return runs


def table(rows):
    widths = [max(len(r[i]) for r in rows) for i in range(len(rows[0]))]
    for k, r in enumerate(rows):
        print("  ".join(c.ljust(w) if i == 0 else c.rjust(w) for i, (c, w) in enumerate(zip(r, widths))))
        if k == 0:
            print("  ".join("-" * w for w in widths))


def short_name(b):
    name = b.get("run_name", b["name"])
    name = re.sub(r"/(iterations:\d+|manual_time|real_time)", "", name)
    if b.get("run_type") == "aggregate":
        name += "_" + b.get("aggregate_name", "")
    return name


def summarize_exe(exe, benchmarks):
    used = [c for c in COLUMNS if any(c[1] in b for b in benchmarks)]
    rows = [["benchmark", "time"] + [c[0] for c in used]]
    for b in benchmarks:
        if b.get("error_occurred"):
            rows.append([short_name(b), "ERROR: " + b.get("error_message", "")] + [""] * len(used))
            continue
        row = [short_name(b), f"{b['real_time']:.4g} {b.get('time_unit', 'ns')}"]
        for _, key, fmt in used:
            row.append(fmt.format(b[key]) if key in b else "")
        rows.append(row)
    print(f"\n== {exe} ({len(benchmarks)} results) ==")
    table(rows)


def scaling_check(benchmarks):
    points = {}
    for b in benchmarks:
        m = re.match(r"BM_Scaling/(\d+)/(\d+)/", b["name"] + "/")
        if m and b.get("run_type", "iteration") == "iteration" and "iter_ms" in b:
            points[(int(m.group(1)), int(m.group(2)))] = b
    if not points:
        return
    rows = [["T_h", "rate_Hz", "iter_ms", "lin.extrap_ms", "ratio", "steady_ms", "ratio_steady", "accepted_ms",
             "ratio_accepted", "peakRSS_MB", "RSS_ok"]]
    for (seconds, rate), b in sorted(points.items(), key=lambda kv: (kv[0][1], kv[0][0])):
        ref = points.get((3600, rate))
        it = b["iter_ms"]
        # steady: without iteration 0 (the solver's set-up), per iteration
        n = b["lm_iterations"]
        steady = (it * n - b.get("setup_ms", 0.0)) / max(1.0, n)
        if ref:
            nr = ref["lm_iterations"]
            ref_steady = (ref["iter_ms"] * nr - ref.get("setup_ms", 0.0)) / max(1.0, nr)
            extrap = ref["iter_ms"] * seconds / 3600.0
            ratio = f"{it / extrap:.2f}"
            ratio_s = f"{steady / (ref_steady * seconds / 3600.0):.2f}"
            extrap_s = f"{extrap:.1f}"
            if "accepted_iter_ms" in b and "accepted_iter_ms" in ref:
                ratio_a = f"{b['accepted_iter_ms'] / (ref['accepted_iter_ms'] * seconds / 3600.0):.2f}"
            else:
                ratio_a = "-"
        else:
            ratio = ratio_s = extrap_s = ratio_a = "-"
        accepted = f"{b['accepted_iter_ms']:.1f}" if "accepted_iter_ms" in b else "-"
        rss = b.get("peak_rss_MB", 0.0)
        rows.append([f"{seconds / 3600:g}", str(rate), f"{it:.1f}", extrap_s, ratio, f"{steady:.1f}", ratio_s,
                     accepted, ratio_a, f"{rss:.0f}", "yes" if rss < TARGET_RSS_MB else "NO"])
    print(f"\n== scaling targets: time per iteration within {TARGET_EXTRAPOLATION}x of the linear extrapolation "
          f"from 1 h; peak RSS < {TARGET_RSS_MB:.0f} MB ==")
    table(rows)


def main(argv):
    if len(argv) != 2 or argv[1] in ("-h", "--help"):
        print(__doc__.strip().splitlines()[2].strip(), file=sys.stderr)
        return 2
    runs = load(argv[1])
    if not runs:
        print(f"summarize: no benchmark JSON in {argv[1]}", file=sys.stderr)
        return 1
    machine = os.path.join(argv[1], "machine.txt")
    if os.path.exists(machine):
        with open(machine) as f:
            print(f.read().rstrip())
    for exe, benchmarks in runs.items():
        summarize_exe(exe, benchmarks)
    scaling_check(runs.get("spacecraft_bench", []))
    errors = [(exe, b) for exe, benchmarks in runs.items() for b in benchmarks if b.get("error_occurred")]
    for exe, b in errors:
        print(f"summarize: {exe} {short_name(b)} reported an error: {b.get('error_message', '(no message)')}",
              file=sys.stderr)
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
