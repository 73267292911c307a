"""Study 3: chattering and tracking error against the boundary-layer widths.

usage: boundary_layer.py RESULTS_DIR
"""
import sys

import numpy as np

import studylib as L

out = sys.argv[1]
axes_def = [("roll_pitch", "b2+b3", "roll/pitch layer b2 = b3", "gain_b2"),
            ("z", "b1", "z layer b1", "gain_b1")]
tables = {}
for name, column, _, _ in axes_def:
    for noise in ("", "_noise_free"):
        _, rows = L.read_table(f"{out}/b_{name}{noise}.csv")
        tables[(name, noise)] = rows
sets = list(dict.fromkeys(r["gains"] for r in tables[("z", "")]))
# Each set's own widths: b1 from the roll/pitch sweep's rows, b2 from the z sweep's.
own = {}
for s in sets:
    own[(s, "z")] = next(r["gain_b1"] for r in tables[("roll_pitch", "")] if r["gains"] == s)
    own[(s, "roll_pitch")] = next(r["gain_b2"] for r in tables[("z", "")] if r["gains"] == s)

fig, axes = L.plt.subplots(3, 2, figsize=(11, 9), sharex="col")
metrics = [("chattering", "chattering (rad/s², log)", 1.0, True),
           ("rms_position_error_m", "RMS 3-D position error (mm)", 1000.0, False),
           ("cost", "cost J", 1.0, False)]
for col, (name, column, title, _) in enumerate(axes_def):
    for row, (metric, ylabel, scale, logy) in enumerate(metrics):
        ax = axes[row][col]
        for k, s in enumerate(sets):
            for j, (noise, style, note) in enumerate((("", "-", "with sensor noise"),
                                                      ("_noise_free", ":", "noise-free"))):
                rows = [r for r in tables[(name, noise)] if r["gains"] == s]
                x = np.array([r[column] for r in rows])
                v = np.array([scale * r[metric] for r in rows])
                ok = np.array([r["status"] == "ok" for r in rows])
                ax.plot(x[ok], v[ok], style, marker="o", ms=3, color=L.set_colour(s),
                        label=f"{L.set_label(s)}, {note}")
                L.mark_failures(ax, x[~ok], L.set_colour(s), 2 * k + j, "x" if j == 0 else "+")
        for s in sets:
            ax.axvline(own[(s, name)], color=L.set_colour(s), lw=0.8, ls="--", alpha=0.7)
        ax.set_xscale("log")
        if logy:
            ax.set_yscale("log")
        if metric == "cost":  # Up to three times the lowest cost: penalised flights go off the top.
            lowest = min(r["cost"] for rows in tables.values() for r in rows if r["status"] == "ok")
            ax.set_ylim(0, 3 * lowest)
        if col == 0:
            ax.set_ylabel(ylabel)
        if row == 0:
            ax.set_title(f"sweeping the {title}")
        if row == 2:
            ax.set_xlabel(f"{title} (log; dashed: each set's own value)")
handles, names = axes[0][0].get_legend_handles_labels()
fig.legend(handles, names, loc="lower center", bbox_to_anchor=(0.5, 0.02), ncol=4, frameon=False)
fig.suptitle("Boundary layer: chattering against tracking (along the top edge: x = failed with noise, + = failed noise-free)")
L.footer(fig, "regenerate: studies/boundary_layer.sh")
fig.tight_layout(rect=(0, 0.06, 1, 1))
L.save(fig, f"{out}/boundary_layer.png")

# Table: the decades, per set, both noise settings.
show = [0.01, 0.1, 1.0, 10.0, 100.0]


def at(rows, column, s, b):
    return min((r for r in rows if r["gains"] == s), key=lambda r: abs(np.log(r[column] / b)))


def cell(r):
    if r["status"] != "ok":
        return f"**{r['failure_reason']} at {r['failure_time_s']:.1f} s**"
    return f"{L.sig(r['chattering'], 2)} / {L.mm(r['rms_position_error_m'])}"


