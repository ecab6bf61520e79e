#!/usr/bin/env python3
"""The cost of the Python binding per call against the C++ call it wraps (docs/PERFORMANCE.md,
"Python bindings"; issue 26 item 6: within 5 %).

    PYTHONPATH=build/release/python /usr/bin/python3 python/bench/overhead.py [--repeats N] [--quick]

For each case the C++ call is timed inside the module, without the GIL (ctopt._ctopt._bench,
python/src/bench_binding.cc), and the Python call around it (time.perf_counter, time.process_time);
the two alternate, N times each. Both clocks are reported: the wall time and the process's CPU
time, which other processes on a shared, loaded machine do not inflate (every case runs on one
thread). The table gives the medians of each side and the overhead Python / C++ - 1 of the medians
and of the minima:

  evaluate   Spline.evaluate of 10^6 times (an S3 spline of order 4 and one of order 6 over
             1000 s, 1 s knots): argument conversion, numpy output arrays, the C++ loop;
             the C++ side runs the same loop into freshly allocated buffers.
  estimate   ctopt.spacecraft.estimate(data, "spl6") on the default configuration (0.2 h at
             1 Hz, seed 0): the readings from numpy, validation, the estimate, the samples at the
             721 sensor times and the spline back; the C++ side is Estimator::estimate on the same
             readings.
Last, the fixed cost of one Spline.evaluate call (one time, 10^4 calls).
"""

from __future__ import annotations

import argparse
import platform
import statistics
import time

import numpy as np

import ctopt
from ctopt import _ctopt, spacecraft

bench = _ctopt._bench


def measure(cpp, py, repeats):
    """Alternating timings: lists of (wall, CPU) seconds of the C++ side and of the Python side."""
    cpp_s, py_s = [], []
    cpp()  # warm up (page cache, allocator)
    py()
    for _ in range(repeats):
        cpp_s.append(cpp())
        wall, cpu = time.perf_counter(), time.process_time()
        py()
        py_s.append((time.perf_counter() - wall, time.process_time() - cpu))
    return cpp_s, py_s


def row(name, cpp_s, py_s):
    cells = [name]
    for k in (0, 1):  # wall, CPU
        c, p = [x[k] for x in cpp_s], [x[k] for x in py_s]
        mc, mp = statistics.median(c), statistics.median(p)
        cells += [f"{mc * 1e3:.1f} / {mp * 1e3:.1f}", f"{(mp / mc - 1) * 100:+.1f} %", f"{(min(p) / min(c) - 1) * 100:+.1f} %"]
    print("| " + " | ".join(cells) + " |")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--repeats", type=int, default=15, help="timings per case and side (default 15)")
    parser.add_argument("--quick", action="store_true", help="3 repeats, evaluations only")
    a = parser.parse_args()
    repeats = 3 if a.quick else a.repeats
    print(f"ctopt {ctopt.__version__}, Python {platform.python_version()}, numpy {np.__version__}, "
          f"{platform.processor() or platform.machine()}, {repeats} alternating repeats\n")
    print("| case | wall C++ / Python, medians (ms) | overhead (medians) | overhead (minima) "
          "| CPU C++ / Python, medians (ms) | overhead (medians) | overhead (minima) |")
    print("|---|---|---|---|---|---|---|")
    t = np.linspace(0.0, 1000.0, 10**6)
    rng = np.random.default_rng(0)
    for order in (4, 6):
        knots = ctopt.uniform_knots(0.0, 1000.0, order, spacing=1.0)
        k = len(knots) - order
        phi = np.cumsum(rng.normal(scale=0.05, size=(k, 3)), axis=0)
        angle = np.linalg.norm(phi, axis=1, keepdims=True)
        vertices = np.hstack([np.sin(angle) * phi / angle, np.cos(angle)])
        s = ctopt.Spline("S3", order, knots, vertices)
        for what in (["value"], ["value", "omega_body"]):
            cpp_s, py_s = measure(lambda: bench.evaluate_seconds(s, t, what, 1)[0],
                                  lambda: s.evaluate(t, what), repeats)
            row(f"evaluate 10^6, S3 order {order}, {' + '.join(what)}", cpp_s, py_s)
    if not a.quick:
        data = spacecraft.simulate(seed=0)
        config = _ctopt.spacecraft.parse_config([])
        cpp_s, py_s = measure(lambda: bench.estimate_seconds(config, 0, "spl6", 1)[0],
                              lambda: spacecraft.estimate(data, "spl6"), repeats)
        row("spacecraft estimate spl6, default configuration", cpp_s, py_s)
    # The fixed cost of one call: evaluating one time, 10^4 calls, against the C++ loop's time per
    # evaluation (why a Python loop over times is the wrong way to use Spline.evaluate).
    calls = 10**4
    one = np.array([500.0])
    start = time.perf_counter()
    for _ in range(calls):
        s.evaluate(one)
    per_call = (time.perf_counter() - start) / calls
    per_time = min(x[0] for x in bench.evaluate_seconds(s, t, ["value"], 3)) / len(t)
    print(f"\nOne Spline.evaluate call with one time: {per_call * 1e6:.2f} us; one evaluation in the C++ loop: "
          f"{per_time * 1e6:.3f} us (S3 order 6, value).")


if __name__ == "__main__":
    main()
