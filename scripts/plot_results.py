#!/usr/bin/python3
"""Draws a results file of `ctopt attitude` or `ctopt attitude approximation` as a PNG.

    plot_results.py RESULTS.json --output FIG.png [--prog NAME]

`ctopt attitude plot` runs this script (Debian: python3-matplotlib); it can also be run by hand.

Input (the --json output of ctopt attitude; only these members are read):
  {"preset": str | null,
   "parameter": null | {"name", "label", "unit", "log_scale": bool, "values": [...]},
   "config": {"estimators": [...], "sensors": [...], "duration_h": ..., ...},
   "results": [{"value": number | null, "estimator": "spl6", "mean_deg": number | null,
                "std_deg": number | null, "made_deg": [per seed, null = failed],
                "failed": [seed numbers],
                optional "seconds_per_iteration": [per seed, null = none],
                optional "made_per_iteration_deg": [[per iteration] per seed]}, ...]}
or {"kind": "approximation-study", "orders": [...], "s_over_n": [...],
    "trajectories": [{"name", "error_deg": [[per S/N] per order]}, ...]}.

Figures:
  sweep (parameter not null): the median of MADE [deg] over the converged seeds per estimator
      against the parameter, with the interquartile range (25th to 75th percentile) as the bar,
      log y, log x if parameter.log_scale; failed seeds are counted in the legend ("spl4 (3
      failed)"; over a sweep "spl4 (21 failed runs)", runs being (value, seed) pairs), points whose
      seeds all failed are left out;
  one run (parameter null): a bar per estimator at the median, interquartile range, log y;
  "seconds_per_iteration" present in every result: the same, with the time per iteration [s] on a
      linear axis (mean +- standard deviation over the seeds that have one) instead of MADE;
  "made_per_iteration_deg" present in every result and parameter null or named "iteration":
      MADE over the iterations (0 = the initialization), one line per estimator, median and
      interquartile range over the seeds that reached that iteration.
  On a log axis a mean +- standard deviation bar runs below zero whenever the spread is larger
  than the mean (one far seed does it) and is cut at the bottom of the plot; the median and the
  quartiles stay positive and show where most seeds are.
  approximation study: one heat map per trajectory (order against S/N), log colours clamped to
      [1e-6, 1e-1] deg as in the paper's Fig. 16.

Exit status: 0 on success; 1 for an unreadable or malformed input (one line naming the file and
the member) or an output that cannot be written; 3 if matplotlib cannot be imported (ctopt then
tries another python3).
"""

import argparse
import json
import math
import sys

EXIT_INPUT = 1
EXIT_NO_MATPLOTLIB = 3


class InputError(Exception):
    """A malformed results file: the message names the member."""


def fail(prog, message, code=EXIT_INPUT):
    print(f"{prog}: error: {message}", file=sys.stderr)
    sys.exit(code)


# ---- reading and checking the document --------------------------------------------------------

def member(obj, key, path, kinds, allow_null=False):
    """obj[key], checked to be one of `kinds` (or null if allowed); `path` names obj."""
    where = f"{path}.{key}" if path else key
    if not isinstance(obj, dict):
        raise InputError(f"'{path or 'the document'}' is not an object")
    if key not in obj:
        raise InputError(f"member '{where}' is missing")
    value = obj[key]
    if value is None and allow_null:
        return None
    if not isinstance(value, kinds) or isinstance(value, bool) and bool not in _flatten(kinds):
        raise InputError(f"member '{where}' is {_kind(value)}, expected {_names(kinds, allow_null)}")
    return value


def _flatten(kinds):
    return kinds if isinstance(kinds, tuple) else (kinds,)


def _kind(value):
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "a boolean"
    if isinstance(value, (int, float)):
        return "a number"
    if isinstance(value, str):
        return "a string"
    if isinstance(value, list):
        return "an array"
    return "an object"


def _names(kinds, allow_null):
    names = {bool: "a boolean", int: "a number", float: "a number", str: "a string", list: "an array",
             dict: "an object"}
    out = []
    for k in _flatten(kinds):
        if names[k] not in out:
            out.append(names[k])
    if allow_null:
        out.append("null")
    return " or ".join(out)


