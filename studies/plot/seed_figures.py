"""Study 2: the seed's figures from two full traces, and the traces downsampled to 20 Hz.

usage: seed_figures.py RESULTS_DIR TRACE_DIR SET_A SET_B   (traces TRACE_DIR/<set>.csv)
"""
import os
import sys

import numpy as np

import studylib as L

out, trace_dir, sets = sys.argv[1], sys.argv[2], sys.argv[3:]
BIN = 50  # Control steps per output sample: 50 ms at 1 kHz.


def load(path):
    comments = []
    with open(path) as f:
        for line in f:
            if not line.startswith("#"):
                header = line.strip().split(",")
                break
            comments.append(line[1:].strip())
    data = np.loadtxt(path, delimiter=",", skiprows=len(comments) + 1)
    return comments, {name: data[:, i] for i, name in enumerate(header)}


def tilt(roll, pitch):
    """The angle between the body's z axis and the vertical for roll and pitch (ZYX angles)."""
    return np.arccos(np.clip(np.cos(roll) * np.cos(pitch), -1.0, 1.0))


traces = {}
for s in sets:
    comments, t = load(f"{trace_dir}/{s}.csv")
    t["tilt_rad"] = tilt(t["roll_rad"], t["pitch_rad"])
    t["tilt_des_rad"] = tilt(t["roll_des_rad"], t["pitch_des_rad"])
    traces[s] = t
    # The downsampled trace: states every 50 ms, and each 50 ms bin's rotor speed range and
    # saturated share, so that nothing the figures show is lost.
    n = len(t["time_s"]) // BIN
    pick = np.arange(n) * BIN
    w = np.stack([t[f"w{i}_rad_s"] for i in range(1, 5)], axis=1)[: n * BIN].reshape(n, BIN * 4)
    sat = t["saturated"][: n * BIN].reshape(n, BIN)
    columns = ["time_s", "x_m", "y_m", "z_m", "x_ref_m", "y_ref_m", "z_ref_m", "roll_rad",
               "pitch_rad", "yaw_rad", "roll_des_rad", "pitch_des_rad", "w1_rad_s", "w2_rad_s",
               "w3_rad_s", "w4_rad_s"]
    rows = [[float(t[c][k]) for c in columns] + [float(w[j].min()), float(w[j].max()),
                                                 float(sat[j].mean())]
            for j, k in enumerate(pick)]
    L.write_csv(f"{out}/trace_{s}_20hz.csv",
                columns + ["w_min_bin_rad_s", "w_max_bin_rad_s", "saturated_share_bin"], rows,
                [f"downsampled to one row per {BIN} control steps by studies/plot/seed_figures.py "
                 f"(w_*_bin and saturated_share_bin over each bin) from a trace whose header read:"]
                + ["  " + c.replace(os.getcwd() + "/", "")  # The repository's paths, relative.
                   for c in comments if not c.startswith("quadtune trace: ")]
                + ["  " + c.replace(trace_dir, "runs/studies/seed_figures")
                   for c in comments if c.startswith("quadtune trace: ")]
                + ["values to 7 significant digits; regenerate: studies/seed_figures.sh"], digits=7)

labels = [L.set_label(s) for s in sets]
colours = [L.set_colour(s) for s in sets]
foot = "regenerate: studies/seed_figures.sh (nominal CrazyS plant, noise-free odometry)"

# 3-D path over the reference, and the distance between them over time.
fig = L.plt.figure(figsize=(12, 5))
ax = fig.add_subplot(1, 2, 1, projection="3d")
t0 = traces[sets[0]]
ax.plot(t0["x_ref_m"], t0["y_ref_m"], t0["z_ref_m"], "k--", lw=1.2, label="reference")
for s, label, colour in zip(sets, labels, colours):
    t = traces[s]
    ax.plot(t["x_m"][::10], t["y_m"][::10], t["z_m"][::10], color=colour, lw=1.0, label=label)
ax.set_xlabel("x (m)")
ax.set_ylabel("y (m)")
ax.set_zlabel("z (m)")
ax.view_init(25, -60)
ax.set_title("3-D path")
ax.legend(loc="upper left")
ax = fig.add_subplot(1, 2, 2)
for s, label, colour in zip(sets, labels, colours):
    t = traces[s]
    error = np.sqrt((t["x_m"] - t["x_ref_m"]) ** 2 + (t["y_m"] - t["y_ref_m"]) ** 2
                    + (t["z_m"] - t["z_ref_m"]) ** 2)
    ax.plot(t["time_s"][::10], 1000 * error[::10], color=colour, lw=0.9, label=label)
for w in (5, 20, 35, 50, 65):
    ax.axvline(w, color="0.6", lw=0.6, ls=":")
