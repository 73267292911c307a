#!/usr/bin/env python3
"""Draws the seed paper's figures for one flight from the trace `quadtune simulate --trace` writes.

usage: /usr/bin/python3 scripts/plot_trace.py TRACE.csv [--out DIR]

Writes into DIR (default: beside the trace, named after it without .csv):
  positions.png  x, y and z over their references
  attitudes.png  roll, pitch and yaw over the desired angles of the outer loop (yaw_d = 0)
  rotors.png     the four rotor commands and speeds against the 2618 rad/s limit
  errors.png     the position error per axis and in 3-D, and the attitude errors
  path3d.png     the 3-D path over the reference
The trace is all it reads: its header lines (plant, gains, seed) title the figures. Debian's
matplotlib and numpy (scripts/setup.sh) draw them, with the Agg backend, so it runs
without a display.
"""
import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

DEG = 180.0 / np.pi
ROTOR_LIMIT_RAD_S = 2618.0  # Crazyflie 2.0 / CrazyS rotor speed cap (core/vehicle.cc).
NEEDED = ["time_s", "x_m", "y_m", "z_m", "roll_rad", "pitch_rad", "yaw_rad", "x_ref_m", "y_ref_m",
          "z_ref_m", "roll_des_rad", "pitch_des_rad", "yaw_des_rad"] + \
         [f"w_cmd{i}_rad_s" for i in range(1, 5)] + [f"w{i}_rad_s" for i in range(1, 5)]


def read_trace(path):
    """The comment lines (without '# ') and the columns by name; exits with a message otherwise."""
    comments, header, rows = [], None, []
    with open(path) as f:
        for number, line in enumerate(f, 1):
            if header is None and line.startswith("#"):
                comments.append(line[1:].strip())
            elif header is None:
                header = line.strip().split(",")
            elif line.strip():
                rows.append(line)
    if header is None or not rows:
        sys.exit(f"plot_trace: {path} has no header row or no data: not a quadtune trace")
    missing = [c for c in NEEDED if c not in header]
    if missing:
        sys.exit(f"plot_trace: {path} lacks the columns {', '.join(missing)}: not a quadtune "
                 f"simulate --trace file")
    data = np.loadtxt(rows, delimiter=",", ndmin=2)
    if data.shape[1] != len(header):
        sys.exit(f"plot_trace: {path}: {data.shape[1]} fields a row under a header of {len(header)}")
    return comments, {name: data[:, i] for i, name in enumerate(header)}


def title_of(comments, path):
    plant = next((c for c in comments if c.startswith("plant ")), "")
    return f"{os.path.basename(path)}: {plant}" if plant else os.path.basename(path)


def stride(t):
    """Every k-th row, so that a figure holds at most about 20,000 points a line."""
    return max(1, len(t["time_s"]) // 20000)


def outside_legend(ax):
    """The legend of `ax` right of its plot, where it covers none of the data."""
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0, fontsize=8)