NUMBER = (int, float)


def number_list(values, where, allow_null=True):
    if not isinstance(values, list):
        raise InputError(f"member '{where}' is {_kind(values)}, expected an array")
    for i, v in enumerate(values):
        if v is None and allow_null:
            continue
        if isinstance(v, bool) or not isinstance(v, NUMBER) or not math.isfinite(v):
            raise InputError(f"member '{where}[{i}]' is {_kind(v)}, expected a number"
                             + (" or null" if allow_null else ""))
    return values


def load(path):
    try:
        with open(path, encoding="utf-8") as f:
            text = f.read()
    except OSError as e:
        raise InputError(f"cannot read the file: {e.strerror}") from e
    try:
        return json.loads(text)
    except json.JSONDecodeError as e:
        raise InputError(f"not valid JSON: line {e.lineno} column {e.colno}: {e.msg}") from e
    except UnicodeDecodeError as e:
        raise InputError("not valid JSON: not UTF-8 text") from e


def mean_std(values):
    xs = [v for v in values if v is not None]
    if not xs:
        return None, None
    m = sum(xs) / len(xs)
    if len(xs) < 2:
        return m, None
    return m, math.sqrt(sum((x - m) ** 2 for x in xs) / (len(xs) - 1))


def quantile(sorted_xs, q):
    """The q-quantile (0 <= q <= 1) of sorted values, linear between order statistics."""
    pos = q * (len(sorted_xs) - 1)
    lo = math.floor(pos)
    hi = min(lo + 1, len(sorted_xs) - 1)
    return sorted_xs[lo] + (pos - lo) * (sorted_xs[hi] - sorted_xs[lo])


def median_iqr(values):
    """(median, (median - q25, q75 - median)) of the non-null values; (None, None) if there is none."""
    xs = sorted(v for v in values if v is not None)
    if not xs:
        return None, None
    m = quantile(xs, 0.5)
    return m, (m - quantile(xs, 0.25), quantile(xs, 0.75) - m)


def read_results(doc):
    """The checked run/sweep document: (preset, parameter, config, results)."""
    if not isinstance(doc, dict):
        raise InputError(f"the document is {_kind(doc)}, expected an object")
    preset = member(doc, "preset", "", str, allow_null=True)
    parameter = member(doc, "parameter", "", dict, allow_null=True)
    if parameter is not None:
        for key in ("name", "label", "unit"):
            member(parameter, key, "parameter", str)
        member(parameter, "log_scale", "parameter", bool)
        number_list(member(parameter, "values", "parameter", list), "parameter.values", allow_null=False)
    config = member(doc, "config", "", dict)
    estimators = member(config, "estimators", "config", list)
    for i, e in enumerate(estimators):
        if not isinstance(e, str):
            raise InputError(f"member 'config.estimators[{i}]' is {_kind(e)}, expected a string")
    results = member(doc, "results", "", list)
    if not results:
        raise InputError("member 'results' is empty, expected at least one result")
    for i, r in enumerate(results):
        where = f"results[{i}]"
        if not isinstance(r, dict):
            raise InputError(f"member '{where}' is {_kind(r)}, expected an object")
        value = member(r, "value", where, NUMBER, allow_null=True)
        if parameter is not None and value is None:
            raise InputError(f"member '{where}.value' is null, expected the value of parameter "
                             f"'{parameter['name']}'")
        member(r, "estimator", where, str)
        member(r, "mean_deg", where, NUMBER, allow_null=True)
        member(r, "std_deg", where, NUMBER, allow_null=True)
        number_list(member(r, "made_deg", where, list), f"{where}.made_deg")
        number_list(member(r, "failed", where, list), f"{where}.failed", allow_null=False)
        if "seconds_per_iteration" in r:
            number_list(member(r, "seconds_per_iteration", where, list), f"{where}.seconds_per_iteration")
        if "made_per_iteration_deg" in r:
            seeds = member(r, "made_per_iteration_deg", where, list)
            for k, per_seed in enumerate(seeds):
                if per_seed is not None:
                    number_list(per_seed, f"{where}.made_per_iteration_deg[{k}]")
    return preset, parameter, config, results


