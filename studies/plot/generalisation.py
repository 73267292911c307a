"""Study 7: held-out validation against the number of training plants, and the trade of tracking
against saturation and chattering along a family of tunes.

usage: generalisation.py SCRATCH_DIR RESULTS_DIR CANDIDATES DEFAULT_SUMMARY
  SCRATCH_DIR/{constrained,unconstrained}_<N>/  tunes on N training plants
  SCRATCH_DIR/family_<weight>/                  the default tune with --weight-tracking <weight>
                                                at CANDIDATES evaluations
  DEFAULT_SUMMARY                               the default tune's summary.json
"""
import glob
import json
import os
import sys

import studylib as L

scratch, out, candidates, default_summary = sys.argv[1:5]
REGENERATE = "regenerate: studies/generalisation.sh"
DEFAULT_WEIGHT = 8.0  # The default tune's tracking weight.


def summary(d):
    with open(f"{d}/summary.json") as f:
        return json.load(f)


def tune_dirs(pattern):
    """The tune folders matching `pattern` (not the logs beside them)."""
    return [d for d in glob.glob(pattern) if os.path.isdir(d)]


def held_out(d):
    """The validation rows of a tune, by gain set: only the perturbed (held-out) plants."""
    _, rows = L.read_table(f"{d}/validation.csv")
    by = {"best": [], "published": []}
    for r in rows:
        if r["scenario_kind"] == "perturbed":
            by[r["gains"]].append(r)
    return by