summary_rows = []
for name, column, title, _ in axes_def:
    for s in sets:
        for noise, note in (("", "sensor noise"), ("_noise_free", "noise-free")):
            summary_rows.append([title, L.set_label(s), note] +
                                [cell(at(tables[(name, noise)], column, s, b)) for b in show])
table = L.md_table(["layer", "gain set", "odometry"] + [f"b = {L.sig(b, 2)}" for b in show],
                   summary_rows, "lll" + "r" * len(show))


def describe(rows, column, s):
    rs = [r for r in rows if r["gains"] == s]
    ok = [r for r in rs if r["status"] == "ok"]
    if len(ok) == len(rs):
        flies = "every width from 0.01 to 100 flies"
    elif ok:
        flies = (f"flies for b from {L.sig(min(r[column] for r in ok), 2)} to "
                 f"{L.sig(max(r[column] for r in ok), 2)}")
    else:
        flies = "no width flies"
    best = min(ok, key=lambda r: r["rms_position_error_m"]) if ok else None
    least = min(ok, key=lambda r: r["cost"]) if ok else None
    text = flies
    if best:
        text += (f"; least RMS error {L.mm(best['rms_position_error_m'])} mm at b = "
                 f"{L.sig(best[column], 2)}, lowest cost {least['cost']:.3g} at b = {L.sig(least[column], 2)}")
    return text


lines = []
for name, column, title, _ in axes_def:
    for s in sets:
        lines.append(f"- {title}, {L.set_label(s)}: with noise {describe(tables[(name, '')], column, s)}; "
                     f"noise-free {describe(tables[(name, '_noise_free')], column, s)}.")
summary = ("Each cell: chattering (rad/s²) / RMS position error (mm); **bold**: the flight failed.\n\n"
           + table + "\n" + "\n".join(lines) + "\n")
L.write_text(f"{out}/summary.md", summary)
print(summary)

# The numbers the README's prose quotes.
rp, rp_clean = tables[("roll_pitch", "")], tables[("roll_pitch", "_noise_free")]
z, z_clean = tables[("z", "")], tables[("z", "_noise_free")]


def ok_at(rows, column, s, b):
    r = at(rows, column, s, b)
    return r if r["status"] == "ok" else None


def lowest_cost_b(rows, column, s):
    ok = [r for r in rows if r["gains"] == s and r["status"] == "ok"]
    return L.sig(min(ok, key=lambda r: r["cost"])[column], 2) if ok else "–"


def flying_widths(rows, column, s):
    """The narrowest and widest layer the set flies with, as text ("–" if none)."""
    ok = [r[column] for r in rows if r["gains"] == s and r["status"] == "ok"]
    return (L.sig(min(ok), 2), L.sig(max(ok), 2)) if ok else ("–", "–")


def within_widths(rows, column, s):
    """The narrowest and widest layer with which the set flies within the commanded-tilt
    constraint, as "a–b" ("–" if none)."""
    ok = [r[column] for r in rows if r["gains"] == s and r["status"] == "ok"
          and r["cost_constraint"] == 0]
    return f"{L.sig(min(ok), 2)}–{L.sig(max(ok), 2)}" if ok else "–"


def chatter(rows, column, s, b):
    return at(rows, column, s, b)["chattering"]


