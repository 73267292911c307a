#!/usr/bin/env python3
"""Writes report.html for a tune or pareto folder: one self-contained page (figures as inline PNG,
no network).

usage: /usr/bin/python3 report.py DIR --tuned TRACE --published TRACE --out HTML
                                  [--command LABEL=COMMAND ...]

`quadtune report DIR` (and tune and pareto at their end) calls it with the traces of the run's set
(a tune's best gains, a pareto run's knee) and of the published set flown on the run's nominal
scenario (quadtune simulate --trace). It reads DIR's summary.json and its history (a tune's
history.csv, a pareto run's all.csv: a pareto folder is one with front.csv), and a tune's
validation.csv when the validation was flown, a pareto run's front.csv and front.png. The page
shows:
  the x-y path and the position error against time of both sets, the rotor commands of both,
  the convergence (each evaluation's cost and the best so far), the gains, for a tune the held-out
  validation and the out-of-distribution cases, for a pareto run front.png and the front's points
  with their validation (a failed flight's cells red, a broken constraint's amber), and the
  commands that re-fly them (each --command, in order).
Its closing script sets data-figures="drawn N" on <body> once every figure has decoded (N of them),
or data-figures="missing K" when K did not, for a headless browser to check.
Exit status 2 when DIR holds no tune or pareto run or a file is not what one writes (the message
says which), 3 when matplotlib or numpy is missing.
"""
import argparse
import csv
import html
import json
import os

from report_page import cells, command_sections, definition_list, fail, import_plotting, \
    line_figure, number, png, png_file, read_table, write_page

plt = np = None  # matplotlib.pyplot and numpy, imported once the arguments are checked.

OUT_OF_DISTRIBUTION = ("held_out_trajectory", "wide_plant")
MAX_POINTS = 4000  # A line of a figure, at most: the page stays small whatever the flight's length.


def read_costs(path):
    """The cost column of a history (one row per evaluation), read a row at a time."""
    if not os.path.isfile(path):
        fail(f"{path} is not a file")
    with open(path) as f:
        rows = csv.reader(line for line in f if not line.startswith("#"))
        header = next(rows, [])
        if "cost" not in header:
            fail(f"{path} has no cost column: not a tune history")
        column = header.index("cost")
        return [float(row[column]) for row in rows if len(row) > column]