def read_study(doc):
    """The checked approximation-study document: (orders, s_over_n, trajectories)."""
    orders = number_list(member(doc, "orders", "", list), "orders", allow_null=False)
    s_over_n = number_list(member(doc, "s_over_n", "", list), "s_over_n", allow_null=False)
    if not orders or not s_over_n:
        raise InputError("members 'orders' and 's_over_n' must not be empty")
    trajectories = member(doc, "trajectories", "", list)
    if not trajectories:
        raise InputError("member 'trajectories' is empty, expected at least one trajectory")
    for i, t in enumerate(trajectories):
        where = f"trajectories[{i}]"
        member(t, "name", where, str)
        rows = member(t, "error_deg", where, list)
        if len(rows) != len(orders):
            raise InputError(f"member '{where}.error_deg' has {len(rows)} rows, expected one per order "
                             f"({len(orders)})")
        for o, row in enumerate(rows):
            number_list(row, f"{where}.error_deg[{o}]", allow_null=False)
            if len(row) != len(s_over_n):
                raise InputError(f"member '{where}.error_deg[{o}]' has {len(row)} values, expected one per "
                                 f"S/N ({len(s_over_n)})")
    return orders, s_over_n, trajectories


# ---- drawing ----------------------------------------------------------------------------------

def title_of(preset, config):
    parts = []
    if "duration_h" in config and isinstance(config["duration_h"], NUMBER):
        parts.append(f"T = {config['duration_h']:g} h")
    sensors = config.get("sensors")
    if isinstance(sensors, list) and sensors:
        names = {"gyro": "rate gyroscope", "sun": "sun sensor", "tam": "magnetometer"}
        parts.append("Sensors: " + ", ".join(names.get(s, str(s)) for s in sensors))
    seeds = config.get("seeds")
    if isinstance(seeds, int) and not isinstance(seeds, bool):
        parts.append(f"{seeds} seed" + ("" if seeds == 1 else "s"))
    text = ". ".join(parts)
    if preset:
        text = f"preset {preset}" + (f" - {text}" if text else "")
    return text


def estimator_order(config, results):
    names = [e for e in config["estimators"]]
    for r in results:
        if r["estimator"] not in names:
            names.append(r["estimator"])
    return names


def label_with_failures(name, failed, points=1):
    """'spl4 (3 failed)' for one run; 'spl4 (21 failed runs)' summed over the points of a sweep."""
    if not failed:
        return name
    return f"{name} ({failed} failed)" if points == 1 else f"{name} ({failed} failed runs)"


def series_of(r, quantity):
    """(centre, bar) of one result for the quantity plotted: the time per iteration as mean and
    standard deviation (a linear axis), MADE as median and (lower, upper) interquartile distances
    (a log axis)."""
    if quantity == "time":
        m, s = mean_std(r["seconds_per_iteration"])
        return m, (s, s) if s is not None else None
    return median_iqr(r["made_deg"])


def bars(errors):
    """The yerr argument of matplotlib for (lower, upper) pairs (None = no bar)."""
    return [[e[0] if e else 0.0 for e in errors], [e[1] if e else 0.0 for e in errors]]


def spread_note(ax, quantity):
    """Says in the plot what the points and bars are."""
    text = ("mean and standard deviation over the seeds" if quantity == "time"
            else "median and interquartile range over the converged seeds")
    ax.text(0.99, 0.01, text, transform=ax.transAxes, ha="right", va="bottom", fontsize=7, alpha=0.7)


