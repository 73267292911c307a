#!/usr/bin/env python3
"""Writes the page of a `quadtune identify` fit: one self-contained HTML file (figures as inline
PNG, no network).

usage: /usr/bin/python3 identify_report.py --fit FIT.json --record RECORD.csv
                                           --windows WINDOWS.csv --out HTML
                                           [--mismatch-ratio R] [--plant-file NOTE]
                                           [--made-by COMMAND]
                                           [--command LABEL=COMMAND ...]

`quadtune identify --report` (apps/quadtune/identify_report.h) calls it with the fit as `identify --json`
prints it, the record as the fit read it (RECORD.csv: time_s, x_m, y_m, z_m, roll_rad,
pitch_rad, yaw_rad, w1..w4_rad_s and w_cmd1..w_cmd4_rad_s, NaN where not recorded) and each
window's prediction error by channel group with the start plant and with the fitted one
(WINDOWS.csv: time_s, then start_G and fitted_G for the groups position_m, velocity_m_s,
attitude_rad, rate_rad_s, rotor_speed_rad_s). The page shows:
  what was fitted and how the fit ended, the model mismatches and the parameters the flight
  cannot identify (in red and amber), the record's path and altitude, its rotor speeds and
  commands, each window's prediction error before and after the fit, the parameters (start,
  fitted, standard deviation), the residuals against the noise the record shows (a group above
  R times it in red), the command that made the fit, and the commands that go on from it (each
  --command, in order).
Its closing script sets data-figures="drawn N" on <body> as scripts/report_page.py says.
Exit status 2 when a file is not what identify writes (the message says which), 3 when
matplotlib or numpy is missing.
"""
import argparse
import html
import json
import math

from report_page import cells, command_sections, definition_list, fail, import_plotting, \
    line_figure, number, png, read_table, write_page

plt = np = None

MAX_POINTS = 4000  # A line of a figure, at most.
GROUPS = [("position_m", "position (mm)", 1000.0), ("velocity_m_s", "velocity (mm/s)", 1000.0),
          ("attitude_rad", "attitude (deg)", 180.0 / math.pi),
          ("rate_rad_s", "body rate (deg/s)", 180.0 / math.pi),
          ("rotor_speed_rad_s", "rotor speed (rad/s)", 1.0)]
RECORD_COLUMNS = ["time_s", "x_m", "y_m", "z_m", "roll_rad", "pitch_rad", "yaw_rad"] + \
    [f"w{i}_rad_s" for i in range(1, 5)] + [f"w_cmd{i}_rad_s" for i in range(1, 5)]