ax.set_xlabel("time (s; dotted: waypoint times)")
ax.set_ylabel("3-D distance to the reference (mm)")
ax.set_title("position error over the flight")
ax.legend(loc="upper right")
fig.suptitle("Flight over the handout's square: actual path against the quintic reference")
L.footer(fig, foot)
fig.tight_layout(rect=(0, 0.025, 1, 1))
L.save(fig, f"{out}/path3d.png")


def over_desired(quantities, desired, ylabels, title, path, scale=1.0, unit_note="", limits=()):
    fig, axes = L.plt.subplots(len(quantities), len(sets), figsize=(12, 2.1 * len(quantities) + 0.8),
                               sharex=True, sharey="row", squeeze=False)
    for col, (s, label, colour) in enumerate(zip(sets, labels, colours)):
        t = traces[s]
        time = t["time_s"][::10]
        for row, (q, d, ylabel) in enumerate(zip(quantities, desired, ylabels)):
            ax = axes[row][col]
            if d is not None:
                ax.plot(time, scale * t[d][::10], "k-", lw=0.8, alpha=0.6, label="desired")
            ax.plot(time, scale * t[q][::10], color=colour, lw=0.9, label="actual")
            for value, style in (limits if q == "tilt_rad" else ()):
                ax.axhline(value, color="k", ls=style, lw=0.8)
            if col == 0:
                ax.set_ylabel(ylabel)
            if row == 0:
                ax.set_title(label)
        axes[-1][col].set_xlabel("time (s)")
    handles = [L.plt.Line2D([], [], color="k", alpha=0.6, lw=0.8)] + [
        L.plt.Line2D([], [], color=c, lw=0.9) for c in colours]
    fig.legend(handles, ["desired"] + [f"actual, {label}" for label in labels], loc="lower center",
               bbox_to_anchor=(0.5, 0.02), ncol=len(handles), frameon=False)
    fig.suptitle(title + unit_note)
    L.footer(fig, foot)
    fig.tight_layout(rect=(0, 0.06, 1, 1))
    L.save(fig, path)


over_desired(["x_m", "y_m", "z_m"], ["x_ref_m", "y_ref_m", "z_ref_m"], ["x (m)", "y (m)", "z (m)"],
             "Positions over their references", f"{out}/positions.png")
over_desired(["roll_rad", "pitch_rad", "yaw_rad", "tilt_rad"],
             ["roll_des_rad", "pitch_des_rad", "yaw_des_rad", "tilt_des_rad"],
             ["roll (deg)", "pitch (deg)", "yaw (deg)", "tilt (deg)"],
             "Attitudes over the desired angles of the outer loop (yaw_d = 0), and the tilt\n"
             "(dashed: the 40° limit of the commanded tilt's 99th percentile, dotted: the 60° peak)",
             f"{out}/attitudes.png", scale=57.29577951308232,
             unit_note="; every 10th control step shown", limits=((40, "--"), (60, ":")))

# Rotor speeds: per 50 ms bin the range over the four rotors, and rotor 1's bin mean.
fig, axes = L.plt.subplots(2, len(sets), figsize=(12, 5.5), sharey="row", squeeze=False,
                           gridspec_kw={"height_ratios": [2, 1]})
for col, (s, label, colour) in enumerate(zip(sets, labels, colours)):
    t = traces[s]
    n = len(t["time_s"]) // BIN
    w = np.stack([t[f"w{i}_rad_s"] for i in range(1, 5)], axis=1)[: n * BIN]
    time = t["time_s"][: n * BIN].reshape(n, BIN)[:, 0]
    wb = w.reshape(n, BIN, 4)
    ax = axes[0][col]
    ax.fill_between(time, wb.min(axis=(1, 2)), wb.max(axis=(1, 2)), color=colour, alpha=0.35,
                    lw=0, label="range of the 4 rotors in each 50 ms")
    for i in range(4):
        ax.plot(time, wb[:, :, i].mean(axis=1), lw=0.6, label=f"rotor {i + 1} (50 ms mean)")
    ax.axhline(L.ROTOR_LIMIT, color="k", ls="--", lw=1, label="limit 2618 rad/s")
    ax.axhline(2272.8, color="0.5", ls=":", lw=1, label="hover 2272.8 rad/s")
    ax.set_title(label)
    ax.set_ylim(1500, 2700)
    if col == 0:
        ax.set_ylabel("rotor speed (rad/s)")
    ax = axes[1][col]
    sat = t["saturated"][: n * BIN].reshape(n, BIN).mean(axis=1)
    ax.plot(time, 100 * sat, color=colour, lw=0.8)
    ax.set_ylim(0, 100)
    ax.set_xlabel("time (s)")
    if col == 0:
        ax.set_ylabel("steps with a clamped\nrotor command (%)")
handles, names = axes[0][0].get_legend_handles_labels()
fig.legend(handles, names, loc="lower center", bbox_to_anchor=(0.5, 0.02), ncol=len(handles),
           frameon=False, fontsize=7.5)