pub = "published"
TUNE = "default_tune"
tune_rp_narrowest, _ = flying_widths(rp, "b2+b3", TUNE)
pub_z_narrowest, _ = flying_widths(z, "b1", pub)
rad_s2 = " rad/s²"
L.write_values(out, {
    "pub_clean_chatter_b1": L.sig(chatter(rp_clean, "b2+b3", pub, 1.0), 2) + rad_s2,
    "pub_clean_switching": L.sig(chatter(rp_clean, "b2+b3", pub, 0.01), 2) + rad_s2,
    "pub_noise_factor_b1": f"{chatter(rp, 'b2+b3', pub, 1.0) / chatter(rp_clean, 'b2+b3', pub, 1.0):.0f}",
    "pub_fall_factor": f"{chatter(rp, 'b2+b3', pub, 0.01) / chatter(rp, 'b2+b3', pub, 1.0):.0f}",
    "pub_chatter_b100": L.sig(chatter(rp, "b2+b3", pub, 100.0), 2) + rad_s2,
    "pub_rms_b1": L.mm(at(rp, "b2+b3", pub, 1.0)["rms_position_error_m"]) + " mm",
    "pub_rms_b10": L.mm(at(rp, "b2+b3", pub, 10.0)["rms_position_error_m"]) + " mm",
    "pub_rms_b100": L.mm(at(rp, "b2+b3", pub, 100.0)["rms_position_error_m"]) + " mm",
    "pub_z_rms_b1": L.mm(at(z, "b1", pub, 1.0)["rms_position_error_m"]) + " mm",
    "pub_z_rms_b10": L.mm(at(z, "b1", pub, 10.0)["rms_position_error_m"]) + " mm",
    "pub_z_rms_b100": L.mm(at(z, "b1", pub, 100.0)["rms_position_error_m"]) + " mm",
    "pub_z_narrowest": pub_z_narrowest,
    "best_b_rp_pub": lowest_cost_b(rp, "b2+b3", pub),
    "best_b_z_pub": lowest_cost_b(z, "b1", pub),
    "best_b_rp_tune": lowest_cost_b(rp, "b2+b3", TUNE),
    "best_b_rp_tune_clean": lowest_cost_b(rp_clean, "b2+b3", TUNE),
    "best_b_z_tune": lowest_cost_b(z, "b1", TUNE),
    "tune_b2": L.sig(own[(TUNE, "roll_pitch")], 2),
    "tune_b1": L.sig(own[(TUNE, "z")], 2),
    "tune_rp_narrowest": tune_rp_narrowest,
    "tune_rp_widths_clean": "{}–{}".format(*flying_widths(rp_clean, "b2+b3", TUNE)),
    "tune_z_widths": "{}–{}".format(*flying_widths(z, "b1", TUNE)),
    "tune_z_widths_clean": "{}–{}".format(*flying_widths(z_clean, "b1", TUNE)),
    "pub_rp_widths": "{}–{}".format(*flying_widths(rp, "b2+b3", pub)),
    "pub_z_widths_clean": "{}–{}".format(*flying_widths(z_clean, "b1", pub)),
    "tune_chatter_own": L.sig(chatter(rp, "b2+b3", TUNE, own[(TUNE, "roll_pitch")]), 2) + rad_s2,
    "tune_clean_chatter_own": L.sig(chatter(rp_clean, "b2+b3", TUNE, own[(TUNE, "roll_pitch")]), 2)
    + rad_s2,
    "tune_rms_own": L.mm(at(rp, "b2+b3", TUNE, own[(TUNE, "roll_pitch")])["rms_position_error_m"])
    + " mm",
    "tune_clean_rms_own": L.mm(at(rp_clean, "b2+b3", TUNE, own[(TUNE, "roll_pitch")])
                               ["rms_position_error_m"]) + " mm",
    "pub_chatter_b1": L.sig(chatter(rp, "b2+b3", pub, 1.0), 2) + rad_s2,
    "pub_rp_within": within_widths(rp, "b2+b3", pub),
    "pub_rp_within_clean": within_widths(rp_clean, "b2+b3", pub),
    "tune_rp_within": within_widths(rp, "b2+b3", TUNE),
    "tune_rp_within_clean": within_widths(rp_clean, "b2+b3", TUNE),
    "pub_z_within": within_widths(z, "b1", pub),
    "tune_z_within": within_widths(z, "b1", TUNE),
    "tune_clean_least_rms": L.mm(min((r for r in rp_clean if r["gains"] == TUNE and r["status"] == "ok"),
                                     key=lambda r: r["rms_position_error_m"])["rms_position_error_m"]) + " mm",
})