def median(values):
    values = sorted(values)
    n = len(values)
    if n == 0:
        return float("nan")
    return values[n // 2] if n % 2 else 0.5 * (values[n // 2 - 1] + values[n // 2])


# --- Training plants -------------------------------------------------------------------------
columns = ["training_plants", "constraints", "rollouts", "held_out_plants", "flown_best",
           "flown_published", "both_flown", "dominates_share", "rms_best_median_m",
           "rms_published_median_m", "rms_best_median_both_m", "rms_published_median_both_m",
           "saturation_best_median", "nominal_rms_m", "nominal_saturation",
           "nominal_chattering", "nominal_commanded_tilt_p99_deg",
           "nominal_commanded_tilt_max_deg", "over_tilt_limit_best"]
TILT_LIMIT, TILT_PEAK = 40.0, 60.0  # The default constraint's limits (deg).


def over_tilt(r):
    """A flown held-out flight whose command breaks the default constraint's limits (measured
    against 40 and 60 deg whatever limits its tune had)."""
    return r["status"] == "ok" and (r["commanded_tilt_p99_deg"] > TILT_LIMIT
                                    or r["commanded_tilt_max_deg"] >= TILT_PEAK)


rows = []
for kind in ("constrained", "unconstrained"):
    dirs = tune_dirs(f"{scratch}/{kind}_*")
    for d in sorted(dirs, key=lambda p: int(p.rsplit("_", 1)[1])):
        s, v = summary(d), summary(d)["validation"]
        sets = held_out(d)
        both = [(b, p) for b, p in zip(sets["best"], sets["published"])
                if b["status"] == "ok" and p["status"] == "ok"]
        nominal = v["nominal"]["best"]
        rows.append([s["scenarios"], kind == "constrained", s["rollouts"], v["plants"],
                     v["flown_best"], v["flown_published"], v["both_flown"], v["dominates_share"],
                     v["rms_best_median_m"], v["rms_published_median_m"],
                     median([b["rms_position_error_m"] for b, _ in both]),
                     median([p["rms_position_error_m"] for _, p in both]),
                     v["saturation_best_median"], nominal["rms_position_error_m"],
                     nominal["saturation_fraction"], nominal["chattering"],
                     nominal["commanded_tilt_p99_deg"], nominal["commanded_tilt_max_deg"],
                     sum(map(over_tilt, sets["best"]))])
L.write_csv(f"{out}/training_plants.csv", columns, rows,
            [REGENERATE, f"each tune: {candidates} evaluations of every training plant, "
             "validated on the held-out plants of its validation.csv (runs/studies/generalisation)"])
table = {c: [r[i] for r in rows] for i, c in enumerate(columns)}

# --- The family along the tracking weight ----------------------------------------------------
family = []
for d in tune_dirs(f"{scratch}/family_*"):
    weight = float(d.rsplit("_", 1)[1])
    n = summary(d)["validation"]["nominal"]["best"]
    family.append([weight, n["rms_position_error_m"], n["saturation_fraction"], n["chattering"],
                   n["commanded_tilt_p99_deg"], n["rms_error_z_m"]])
family.sort()
L.write_csv(f"{out}/family.csv", ["weight_tracking", "nominal_rms_m", "nominal_saturation",
                                  "nominal_chattering", "nominal_commanded_tilt_p99_deg",
                                  "nominal_rms_z_m"], family, [REGENERATE])
with open(default_summary) as f:
    default_run = json.load(f)
default = default_run["validation"]["nominal"]
published, tuned = default["published"], default["best"]

# --- Figures ---------------------------------------------------------------------------------
fig, axes = L.plt.subplots(1, 2, figsize=(11, 4.2))
for kind, style in (("constrained", "-o"), ("unconstrained", "--s")):
    idx = [i for i, c in enumerate(table["constraints"]) if c == (kind == "constrained")]
    n = [table["training_plants"][i] for i in idx]
    plants = [table["held_out_plants"][i] for i in idx]
    axes[0].plot(n, [100 * table["flown_best"][i] / plants[k] for k, i in enumerate(idx)], style,
                 color="#1f77b4", label=f"tuned, {kind}")
    axes[1].plot(n, [1e3 * table["rms_best_median_both_m"][i] for i in idx], style,
                 color="#1f77b4", label=f"tuned, {kind}")
    if kind == "constrained":
        axes[0].plot(n, [100 * table["flown_published"][i] / plants[k] for k, i in enumerate(idx)],
                     ":^", color=L.set_colour("published"), label=L.set_label("published"))
        axes[1].plot(n, [1e3 * table["rms_published_median_both_m"][i] for i in idx], ":^",
                     color=L.set_colour("published"), label=L.set_label("published"))
for ax in axes:
    ax.set_xscale("log", base=2)
    ax.set_xticks([1, 2, 4, 8, 16])
    ax.set_xticklabels(["1", "2", "4", "8", "16"])
    ax.set_xlabel("training plants")
axes[0].set_ylabel("held-out plants flown (%)")
axes[0].set_ylim(0, 105)
axes[1].set_ylabel("median RMS error on the held-out\nplants both sets fly (mm, log)")
axes[1].set_yscale("log")
axes[0].legend(loc="lower right")
axes[0].set_title(f"flown share of {table['held_out_plants'][0]} held-out plants")
axes[1].set_title("tracking on them")
fig.suptitle("Generalisation of the default tune against its training plants")
L.footer(fig, REGENERATE)
fig.tight_layout(rect=(0, 0.03, 1, 1))
L.save(fig, f"{out}/generalisation.png")

fig, axes = L.plt.subplots(1, 2, figsize=(11, 4.2))
for ax, column, label in ((axes[0], 2, "saturation (% of control steps)"),
                          (axes[1], 3, "chattering (rad/s^2, log)")):
    x = [100 * f[2] if column == 2 else f[3] for f in family]
    y = [1e3 * f[1] for f in family]
    ax.plot(x, y, "-o", color="#1f77b4",
            label=f"--weight-tracking W, {candidates} evaluations (W beside each point)")
    for f, xi, yi in zip(family, x, y):
        ax.annotate(L.sig(f[0], 2), (xi, yi), textcoords="offset points", xytext=(4, 4),
                    fontsize=7)
    key = "saturation_fraction" if column == 2 else "chattering"
    scale = 100 if column == 2 else 1
    ax.plot(scale * published[key], 1e3 * published["rms_position_error_m"], "^", ms=9,
            color=L.set_colour("published"), label=L.set_label("published"))
    ax.plot(scale * tuned[key], 1e3 * tuned["rms_position_error_m"], "*", ms=12,
            color="black", label=f"the default tune (W = {DEFAULT_WEIGHT:g}, "
            f"{default_run['evaluations']} evaluations)")
    ax.set_xlabel(label)
    ax.set_ylabel("RMS 3-D position error (mm, log)")
    ax.set_yscale("log")
    if column == 3:
        ax.set_xscale("log")
axes[0].legend(loc="best")
fig.suptitle("The nominal plant (noise-free, as the seed flew it): tracking against rotor use")
L.footer(fig, REGENERATE)
fig.tight_layout(rect=(0, 0.03, 1, 1))
L.save(fig, f"{out}/tradeoff.png")

# --- Summary ---------------------------------------------------------------------------------
md_rows = []
for r in rows:
    d = dict(zip(columns, r))
    md_rows.append([d["training_plants"], "on" if d["constraints"] else "off", d["rollouts"],
                    f"{d['flown_best']} / {d['flown_published']}",
                    f"{100 * d['dominates_share']:.0f} %" if d["both_flown"] else "-",
                    f"{L.mm(d['rms_best_median_both_m'])} / {L.mm(d['rms_published_median_both_m'])}",
                    str(d["over_tilt_limit_best"]),
                    L.mm(d["nominal_rms_m"]), L.pct(d["nominal_saturation"]),
                    L.sig(d["nominal_commanded_tilt_max_deg"], 3)])
text = L.md_table(["training plants", "tilt constraints", "rollouts",
                   "held-out flown (tuned / published)", "tuned tracks better on",
                   "median RMS where both fly (mm, tuned / published)",
                   "held-out flown with the command over 40° (p99) or 60°", "nominal RMS (mm)",
                   "nominal saturation (%)", "nominal commanded tilt max (deg)"], md_rows)
text += "\n" + L.md_table(["tracking weight", "nominal RMS (mm)", "saturation (%)",
                           "chattering (rad/s^2)", "commanded tilt p99 (deg)"],
                          [[L.sig(f[0], 2) + (" (the default's)" if f[0] == DEFAULT_WEIGHT else ""),
                            L.mm(f[1]), L.pct(f[2]), L.sig(f[3], 3), L.sig(f[4], 3)]
                           for f in family])
L.write_text(f"{out}/summary.md", text)
print(text)

values = {"candidates": candidates, "held_out": str(rows[0][3]) if rows else "0"}
for r in rows:
    d = dict(zip(columns, r))
    key = f"{'c' if d['constraints'] else 'u'}{d['training_plants']}"
    values[f"{key}_flown"] = str(d["flown_best"])
    values[f"{key}_flown_published"] = str(d["flown_published"])
    values[f"{key}_dominates"] = f"{100 * d['dominates_share']:.0f}" if d["both_flown"] else "-"
    values[f"{key}_nominal_rms_mm"] = L.mm(d["nominal_rms_m"])
    values[f"{key}_tilt_max"] = L.sig(d["nominal_commanded_tilt_max_deg"], 3)
    values[f"{key}_flown_share"] = f"{100 * d['flown_best'] / d['held_out_plants']:.0f} %"
    values[f"{key}_rms_both"] = L.mm(d["rms_best_median_both_m"]) + " mm"
    values[f"{key}_rms_published_both"] = L.mm(d["rms_published_median_both_m"]) + " mm"
    values[f"{key}_rms_held"] = L.mm(d["rms_best_median_m"]) + " mm"
    values[f"{key}_over_tilt"] = str(d["over_tilt_limit_best"])
    values[f"{key}_nominal_sat"] = L.pct(d["nominal_saturation"]) + " %"
at_clamp = [d["training_plants"] for d in (dict(zip(columns, r)) for r in rows)
            if not d["constraints"] and d["nominal_commanded_tilt_max_deg"] >= 89.0]
values["u_at_clamp"] = L.names(str(n) for n in at_clamp) or "none"
values["u_not_at_clamp"] = L.names(str(d["training_plants"]) for d in (dict(zip(columns, r)) for r in rows)
                                   if not d["constraints"] and d["training_plants"] not in at_clamp) or "none"
for f in family:
    key = "w" + f"{f[0]:g}".replace(".", "_")
    values[f"{key}_rms"] = L.mm(f[1]) + " mm"
    values[f"{key}_sat"] = L.pct(f[2]) + " %"
    values[f"{key}_chatter"] = L.sig(f[3], 3) + " rad/s²"
    values[f"{key}_tilt_p99"] = L.sig(f[4], 3) + "°"
values["def_nominal_rms"] = L.mm(tuned["rms_position_error_m"]) + " mm"
values["def_nominal_sat"] = L.pct(tuned["saturation_fraction"]) + " %"
values["def_nominal_chatter"] = L.sig(tuned["chattering"], 3) + " rad/s²"
values["family_budget"] = str(8 * int(candidates))
tight = [f for f in family if f[2] > 0.01]  # The tunes that clamp rotors: the tight basin.
values["tight_factor"] = L.span([published["rms_position_error_m"] / f[1] for f in tight],
                                lambda v: f"{v:.1f}") if tight else "–"
values["pub_nominal_rms"] = L.mm(published["rms_position_error_m"]) + " mm"
values["pub_nominal_sat"] = L.pct(published["saturation_fraction"]) + " %"
values["pub_nominal_chatter"] = L.sig(published["chattering"], 3) + " rad/s²"
L.write_values(out, values)