def draw_sweep(plt, preset, parameter, config, results, quantity):
    fig, ax = plt.subplots(figsize=(7.0, 4.8))
    for name in estimator_order(config, results):
        rows = sorted((r for r in results if r["estimator"] == name), key=lambda r: r["value"])
        if not rows:
            continue
        failed = sum(len(r["failed"]) for r in rows)
        xs, ys, es = [], [], []
        for r in rows:
            m, s = series_of(r, quantity)
            if m is None:
                continue  # every seed failed at this point
            xs.append(r["value"])
            ys.append(m)
            es.append(s)
        label = label_with_failures(name, failed, len(rows))
        if not xs:
            ax.plot([], [], marker="o", label=label + " (no converged point)")
            continue
        ax.errorbar(xs, ys, yerr=bars(es), marker="o", markersize=4, capsize=3, label=label)
    unit = parameter["unit"]
    label = parameter["label"]
    # The label may already carry its unit ("time between knots [s]").
    ax.set_xlabel(label + (f" [{unit}]" if unit and f"[{unit}" not in label else ""))
    if parameter["log_scale"]:
        ax.set_xscale("log")
    values = sorted(set(parameter["values"]))
    if 0 < len(values) <= 12:  # the swept values themselves as ticks, in plain numbers
        ax.set_xticks(values)
        ax.set_xticklabels([f"{v:g}" for v in values])
        ax.xaxis.set_minor_locator(matplotlib_ticker().NullLocator())
    finish_axes(ax, quantity)
    spread_note(ax, quantity)
    ax.set_title(title_of(preset, config), fontsize=10)
    ax.legend(fontsize=8)
    return fig


def draw_bars(plt, preset, config, results, quantity):
    fig, ax = plt.subplots(figsize=(7.0, 4.8))
    names = estimator_order(config, results)
    labels, ys, es, positions = [], [], [], []
    for i, name in enumerate(names):
        rows = [r for r in results if r["estimator"] == name]
        if not rows:
            continue
        r = rows[0]
        m, s = series_of(r, quantity)
        labels.append(label_with_failures(name, len(r["failed"])))
        positions.append(i)
        ys.append(m)
        es.append(s)
    drawn = [k for k, m in enumerate(ys) if m is not None]
    colors = plt.rcParams["axes.prop_cycle"].by_key().get("color", ["C0"])
    ax.bar([positions[k] for k in drawn], [ys[k] for k in drawn], yerr=bars([es[k] for k in drawn]), capsize=4,
           color=[colors[positions[k] % len(colors)] for k in drawn])
    ax.set_xticks(positions)
    ax.set_xticklabels([labels[k] + ("" if ys[k] is not None else "\n(all failed)") for k in range(len(labels))],
                       fontsize=8)
    finish_axes(ax, quantity)
    spread_note(ax, quantity)
    ax.set_title(title_of(preset, config), fontsize=10)
    return fig


def draw_iterations(plt, preset, config, results):
    fig, ax = plt.subplots(figsize=(7.0, 4.8))
    for name in estimator_order(config, results):
        rows = [r for r in results if r["estimator"] == name]
        if not rows:
            continue
        r = rows[0]
        seeds = [s for s in r["made_per_iteration_deg"] if s is not None]
        length = max((len(s) for s in seeds), default=0)
        xs, ys, es = [], [], []
        for k in range(length):
            m, s = median_iqr([seed[k] for seed in seeds if k < len(seed)])
            if m is None:
                continue
            xs.append(k)
            ys.append(m)
            es.append(s)
        label = label_with_failures(name, len(r["failed"]))
        if xs:
            ax.errorbar(xs, ys, yerr=bars(es), marker="o", markersize=3, capsize=2, label=label)
        else:
            ax.plot([], [], label=label + " (no data)")
    ax.set_xlabel("iteration (0 = after initialization)")
    finish_axes(ax, "made_iterations")
    spread_note(ax, "made_iterations")
    ax.set_title(title_of(preset, config), fontsize=10)
    ax.legend(fontsize=8)
    return fig


def matplotlib_ticker():
    import matplotlib.ticker as ticker
    return ticker


def finish_axes(ax, quantity):
    if quantity == "time":
        ax.set_ylabel("time per iteration [s]")
        ax.set_ylim(bottom=0.0)
    else:
        ax.set_ylabel("MADE(T) [deg]" if quantity == "made_iterations" else "MADE [deg]")
        ax.set_yscale("log", nonpositive="clip")
    ax.grid(True, which="both", alpha=0.3)