def columns_of(path, needed, thin):
    """`needed` columns of the CSV at `path` as arrays, every k-th row when `thin`."""
    _, rows = read_table(path)
    if not rows or any(c not in rows[0] for c in needed):
        fail(f"{path} lacks a column of {', '.join(needed)}")
    k = max(1, len(rows) // MAX_POINTS) if thin else 1
    try:
        return {c: np.array([float(r[c]) for r in rows[::k]]) for c in needed}
    except ValueError as e:
        fail(f"{path}: {e}")


def record_figure(record):
    fig, (path, height) = plt.subplots(1, 2, figsize=(11, 4.5),
                                       gridspec_kw={"width_ratios": [1, 1.6]})
    path.plot(record["x_m"], record["y_m"], lw=1.0, label="recorded")
    path.set_aspect("equal", adjustable="datalim")
    path.set_xlabel("x (m)")
    path.set_ylabel("y (m)")
    path.grid(alpha=0.3)
    path.legend()
    for name, label in (("z_m", "z (m)"), ("roll_rad", "roll (rad)"), ("pitch_rad", "pitch (rad)"),
                        ("yaw_rad", "yaw (rad)")):
        height.plot(record["time_s"], record[name], lw=0.8, label=label)
    return line_figure(fig, height, "time (s)", "recorded (m, rad)")


def rotor_figure(record):
    speeds = [f"w{i}_rad_s" for i in range(1, 5)]
    commands = [f"w_cmd{i}_rad_s" for i in range(1, 5)]
    shown = [(label, names) for label, names in (("speed", speeds), ("command", commands))
             if np.isfinite(record[names[0]]).any()]
    fig, axes = plt.subplots(len(shown), 1, figsize=(10, 2.8 * len(shown)), sharex=True,
                             squeeze=False)
    for ax, (label, names) in zip(axes[:, 0], shown):
        for i, name in enumerate(names):
            ax.plot(record["time_s"], record[name], lw=0.6, label=f"rotor {i + 1}")
        ax.set_ylabel(f"rotor {label} (rad/s)")
        ax.grid(alpha=0.3)
    axes[0, 0].legend(loc="lower right", ncol=4, fontsize=8)
    axes[-1, 0].set_xlabel("time (s)")
    fig.tight_layout()
    return png(fig)


def window_figure(windows):
    """Each window's prediction error per group, start plant against fitted, on a log scale."""
    groups = [g for g in GROUPS if np.isfinite(windows[f"fitted_{g[0]}"]).any()]
    fig, axes = plt.subplots(len(groups), 1, figsize=(10, 2.2 * len(groups)), sharex=True,
                             squeeze=False)
    for ax, (name, label, scale) in zip(axes[:, 0], groups):
        for which, style in (("start", "."), ("fitted", ".")):
            values = scale * windows[f"{which}_{name}"]
            positive = values > 0
            ax.plot(windows["time_s"][positive], values[positive], style, ms=3,
                    label=f"{which} plant")
        ax.set_yscale("log")
        ax.set_ylabel(label, fontsize=9)
        ax.grid(alpha=0.3)
    axes[0, 0].legend(loc="upper right", fontsize=8)
    axes[-1, 0].set_xlabel("time of the window's first sample (s)")
    fig.tight_layout()
    return png(fig)


def parameter_table(parameters):
    out = ["<table><tr><th>parameter</th><th>start</th><th>fitted</th><th>std. dev.</th>"
           "<th>change (%)</th><th>identifiable</th></tr>"]
    for key, p in parameters.items():
        start, value, std = p["start"], p["value"], p["std_dev"]
        change = 100.0 * (value / start - 1.0) if start else float("nan")
        mark = "" if p["identifiable"] else "violates"
        out.append(f"<tr><td>{html.escape(key)}</td>" + cells(
            [f"{start:.6g}", f"{value:.6g}", number(str(std)), f"{change:+.3g}",
             "yes" if p["identifiable"] else "no"], mark) + "</tr>")
    return "\n".join(out + ["</table>"])


def residual_table(fit, ratio_limit):
    out = ["<table><tr><th>channel group</th><th>noise weighed by</th>"
           "<th>noise the record shows</th><th>residuals / record noise</th></tr>"]
    for name, label, _ in GROUPS:
        ratio = fit["residual_to_record_noise"].get(name)
        if ratio is None or not math.isfinite(ratio):
            continue
        mark = "fail" if ratio > ratio_limit else ""
        out.append(f"<tr><td>{html.escape(name)}</td>" + cells(
            [number(str(fit["noise_levels"][name])), number(str(fit["record_noise_levels"][name])),
             number(str(ratio))], mark) + "</tr>")
    return "\n".join(out + ["</table>"])


def findings(title, lines, mark):
    if not lines:
        return []
    rows = "".join(f'<tr><td class="{mark}">{html.escape(line)}</td></tr>' for line in lines)
    return [f"<h2>{title}</h2>", f"<table>{rows}</table>"]


def main():
    parser = argparse.ArgumentParser(description="Writes the page of a quadtune identify fit.")
    parser.add_argument("--fit", required=True, help="the fit, as identify --json prints it")
    parser.add_argument("--record", required=True, help="the record as the fit read it")
    parser.add_argument("--windows", required=True, help="each window's prediction error")
    parser.add_argument("--out", required=True, help="the page to write")
    parser.add_argument("--mismatch-ratio", type=float, default=2.0,
                        help="residuals above this many times the record's noise: a mismatch")
    parser.add_argument("--plant-file", default=None, help="what became of the plant file")
    parser.add_argument("--made-by", default=None, help="the command that made the fit")
    parser.add_argument("--command", action="append", default=[], help="LABEL=COMMAND")
    args = parser.parse_args()
    try:
        with open(args.fit) as f:
            fit = json.load(f)
    except (OSError, json.JSONDecodeError) as e:
        fail(f"{args.fit} is not an identify fit: {e}")
    for key in ("trace", "parameters", "noise_levels", "record_noise_levels",
                "residual_to_record_noise", "mismatch", "unidentifiable"):
        if key not in fit:
            fail(f"{args.fit} is not an identify fit: it has no '{key}'")
    global plt, np
    plt, np = import_plotting()
    record = columns_of(args.record, RECORD_COLUMNS, thin=True)
    windows = columns_of(args.windows, ["time_s"] + [f"{w}_{g[0]}" for g in GROUPS
                                                     for w in ("start", "fitted")], thin=False)

    drive = ("the recorded speeds" if not fit["used_commands"] else
             "the commands, from the recorded speeds" if fit["used_speeds"] else
             "the commands, from their history")
    summary = definition_list([
        ("record", fit["trace"]), ("start plant", fit["start_plant"]),
        ("fitted", ", ".join(fit["parameters"])), ("samples", fit["samples"]),
        ("windows", f'{fit["windows"]} ({fit["skipped_windows"]} on the ground, '
                    f'{fit["windows_without_history"]} too early for the motor warm-up)'),
        ("rotors driven by", drive), ("iterations", fit["iterations"]),
        ("termination", fit["termination"]),
        ("cost", f'{fit["initial_cost"]:.5g} at the start, {fit["final_cost"]:.5g} fitted'),
        ("plant file", args.plant_file), ("made by", args.made_by),
        ("revision", fit.get("revision"))])
    name = html.escape(fit["trace"].rsplit("/", 1)[-1])
    sections = [f"<h1>quadtune identify: {name}</h1>", summary]
    sections += findings("Model mismatch: the fitted plant does not explain the record",
                         fit["mismatch"], "fail")
    sections += findings("What the flight cannot identify", fit["unidentifiable"], "violates")
    sections += ["<h2>The record</h2>", record_figure(record), rotor_figure(record),
                 "<h2>Each window's prediction, start plant and fitted plant</h2>",
                 window_figure(windows), "<h2>Parameters</h2>", parameter_table(fit["parameters"]),
                 "<h2>Residuals against the record's noise</h2>",
                 residual_table(fit, args.mismatch_ratio)]
    if args.command:
        sections += ["<h2>Go on</h2>"] + command_sections(args.command)
    write_page(args.out, sections)


if __name__ == "__main__":
    main()