def read_trace(path):
    comments, rows = read_table(path)
    needed = ["time_s", "x_m", "y_m", "z_m", "x_ref_m", "y_ref_m", "z_ref_m"] + \
             [f"w_cmd{i}_rad_s" for i in range(1, 5)]
    if not rows or any(c not in rows[0] for c in needed):
        fail(f"{path} is not a quadtune simulate --trace file")
    k = max(1, len(rows) // MAX_POINTS)
    columns = {c: np.array([float(r[c]) for r in rows[::k]]) for c in needed}
    gains = next((c[len("gains flown "):] for c in comments if c.startswith("gains flown ")), "")
    return columns, gains


def gains_of(text):
    """{name: value} from a trace's "gains flown [controller LAW: ]kp 40, kd 1, ..." line."""
    text = text.split(": ", 1)[1] if text.startswith("controller ") else text
    pairs = [item.split(" ") for item in text.split(", ") if " " in item]
    return {name: value for name, value in pairs}


def xy_figure(tuned, published, label):
    fig, ax = plt.subplots(figsize=(7, 5.5))
    ax.plot(tuned["x_ref_m"], tuned["y_ref_m"], "k--", lw=1.2, label="reference")
    ax.plot(tuned["x_m"], tuned["y_m"], lw=1.2, label=label)
    ax.plot(published["x_m"], published["y_m"], lw=1.2, label="published")
    ax.set_aspect("equal", adjustable="datalim")
    return line_figure(fig, ax, "x (m)", "y (m)")


def error_figure(tuned, published, label):
    fig, ax = plt.subplots(figsize=(10, 3.5))
    for t, label in ((tuned, label), (published, "published")):
        error = np.sqrt(sum((t[f"{a}_m"] - t[f"{a}_ref_m"]) ** 2 for a in "xyz"))
        ax.plot(t["time_s"], 1000 * error, lw=1.0, label=label)
    return line_figure(fig, ax, "time (s)", "3-D position error (mm)")


def rotor_figure(tuned, published, label):
    fig, axes = plt.subplots(2, 1, figsize=(10, 5.5), sharex=True, sharey=True)
    for ax, t, label in zip(axes, (tuned, published), (label, "published")):
        for i in range(1, 5):
            ax.plot(t["time_s"], t[f"w_cmd{i}_rad_s"], lw=0.7, label=f"rotor {i}")
        ax.set_ylabel(f"{label}: command (rad/s)")
        ax.grid(alpha=0.3)
    axes[0].legend(loc="lower right", ncol=4, fontsize=8)
    axes[1].set_xlabel("time (s)")
    fig.tight_layout()
    return png(fig)


def convergence_figure(costs, published_cost):
    cost = np.array(costs)
    index = np.arange(len(cost))
    fig, ax = plt.subplots(figsize=(10, 3.5))
    finite = np.isfinite(cost)
    ax.plot(index[finite], cost[finite], ".", ms=3, alpha=0.5, label="evaluation")
    ax.plot(index, np.minimum.accumulate(np.where(finite, cost, np.inf)), lw=1.5,
            label="best so far")
    if published_cost is not None:
        ax.axhline(published_cost, color="k", ls="--", lw=1, label="published set")
    ax.set_yscale("log")
    return line_figure(fig, ax, "evaluation", "cost")


def case_cells(row):
    """A set's cells on one case, and the class that marks them ("fail", "violates" or "")."""
    if row["status"] != "ok":
        mark = "fail"
        status = f'{row["status"]}: {row["failure_reason"]} at {number(row["failure_time_s"])} s'
    else:
        mark = "violates" if float(row["cost_constraint"]) > 0 else ""
        status = "ok" if not mark else "ok, breaks a constraint"
    return cells([status, number(row["rms_position_error_m"], 1000),
                  number(row["max_position_error_m"], 1000),
                  number(row["saturation_fraction"], 100), number(row["commanded_tilt_p99_deg"])],
                 mark)


def case_name(row):
    if row["scenario_kind"] == "held_out_trajectory" and row.get("scenario_trajectory"):
        return row["scenario_trajectory"]
    return (f'mass x{number(row["scenario_mass_scale"])}, inertia '
            f'x{number(row["scenario_inertia_scale"])}, kF '
            f'x{number(row["scenario_thrust_coefficient_scale"])}, motor lag '
            f'x{number(row["scenario_motor_time_constant_scale"])}, delay '
            f'{row["scenario_control_delay"]}')


def case_table(rows):
    """The cases' table: a row per scenario, the tuned set's cells then the published set's."""
    tuned = {r["scenario"]: r for r in rows if r["gains"] == "best"}
    published = {r["scenario"]: r for r in rows if r["gains"] == "published"}
    metrics = "<th>status</th><th>RMS (mm)</th><th>max (mm)</th><th>saturated (%)</th>" \
              "<th>tilt p99 (deg)</th>"
    out = ['<table><tr><th rowspan="2">case</th><th rowspan="2">kind</th>'
           '<th colspan="5">tuned</th><th colspan="5">published</th></tr>',
           f"<tr>{metrics}{metrics}</tr>"]
    for scenario, t in tuned.items():
        out.append(f'<tr><td>{scenario}: {html.escape(case_name(t))}</td>'
                   f'<td>{html.escape(t["scenario_kind"])}</td>{case_cells(t)}'
                   f"{case_cells(published[scenario])}</tr>")
    return "\n".join(out + ["</table>"])


def gains_table(tuned, published, label):
    rows = "".join(f"<tr><td>{html.escape(name)}</td><td>{html.escape(value)}</td>"
                   f"<td>{html.escape(published.get(name, ''))}</td></tr>"
                   for name, value in tuned.items())
    return f"<table><tr><th>gain</th><th>{label}</th><th>published</th></tr>{rows}</table>"


def front_table(rows, knee):
    """A pareto run's front: a row per point (the knee's in bold), its training figures and its
    validation on the held-out plants; a failed point's cells red, a violating one's amber, and
    the validation cells red where the point does not fly every held-out plant."""
    out = ["<table><tr><th>index</th><th>generation</th><th>feasibility</th><th>RMS (mm)</th>"
           "<th>saturated (%)</th><th>chattering (rad/s^2)</th><th>tilt p99 (deg)</th>"
           "<th>held-out plants flown</th><th>held-out RMS median (mm)</th><th>verdict</th></tr>"]
    for r in rows:
        mark = {"failed": "fail", "violating": "violates"}.get(r["feasibility"], "")
        row = cells([r["index"], r["generation"], r["feasibility"],
                     number(r["rms_position_error_m"], 1000),
                     number(r["saturation_fraction"], 100), number(r["chattering"]),
                     number(r["commanded_tilt_p99_deg"])], mark)
        plants, flown = r.get("validation_plants", ""), r.get("validation_flown", "")
        lost = plants != "" and flown != plants
        row += cells([f"{flown} of {plants}" if plants else "",
                      number(r.get("validation_rms_median_m", ""), 1000) if plants else "",
                      r.get("validation_verdict", "")], "fail" if lost else "")
        style = ' style="font-weight: bold"' if r["index"] == str(knee) else ""
        out.append(f"<tr{style}>{row}</tr>")
    return "\n".join(out + ["</table>"])


def summary_list(summary):
    best, published = summary.get("best_cost"), summary.get("published_cost")
    hypervolume = summary.get("hypervolume", {})
    items = [
        ("status", summary.get("status")),
        ("algorithm", summary.get("algorithm")),
        ("plant", summary.get("plant")),
        ("training scenarios", summary.get("scenarios")),
        ("evaluations", summary.get("evaluations")),
        ("rollouts", summary.get("rollouts")),
        ("best cost", f"{best:.5g}" if isinstance(best, float) else best),
        ("published set's cost", f"{published:.5g}" if isinstance(published, float) else published),
        ("front points", summary.get("front_points")),
        ("hypervolume", hypervolume.get("value") if isinstance(hypervolume, dict) else None),
        ("knee", summary.get("knee", {}).get("index")),
        ("search stopped", summary.get("stop_reason")),
        ("validation", summary.get("validation", {}).get("verdict")),
        ("revision", summary.get("revision")),
    ]
    return definition_list(items)


def main():
    parser = argparse.ArgumentParser(description="Writes a tune or pareto folder's report.html.")
    parser.add_argument("dir")
    parser.add_argument("--tuned", required=True, help="trace of the run's set")
    parser.add_argument("--published", required=True, help="trace of the published set")
    parser.add_argument("--out", required=True, help="the page to write")
    parser.add_argument("--command", action="append", default=[], help="LABEL=COMMAND")
    args = parser.parse_args()
    path = lambda name: os.path.join(args.dir, name)  # noqa: E731
    pareto = os.path.isfile(path("front.csv"))
    kind, history, label = ("pareto", "all.csv", "knee") if pareto else \
        ("tune", "history.csv", "tuned")
    for name in ("summary.json", history):
        if not os.path.isfile(path(name)):
            fail(f"DIR must be the folder of a quadtune tune or pareto run: {path(name)} is "
                 "missing")
    try:
        with open(path("summary.json")) as f:
            summary = json.load(f)
    except json.JSONDecodeError as e:
        fail(f"{path('summary.json')} is not JSON: {e}")
    costs = read_costs(path(history))
    global plt, np
    plt, np = import_plotting()
    tuned, tuned_gains = read_trace(args.tuned)
    published, published_gains = read_trace(args.published)
    published_cost = summary.get("published_cost")

    name = html.escape(os.path.basename(os.path.abspath(args.dir)))
    sections = [f"<h1>quadtune {kind}: {name}</h1>", summary_list(summary),
                f"<h2>The nominal flight, {label} and published</h2>",
                xy_figure(tuned, published, label), error_figure(tuned, published, label),
                "<h2>Rotor commands</h2>", rotor_figure(tuned, published, label),
                "<h2>Convergence</h2>"]
    sections.append(convergence_figure(costs, published_cost) if costs
                    else f"<p>No evaluation in {history}.</p>")
    sections += ["<h2>Gains</h2>",
                 gains_table(gains_of(tuned_gains), gains_of(published_gains), label)]
    if pareto:
        if os.path.isfile(path("front.png")):
            sections += ["<h2>The front</h2>", png_file(path("front.png"))]
        _, rows = read_table(path("front.csv"))
        if rows and any(c not in rows[0] for c in ("index", "feasibility", "cost")):
            fail(f"{path('front.csv')} is not a pareto run's front")
        sections += ["<h2>The front's points</h2>",
                     front_table(rows, summary.get("knee", {}).get("index"))]
    elif os.path.isfile(path("validation.csv")):
        _, rows = read_table(path("validation.csv"))
        if rows and any(c not in rows[0] for c in ("gains", "scenario", "scenario_kind")):
            fail(f"{path('validation.csv')} is not a tune's validation table")
        held_out = [r for r in rows if r["scenario_kind"] not in OUT_OF_DISTRIBUTION]
        outside = [r for r in rows if r["scenario_kind"] in OUT_OF_DISTRIBUTION]
        sections += ["<h2>Validation on held-out plants</h2>", case_table(held_out)]
        if outside:
            sections += ["<h2>Out of distribution</h2>", case_table(outside)]
    else:
        sections.append("<h2>Validation</h2><p>Not flown: the run did not complete.</p>")
    sections.append("<h2>Re-fly</h2>")
    sections += command_sections(args.command)
    write_page(args.out, sections)

if __name__ == "__main__":
    main()