def draw_study(plt, colors, doc, orders, s_over_n, trajectories):
    n = len(trajectories)
    columns = min(n, 3)
    rows = (n + columns - 1) // columns
    fig, axes = plt.subplots(rows, columns, figsize=(4.6 * columns + 1.2, 3.4 * rows + 0.6), squeeze=False,
                             constrained_layout=True)
    norm = colors.LogNorm(vmin=1e-6, vmax=1e-1)
    image = None
    for i, t in enumerate(trajectories):
        ax = axes[i // columns][i % columns]
        data = [[min(max(v, 1e-6), 1e-1) for v in row] for row in t["error_deg"]]
        image = ax.imshow(data, origin="lower", aspect="auto", cmap="viridis", norm=norm, interpolation="nearest")
        ax.set_title(t["name"], fontsize=10)
        ax.set_yticks(range(len(orders)))
        ax.set_yticklabels([f"{o:g}" for o in orders], fontsize=7)
        step = max(1, len(s_over_n) // 9)
        ticks = list(range(0, len(s_over_n), step))
        ax.set_xticks(ticks)
        ax.set_xticklabels([f"{s_over_n[k]:g}" for k in ticks], fontsize=7)
        ax.set_xlabel("S/N")
        ax.set_ylabel("order O")
    for j in range(n, rows * columns):
        axes[j // columns][j % columns].set_visible(False)
    bar = fig.colorbar(image, ax=axes.ravel().tolist(), shrink=0.9, aspect=30)
    bar.set_label("mean angle error [deg]")
    preset = doc.get("preset")
    fig.suptitle("Approximation capacity (Fig. 16)" + (f", preset {preset}" if isinstance(preset, str) else ""),
                 fontsize=11)
    return fig


def main():
    parser = argparse.ArgumentParser(description="Draws a ctopt results JSON as a PNG.")
    parser.add_argument("results", help="results JSON of ctopt attitude or ctopt attitude approximation")
    parser.add_argument("--output", required=True, help="PNG file to write")
    parser.add_argument("--prog", default="plot_results.py", help="name used in messages")
    args = parser.parse_args()
    prog = args.prog

    if not args.output.lower().endswith(".png"):
        fail(prog, f"--output '{args.output}': expected a file name ending in .png")
    # The input is checked before matplotlib is imported (fast errors; exit 3 means only "no
    # matplotlib").
    try:
        doc = load(args.results)
        study = isinstance(doc, dict) and doc.get("kind") == "approximation-study"
        if study:
            orders, s_over_n, trajectories = read_study(doc)
        else:  # any other document (whatever its "kind") is read as a run or sweep
            preset, parameter, config, results = read_results(doc)
    except InputError as e:
        fail(prog, f"{args.results}: {e}")

    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.colors as colors
        import matplotlib.pyplot as plt
    except ImportError as e:
        fail(prog, f"matplotlib is not available to {sys.executable} ({e}); install the Debian package "
                   "python3-matplotlib (scripts/install-deps.sh)", EXIT_NO_MATPLOTLIB)

    if study:
        fig = draw_study(plt, colors, doc, orders, s_over_n, trajectories)
    else:
        per_iteration = all("made_per_iteration_deg" in r for r in results) and (
            parameter is None or parameter["name"] == "iteration")
        timing = all("seconds_per_iteration" in r for r in results)
        if per_iteration:
            fig = draw_iterations(plt, preset, config, results)
        elif parameter is None:
            fig = draw_bars(plt, preset, config, results, "time" if timing else "made")
        else:
            fig = draw_sweep(plt, preset, parameter, config, results, "time" if timing else "made")
    try:
        fig.savefig(args.output, dpi=120, bbox_inches="tight")
    except OSError as e:
        fail(prog, f"cannot write --output '{args.output}': {e.strerror}")
    plt.close(fig)


if __name__ == "__main__":
    main()