def over_desired(t, quantities, desired, labels, scale, title, path):
    k = stride(t)
    time = t["time_s"][::k]
    fig, axes = plt.subplots(len(quantities), 1, figsize=(10, 2.2 * len(quantities) + 0.6),
                             sharex=True, squeeze=False)
    for ax, q, d, label in zip(axes[:, 0], quantities, desired, labels):
        ax.plot(time, scale * t[d][::k], "k--", lw=1.0, label="reference / desired")
        ax.plot(time, scale * t[q][::k], lw=1.0, label="actual")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    outside_legend(axes[0, 0])
    axes[-1, 0].set_xlabel("time (s)")
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def rotors(t, title, path):
    k = stride(t)
    time = t["time_s"][::k]
    fig, axes = plt.subplots(2, 1, figsize=(10, 6), sharex=True)
    for i in range(1, 5):
        axes[0].plot(time, t[f"w_cmd{i}_rad_s"][::k], lw=0.7, label=f"rotor {i}")
        axes[1].plot(time, t[f"w{i}_rad_s"][::k], lw=0.7, label=f"rotor {i}")
    for ax, what in zip(axes, ["commanded", "actual"]):
        ax.axhline(ROTOR_LIMIT_RAD_S, color="k", ls="--", lw=1, label="limit 2618 rad/s")
        ax.set_ylabel(f"{what} rotor speed (rad/s)")
        ax.grid(alpha=0.3)
    outside_legend(axes[0])
    axes[1].set_xlabel("time (s)")
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def errors(t, title, path):
    k = stride(t)
    time = t["time_s"][::k]
    e = {axis: t[f"{axis}_m"] - t[f"{axis}_ref_m"] for axis in "xyz"}
    norm = np.sqrt(e["x"] ** 2 + e["y"] ** 2 + e["z"] ** 2)
    fig, axes = plt.subplots(2, 1, figsize=(10, 6), sharex=True)
    for axis in "xyz":
        axes[0].plot(time, 1000 * e[axis][::k], lw=0.8, label=f"{axis} - {axis}_ref")
    axes[0].plot(time, 1000 * norm[::k], "k", lw=1.0, label="3-D distance")
    axes[0].set_ylabel("position error (mm)")
    for angle in ["roll", "pitch", "yaw"]:
        axes[1].plot(time, DEG * (t[f"{angle}_rad"] - t[f"{angle}_des_rad"])[::k], lw=0.8,
                     label=f"{angle} - desired")
    axes[1].set_ylabel("attitude error (deg)")
    axes[1].set_xlabel("time (s)")
    for ax in axes:
        ax.grid(alpha=0.3)
        outside_legend(ax)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def path3d(t, title, path):
    k = stride(t)
    fig = plt.figure(figsize=(7, 6))
    ax = fig.add_subplot(projection="3d")
    ax.plot(t["x_ref_m"][::k], t["y_ref_m"][::k], t["z_ref_m"][::k], "k--", lw=1.0,
            label="reference")
    ax.plot(t["x_m"][::k], t["y_m"][::k], t["z_m"][::k], lw=1.0, label="actual")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    ax.legend(loc="upper left")
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def main():
    parser = argparse.ArgumentParser(description="Draws the seed paper's figures for a trace.")
    parser.add_argument("trace", help="a CSV written by quadtune simulate --trace")
    parser.add_argument("--out", help="folder for the PNGs (default: the trace's name without .csv)")
    args = parser.parse_args()
    if not os.path.isfile(args.trace):
        sys.exit(f"plot_trace: {args.trace} is not a file")
    out = args.out or os.path.splitext(args.trace)[0]
    os.makedirs(out, exist_ok=True)
    comments, t = read_trace(args.trace)
    title = title_of(comments, args.trace)
    over_desired(t, ["x_m", "y_m", "z_m"], ["x_ref_m", "y_ref_m", "z_ref_m"],
                 ["x (m)", "y (m)", "z (m)"], 1.0, f"Positions over their references\n{title}",
                 os.path.join(out, "positions.png"))
    over_desired(t, ["roll_rad", "pitch_rad", "yaw_rad"],
                 ["roll_des_rad", "pitch_des_rad", "yaw_des_rad"],
                 ["roll (deg)", "pitch (deg)", "yaw (deg)"], DEG,
                 f"Attitudes over the desired angles\n{title}", os.path.join(out, "attitudes.png"))
    rotors(t, f"Rotor commands and speeds\n{title}", os.path.join(out, "rotors.png"))
    errors(t, f"Tracking errors\n{title}", os.path.join(out, "errors.png"))
    path3d(t, f"3-D path\n{title}", os.path.join(out, "path3d.png"))
    print(f"plot_trace: wrote positions.png, attitudes.png, rotors.png, errors.png and path3d.png "
          f"into {out}")


if __name__ == "__main__":
    main()
