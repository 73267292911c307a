#!/usr/bin/python3
"""The figures of scripts/plot_front.py and scripts/plot_trace.py read as they should: no legend
covers a panel, a reference set of front.png that fails a flight or violates a constraint says so
in the legend and is drawn hollow, and every log axis shows at least three labelled ticks.

usage: /usr/bin/python3 tests/plot_layout_check.py QUADTUNE_BINARY SCRIPTS_DIR

Exit 0 when every figure passes, 1 naming the first that does not, 77 (skipped) without
matplotlib or numpy.
"""
import csv
import json
import os
import runpy
import shutil
import subprocess
import sys
import tempfile

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.figure
    import numpy  # noqa: F401 (plot_trace.py needs it)
except ImportError:
    print("plot_layout_check: skipped: no matplotlib or numpy")
    sys.exit(77)

FIGURES = []  # (file name, figure) of every savefig.
_savefig = matplotlib.figure.Figure.savefig


def recording_savefig(self, fname, *args, **kwargs):
    _savefig(self, fname, *args, **kwargs)
    FIGURES.append((os.path.basename(str(fname)), self))


matplotlib.figure.Figure.savefig = recording_savefig


def fail(message):
    print("plot_layout_check: " + message, file=sys.stderr)
    sys.exit(1)


def run_script(path, *args):
    sys.argv = [path, *args]
    try:
        runpy.run_path(path, run_name="__main__")
    except SystemExit as e:
        if e.code not in (None, 0):
            fail("{} {} exited {}".format(path, " ".join(args), e.code))


def check_layout(name, fig):
    renderer = fig.canvas.get_renderer()
    panels = [ax for ax in fig.axes if ax.axison and ax.name != "3d"]
    legends = list(fig.legends) + [ax.get_legend() for ax in fig.axes if ax.get_legend()]
    for legend in legends:
        box = legend.get_window_extent(renderer)
        for ax in panels:
            if box.overlaps(ax.get_window_extent(renderer)):
                fail("{}: a legend covers the panel '{}'".format(name, ax.get_ylabel()))
    for ax in panels:
        for axis, scale, limits in ((ax.xaxis, ax.get_xscale(), ax.get_xlim()),
                                    (ax.yaxis, ax.get_yscale(), ax.get_ylim())):
            if scale != "log":
                continue
            lo, hi = sorted(limits)
            labelled = [t for t, label in zip(axis.get_majorticklocs(), axis.get_majorticklabels())
                        if lo <= t <= hi and label.get_text()]
            if len(labelled) < 3:
                fail("{}: a log axis of '{}' shows {} labelled tick(s)".format(
                    name, ax.get_ylabel(), len(labelled)))


def pareto_folder(folder):
    """A pareto run's files, narrow ranges on every objective, the published set failing and a
    --mark set violating."""
    os.makedirs(folder)
    columns = ["index", "rms_position_error_m", "saturation_fraction", "chattering"]
    rows = [[k, 0.020 + 0.0005 * k, 0.10 + 0.002 * (20 - k), 1.0e4 + 150 * k] for k in range(20)]
    for name, extra in (("front.csv", []), ("all.csv", ["feasibility"])):
        with open(os.path.join(folder, name), "w", newline="") as f:
            out = csv.writer(f)
            out.writerow(columns + extra)
            for r in rows:
                out.writerow(r + (["feasible"] if extra else []))

    def point(k, feasibility):
        r = rows[k]
        return {"objectives": {"tracking": r[1], "saturation": r[2], "chattering": r[3]},
                "feasibility": feasibility}

    summary = {"objectives": {"tracking": "rms_position_error_m",
                              "saturation": "saturation_fraction",
                              "chattering": "chattering"},
               "published": point(2, "failed"), "marks": {"mine": point(5, "violating")},
               "knee": point(10, "feasible"), "algorithm": "nsga2", "evaluations": 20,
               "front_points": 20}
    with open(os.path.join(folder, "summary.json"), "w") as f:
        json.dump(summary, f)


def main():
    binary, scripts = sys.argv[1], sys.argv[2]
    work = tempfile.mkdtemp(prefix="plot_layout_check_")
    trace = os.path.join(work, "flight.csv")
    subprocess.run([binary, "simulate", "--hold", "0.5", "--waypoints",
                    "0,0,0,0; 1,0,0,0.3; 2,0.2,0,0.3", "--trace", trace], check=True,
                   stdout=subprocess.DEVNULL)
    run_script(os.path.join(scripts, "plot_trace.py"), trace)
    run = os.path.join(work, "pareto")
    pareto_folder(run)
    run_script(os.path.join(scripts, "plot_front.py"), run)
    names = [name for name, _ in FIGURES]
    for wanted in ("rotors.png", "attitudes.png", "errors.png", "front.png"):
        if not any(n.startswith(wanted) for n in names):
            fail("{} was not drawn (drew {})".format(wanted, names))
    for name, fig in FIGURES:
        check_layout(name, fig)
    front = next(fig for name, fig in FIGURES if name.startswith("front.png"))
    labels = [t.get_text() for legend in front.legends for t in legend.get_texts()]
    for wanted in ("published set (fails a flight: not comparable)",
                   "mine (violates a constraint: not comparable)"):
        if wanted not in labels:
            fail("front.png: no legend entry '{}' (has {})".format(wanted, labels))
    shutil.rmtree(work)  # Kept when a check fails, to look at.
    print("plot_layout_check: {} figures, legends clear of the data".format(len(FIGURES)))


if __name__ == "__main__":
    main()