fig.suptitle("Rotor speeds against the 2618 rad/s limit (take-off from the ground at t = 0)")
L.footer(fig, foot)
fig.tight_layout(rect=(0, 0.06, 1, 1))
L.save(fig, f"{out}/rotors.png")

# The metric table.
_, metrics = L.read_table(f"{out}/metrics.csv")
rows = [[L.set_label(r["gains"]), L.status_text(r), L.mm(r["rms_position_error_m"]),
         L.mm(r["max_position_error_m"]), L.mm(r["rms_error_x_m"]), L.mm(r["rms_error_y_m"]),
         L.mm(r["rms_error_z_m"]), L.sig(57.29577951308232 * r["rms_yaw_error_rad"], 3),
         L.pct(r["saturation_fraction"]), L.sig(r["peak_rotor_speed_rad_s"], 5),
         L.sig(r["chattering"], 3), f"{r['commanded_tilt_p99_deg']:.1f} / {r['commanded_tilt_max_deg']:.1f}",
         L.sig(r["cost"], 3)] for r in metrics]
table = L.md_table(["gain set", "status", "RMS error (mm)", "max error (mm)", "RMS x (mm)",
                    "RMS y (mm)", "RMS z (mm)", "RMS yaw (deg)", "clamped steps (%)",
                    "peak rotor speed (rad/s)", "chattering (rad/s²)",
                    "commanded tilt p99 / max (deg)", "cost"], rows, "ll" + "r" * 11)
pub, tuned = metrics[0], metrics[1]  # In the order of the sets.
lines = [
    f"- The published set lags the reference by up to {L.mm(pub['max_position_error_m'])} mm "
    f"(RMS {L.mm(pub['rms_position_error_m'])} mm) and has a rotor command clamped in "
    f"{L.pct(pub['saturation_fraction'])} % of the control steps; the default tune's maximum "
    f"error is {L.mm(tuned['max_position_error_m'])} mm (RMS {L.mm(tuned['rms_position_error_m'])} mm) "
    f"with {L.pct(tuned['saturation_fraction'])} % clamped steps.",
]
summary = table + "\n" + "\n".join(lines) + "\n"
L.write_text(f"{out}/summary.md", summary)
print(summary)

# The numbers the README's prose quotes.
DEG = 57.29577951308232
values = {}
for s, r in zip(sets, metrics):
    t = traces[s]
    key = L.SET_KEYS.get(s, s)
    flying = t["time_s"] > 5.0  # After the climb.
    # The x legs: 5-20 s and 35-50 s.
    x_legs = ((t["time_s"] > 5) & (t["time_s"] < 20)) | ((t["time_s"] > 35) & (t["time_s"] < 50))
    # How far apart the rotor speeds get during the climb (t = 2-5 s), where the path is straight up.
    climb = (t["time_s"] > 2) & (t["time_s"] < 5)
    w_climb = np.stack([t[f"w{i}_rad_s"][climb] for i in range(1, 5)])
    climb_spread = w_climb.max() - w_climb.min()
    values.update({
        f"{key}_max_err": L.sig(100 * r["max_position_error_m"], 2) + " cm",
        f"{key}_rms": L.sig(1000 * r["rms_position_error_m"], 3) + " mm",
        f"{key}_rms_z": L.sig(1000 * r["rms_error_z_m"], 2) + " mm",
        f"{key}_clamped": L.sig(100 * r["saturation_fraction"], 2) + " %",
        f"{key}_clamped_x_legs": f"{100 * t['saturated'][x_legs].mean():.0f} %",
        f"{key}_desired_tilt_p99": f"{r['commanded_tilt_p99_deg']:.0f}°",
        f"{key}_desired_tilt": f"{DEG * t['tilt_des_rad'][flying].max():.0f}°",
        f"{key}_desired_tilt_median": f"{DEG * np.median(t['tilt_des_rad'][flying]):.0f}°",
        f"{key}_over_40": L.sig(100 * np.mean(t["tilt_des_rad"] > np.radians(40)), 2) + " %",
        f"{key}_actual_tilt": f"{DEG * t['tilt_rad'][flying].max():.0f}°",
        f"{key}_max_yaw": f"{DEG * np.abs(t['yaw_rad']).max():.0f}°",
        f"{key}_rms_yaw": f"{DEG * r['rms_yaw_error_rad']:.1f}°",
        f"{key}_peak_rotor": f"{r['peak_rotor_speed_rad_s']:.0f} rad/s",
        f"{key}_chatter": L.sig(r["chattering"], 2) + " rad/s²",
        f"{key}_climb_spread": f"{climb_spread:.0f} rad/s",
    })
    for g in ("kp", "kd", "k1", "k2", "lambda2", "b1", "b2"):
        values[f"{key}_{g}"] = L.sig(r[f"gain_{g}"], 3)
L.write_values(out, values)
