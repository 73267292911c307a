#!/usr/bin/python3
"""Draws front.png for a quadtune pareto run: every pair of objectives as a 2-D projection, the
front's points over every feasible evaluation, the published set, the --mark sets and the knee
marked.

usage: /usr/bin/python3 scripts/plot_front.py DIR

DIR is the folder of a quadtune pareto run (its summary.json, front.csv and all.csv). quadtune
pareto runs it itself (the binary holds a copy of this file). Exit status 2 for a wrong argument
(with this usage), 3 when matplotlib is missing (the run then says so and goes on without the
picture). The picture is written atomically: to a temporary name, then renamed.
"""
import csv
import itertools
import json
import os
import sys

UNITS = {
    "rms_position_error_m": ("RMS position error (mm)", 1e3),
    "worst_rms_position_error_m": ("worst-plant RMS position error (mm)", 1e3),
    "cvar_rms_position_error_m": ("CVaR RMS position error (mm)", 1e3),
    "rms_yaw_error_rad": ("RMS yaw error (rad)", 1.0),
    "saturation_fraction": ("saturation (%)", 100.0),
    "chattering": ("chattering (rad/s^2)", 1.0),
}


# How a reference set that is not feasible is drawn and named: its objectives do not compete
# with the front's (a failed flight's metrics cover the part it flew), so it must not look as if
# it beat the front.
NOT_FEASIBLE = {"failed": "fails a flight", "violating": "violates a constraint"}


def reference_label(name, point):
    """The legend entry of a reference set (the published set, a --mark set) and whether it is
    drawn filled: a set that fails a flight or violates a constraint is drawn hollow and says so."""
    why = NOT_FEASIBLE.get(point.get("feasibility", "feasible"))
    return (name, True) if why is None else ("{} ({}: not comparable)".format(name, why), False)


def log_ticks(axis, values):
    """Labelled ticks on a log axis over `values`: the decades where it spans more than one,
    else five values spaced evenly on the log scale, rounded to two significant digits, so that
    a narrow axis never shows a single label."""
    from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter

    lo, hi = min(values), max(values)
    if hi / lo >= 10:
        axis.set_major_locator(LogLocator(base=10, subs=(1.0, 2.0, 5.0)))
    else:
        ticks = sorted({float("{:.2g}".format(lo * (hi / lo) ** (k / 4))) for k in range(5)})
        axis.set_ticks(ticks)
    axis.set_major_formatter(FuncFormatter(lambda v, _: "{:g}".format(v)))
    axis.set_minor_formatter(NullFormatter())


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def pareto_summary(folder):
    """The summary.json of the pareto run in `folder`, or why `folder` holds none."""
    if not os.path.isdir(folder):
        return None, "no such folder"
    for name in ("summary.json", "front.csv", "all.csv"):
        if not os.path.isfile(os.path.join(folder, name)):
            return None, "no " + name + " there"
    try:
        with open(os.path.join(folder, "summary.json")) as f:
            summary = json.load(f)
    except (OSError, ValueError) as e:
        return None, "its summary.json cannot be read: {}".format(e)
    if not isinstance(summary, dict) or "objectives" not in summary:
        return None, "its summary.json is not a pareto run's (no objectives; a tune folder?)"
    return summary, None


def main():
    if sys.argv[1:] in (["--help"], ["-h"]):
        print(__doc__.strip())
        return 0
    if len(sys.argv) != 2:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    folder = sys.argv[1]
    summary, problem = pareto_summary(folder)
    if problem:
        print("plot_front.py: {}: {}; must be the folder of a quadtune pareto run\n\n{}".format(
            folder, problem, __doc__.strip()), file=sys.stderr)
        return 2
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is missing for " + sys.executable, file=sys.stderr)
        return 3
    objectives = summary["objectives"]  # name -> column
    front = read_rows(os.path.join(folder, "front.csv"))
    feasible = [r for r in read_rows(os.path.join(folder, "all.csv"))
                if r["feasibility"] == "feasible"]
    names = list(objectives)
    pairs = list(itertools.combinations(names, 2))
    columns = min(len(pairs), 3)
    rows = (len(pairs) + columns - 1) // columns
    fig, axes = plt.subplots(rows, columns, figsize=(5 * columns, 4.2 * rows), squeeze=False)
    for ax in axes.flat[len(pairs):]:
        ax.axis("off")
    for ax, (a, b) in zip(axes.flat, pairs):
        (label_a, scale_a), (label_b, scale_b) = UNITS[objectives[a]], UNITS[objectives[b]]

        def values(points, name, scale):
            return [float(p[objectives[name]]) * scale for p in points]

        ax.scatter(values(feasible, a, scale_a), values(feasible, b, scale_b), s=4,
                   color="0.8", label="feasible evaluations")
        ax.scatter(values(front, a, scale_a), values(front, b, scale_b), s=12,
                   color="tab:blue", label="front")
        references = [("published set", summary["published"], "*", 160, "tab:red")]
        for k, (label, mark) in enumerate(summary.get("marks", {}).items()):
            references.append((label, mark, "^sPXv"[k % 5], 80, "C{}".format(2 + k % 7)))
        for name, point, marker, size, colour in references:
            label, filled = reference_label(name, point)
            m = point["objectives"]
            ax.scatter([m[a] * scale_a], [m[b] * scale_b], marker=marker, s=size,
                       facecolors=colour if filled else "none", edgecolors=colour,
                       linewidths=1.0 if filled else 1.6, label=label)
        if "knee" in summary:
            knee = summary["knee"]["objectives"]
            ax.scatter([knee[a] * scale_a], [knee[b] * scale_b], marker="D", s=60,
                       facecolors="none", edgecolors="black", label="knee")
        ax.set_xlabel(label_a)
        ax.set_ylabel(label_b)
        # Log axes where every value is positive (a saturation of 0 would vanish on one).
        everything = feasible + front
        for name, scale, set_scale, axis in ((a, scale_a, ax.set_xscale, ax.xaxis),
                                             (b, scale_b, ax.set_yscale, ax.yaxis)):
            shown = values(everything, name, scale)
            if shown and all(v > 0 for v in shown):
                set_scale("log")
                marked = [p["objectives"][name] * scale for _, p, _, _, _ in references]
                log_ticks(axis, shown + [v for v in marked if v > 0])
        ax.grid(True, which="both", alpha=0.3)
    # One legend for every panel, below them, where it covers no point.
    handles, labels = axes.flat[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=min(len(labels), 4), fontsize=8)
    fig.suptitle("quadtune pareto: {} ({} evaluations, {} front points)".format(
        summary["algorithm"], summary["evaluations"], summary["front_points"]))
    legend_inches = 0.3 * ((len(labels) + 3) // 4) + 0.15  # Its rows of labels, and a margin.
    fig.tight_layout(rect=(0, legend_inches / fig.get_figheight(), 1, 1))
    target = os.path.join(folder, "front.png")
    temporary = "{}.tmp-{}.png".format(target, os.getpid())
    fig.savefig(temporary, dpi=110)
    os.replace(temporary, target)
    return 0


if __name__ == "__main__":
    sys.exit(main())
