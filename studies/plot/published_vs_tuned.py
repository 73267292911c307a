"""Study 1: the metric tables and a figure of every gain set on every plant.

usage: published_vs_tuned.py RESULTS_DIR
"""
import sys

import numpy as np

import studylib as L

out = sys.argv[1]
_, nominal = L.read_table(f"{out}/nominal_plants.csv")
_, mean = L.read_table(f"{out}/training_mean.csv")
_, worst = L.read_table(f"{out}/training_worst.csv")
_, training = L.read_table(f"{out}/training_flights.csv")
_, held_out = L.read_table(f"{out}/held_out_flights.csv")
sets = [r["gains"] for r in nominal if r["plant"] == "design"]
by = {(r["gains"], r["plant"]): r for r in nominal}
by_mean = {r["gains"]: r for r in mean}
by_worst = {r["gains"]: r for r in worst}
HOVER = 2272.8  # rad/s on the controller's model.


def hover_of(r):
    """The rotor speed a flight's plant needs to hover."""
    return HOVER * (r["scenario_mass_scale"] / r["scenario_thrust_coefficient_scale"]) ** 0.5

PERFORMANCE = ["cost_tracking", "cost_heading", "cost_saturation", "cost_chattering"]


def flights_of(rows):
    """{set: [flight of plant 0, 1, ...]}."""
    out = {s: [] for s in sets}
    for r in sorted(rows, key=lambda r: r["scenario"]):
        out[r["gains"]].append(r)
    return out


# The validation stream starts with the two nominal plants (training plants 0 and 1); the
# held-out plants are its perturbed ones, those of every tune's validation.csv.
train = flights_of(training)
held = flights_of([r for r in held_out if r["scenario_kind"] == "perturbed"])


def ok(r):
    return r["status"] == "ok"


def violates(r):
    """A flown flight that breaks the commanded-tilt constraint (priced by cost_constraint)."""
    return ok(r) and r["cost_constraint"] > 0


def median(values):
    return float(np.median(values)) if len(values) else float("nan")


def flown_rms(flights):
    return [r["rms_position_error_m"] for r in flights if ok(r)]


def tilt(r):
    return f"{r['commanded_tilt_p99_deg']:.0f} / {r['commanded_tilt_max_deg']:.0f}"


def flown(r, text):
    return text if ok(r) else f"**{L.status_text(r)}**"


def lower_share(s, flights):
    """The share of the plants both fly on which set s tracks better than the published set."""
    both = [(a, b) for a, b in zip(flights[s], flights["published"]) if ok(a) and ok(b)]
    if not both:
        return float("nan"), 0
    return sum(a["rms_position_error_m"] < b["rms_position_error_m"] for a, b in both) / len(both), len(both)


def plants_note(flights):
    n = len(flights[sets[0]])
    return n, (lambda s: f"{sum(ok(r) for r in flights[s])} of {n}")


# Table 1: the design model and the nominal CrazyS plant.
rows = []
for s in sets:
    d, c = by[(s, "design")], by[(s, "crazys")]
    rows.append([L.set_label(s), flown(d, L.mm(d["rms_position_error_m"])),
                 flown(c, L.mm(c["rms_position_error_m"])), L.mm(c["rms_error_z_m"]),
                 L.pct(c["saturation_fraction"]), L.sig(c["chattering"], 3), tilt(c),
                 "**yes**" if violates(c) else "no", L.sig(c["cost"], 3)])
nominal_table = L.md_table(
    ["gain set", "design: RMS error (mm)", "CrazyS: RMS error (mm)", "RMS z (mm)",
     "clamped steps (%)", "chattering (rad/s²)", "commanded tilt p99 / max (deg)",
     "violates the tilt constraint", "cost"], rows)

# Table 2: the 8 training plants and the 16 held-out plants.
n_train, train_flown = plants_note(train)
n_held, held_flown = plants_note(held)
rows = []
for s in sets:
    share, both = lower_share(s, held)
    rows.append([
        L.set_label(s), train_flown(s), str(sum(violates(r) for r in train[s])),
        L.mm(median(flown_rms(train[s]))) if flown_rms(train[s]) else "–",
        L.sig(by_mean[s]["cost"], 3), L.sig(by_worst[s]["cost"], 3),
        held_flown(s), str(sum(violates(r) for r in held[s])),
        L.mm(median(flown_rms(held[s]))) if flown_rms(held[s]) else "–",
        L.pct(median([r["saturation_fraction"] for r in held[s] if ok(r)])) if flown_rms(held[s]) else "–",
        "–" if s == "published" or not both else f"{100 * share:.0f} % of {both}",
    ])
plants_table = L.md_table(
    ["gain set", f"{n_train} training plants: flown", "flown but over the tilt limit",
     "median RMS error of those flown (mm)", "mean cost", "worst cost",
     f"{n_held} held-out plants: flown", "flown but over the tilt limit",
     "median RMS error of those flown (mm)", "median clamped steps (%)",
     "tracks better than the published set on"], rows)


def plant_rows(flights):
    rows = []
    for r in flights[sets[0]]:
        hover = hover_of(r)
        rows.append([str(r["scenario"]), r["scenario_kind"].replace("_", " "),
                     L.sig(r["scenario_mass_scale"], 3), L.sig(r["scenario_inertia_scale"], 3),
                     L.sig(r["scenario_thrust_coefficient_scale"], 3),
                     L.sig(r["scenario_moment_coefficient_scale"], 3),
                     L.sig(r["scenario_motor_time_constant_scale"], 3),
                     str(r["scenario_control_delay"]), "yes" if r["scenario_noise_position_m"] > 0 else "no",
                     f"{hover:.0f}"])
    return L.md_table(["plant", "kind", "mass ×", "inertia ×", "kF ×", "kM ×", "motor lag ×",
                       "control delay (steps)", "sensor noise", "hover speed (rad/s)"], rows,
                      "ll" + "r" * 8)


# Figure: cost terms on the nominal plant; design vs CrazyS; each set on each training and
# held-out plant.
fig = L.plt.figure(figsize=(17, 10.5))
grid = fig.add_gridspec(2, 3, width_ratios=[1, 1, 1.9], height_ratios=[1, 1])
y = np.arange(len(sets))
ax = fig.add_subplot(grid[0, 0])
left = np.zeros(len(sets))
for term, name, colour in zip(PERFORMANCE, ["tracking", "heading", "saturation", "chattering"],
                              ["#1f77b4", "#ff7f0e", "#d62728", "#7f7f7f"]):
    v = np.array([by[(s, "crazys")][term] for s in sets])
    ax.barh(y, v, left=left, color=colour, label=name)
    left += v
for i, s in enumerate(sets):
    c = by[(s, "crazys")]
    note = " + tilt constraint" if violates(c) else ""
    ax.text(left[i] + 0.05, i, f"{left[i]:.2f}{note}", va="center", fontsize=7.5,
            color="#8b0000" if note else "black")
ax.set_yticks(y, [L.set_label(s) for s in sets])
ax.invert_yaxis()
ax.set_xlim(0, max(left) * 1.9)
ax.set_xlabel("performance cost on the nominal CrazyS plant, by term")
ax.set_title("nominal CrazyS plant (noise-free)")
ax.legend(loc="lower right", fontsize=7)

ax = fig.add_subplot(grid[1, 0])
width = 0.38
for k, (plant, label, colour) in enumerate((("design", "design model", "#bcbd22"),
                                           ("crazys", "CrazyS", "#17becf"))):
    vals = [1000 * by[(s, plant)]["rms_position_error_m"] for s in sets]
    ax.barh(y + (k - 0.5) * width, vals, height=width, color=colour, label=label)
    for i, s in enumerate(sets):
        r = by[(s, plant)]
        if not ok(r):
            ax.text(vals[i] * 1.15, y[i] + (k - 0.5) * width,
                    f"{r['failure_reason']} {r['failure_time_s']:.1f} s", va="center",
                    fontsize=6.5, color="#8b0000")
ax.set_xscale("log")
ax.set_xlim(0.05, 3e4)
ax.set_yticks(y, [L.set_label(s) for s in sets])
ax.invert_yaxis()
ax.set_xlabel("RMS position error (mm, log; over the flown part)")
ax.set_title("design model vs CrazyS")
ax.legend(loc="lower right", fontsize=7)

ax = fig.add_subplot(grid[0, 1])
for s in sets:
    c = by[(s, "crazys")]
    ax.plot(c["commanded_tilt_p99_deg"], 1000 * c["rms_position_error_m"], "o", ms=7,
            color=L.set_colour(s), label=L.set_label(s))
    ax.plot(c["commanded_tilt_max_deg"], 1000 * c["rms_position_error_m"], "x", ms=6,
            color=L.set_colour(s))
ax.axvline(40, color="k", ls="--", lw=0.8)
ax.axvline(60, color="k", ls=":", lw=0.8)
ax.set_xlabel("commanded tilt on the nominal plant (deg; o: 99th percentile,\n"
              "x: maximum; dashed: p99 limit 40, dotted: peak limit 60)")
ax.set_ylabel("RMS position error (mm)")
ax.set_title("the commanded-tilt constraint")
ax.legend(fontsize=6.5, loc="upper right")

# One colour scale for both maps: log10 of the RMS error from the least flown to 1 m.
all_flown = [1000 * r["rms_position_error_m"] for f in (train, held) for s in sets for r in f[s] if ok(r)]
vmin, vmax = np.log10(max(min(all_flown), 1.0)), np.log10(1000.0)


def heat(ax, flights, title):
    n = len(flights[sets[0]])
    rms = np.array([[1000 * r["rms_position_error_m"] for r in flights[s]] for s in sets])
    failed = np.array([[not ok(r) for r in flights[s]] for s in sets])
    shown = np.where(failed, np.nan, rms)
    image = ax.imshow(np.log10(shown), cmap="viridis_r", aspect="auto", vmin=vmin, vmax=vmax)
    for i, s in enumerate(sets):
        for j, r in enumerate(flights[s]):
            if failed[i, j]:
                ax.add_patch(L.plt.Rectangle((j - 0.5, i - 0.5), 1, 1, color="#f4a6a6"))
                ax.text(j, i, f"{r['failure_reason'].replace('_', ' ')}\n{r['failure_time_s']:.1f} s",
                        ha="center", va="center", fontsize=5.5, color="#8b0000")
                continue
            dark = (np.log10(rms[i, j]) - vmin) / (vmax - vmin) > 0.45
            ax.text(j, i, f"{rms[i, j]:.0f}\n{r['commanded_tilt_p99_deg']:.0f}°", ha="center",
                    va="center", fontsize=6, color="white" if dark else "black")
            if violates(r):
                ax.add_patch(L.plt.Rectangle((j - 0.45, i - 0.45), 0.9, 0.9, fill=False,
                                             ec="#d62728", lw=1.6))
    labels = []
    for r in flights[sets[0]]:
        hover = hover_of(r)
        kind = {"nominal": "nom.", "nominal_with_sensor_noise": "+noise"}.get(r["scenario_kind"], "")
        labels.append(f"{r['scenario']} {kind}\nm×{r['scenario_mass_scale']:.2f}\n"
                      f"kF×{r['scenario_thrust_coefficient_scale']:.2f}\n"
                      f"d {r['scenario_control_delay']}\n{hover:.0f}")
    ax.set_xticks(range(n), labels, fontsize=5.5)
    ax.set_yticks(range(len(sets)), [f"{L.set_label(s)}: {sum(ok(r) for r in flights[s])}/{n}"
                                     for s in sets], fontsize=7.5)
    ax.grid(False)
    ax.set_title(title, fontsize=9)
    fig.colorbar(image, ax=ax, fraction=0.025, pad=0.01, label="log10 RMS error (mm)")


note = ("cells: RMS error (mm) and commanded tilt p99; red frame: over the tilt limit;\n"
        "below: plant, mass ×, kF ×, control delay (steps), hover speed (rad/s)")
heat(fig.add_subplot(grid[0, 2]), train, f"the default tune's {len(train[sets[0]])} training "
     "plants (left: flown / plants; cells as below)")
heat(fig.add_subplot(grid[1, 1:]), held, f"{len(held[sets[0]])} held-out plants (validation "
     f"stream; left: flown / plants); {note}")
fig.suptitle("Published, public and tuned gain sets on the design model, the nominal CrazyS "
             "plant, the training plants and held-out plants")
L.footer(fig, "regenerate: studies/published_vs_tuned.sh")
fig.subplots_adjust(left=0.1, right=0.97, top=0.92, bottom=0.08, wspace=0.45, hspace=0.45)
L.save(fig, f"{out}/sets.png")

# Findings in numbers.
design_failed = [L.set_label(s) for s in sets if not ok(by[(s, "design")])]
design_flown = [f"{L.set_label(s)} ({L.mm(by[(s, 'design')]['rms_position_error_m'])} mm)"
                for s in sets if ok(by[(s, "design")])]
lines = [f"- On the design model {L.names(design_failed) or 'no set'} fail; "
         f"{L.names(design_flown) or 'none'} fly it."]
summary = "\n".join([
    "On the design model and the nominal CrazyS plant (noise-free odometry, as the seed flew it; "
    "commanded tilt: the constraint allows a 99th percentile up to 40° and a maximum under 60°):",
    "", nominal_table,
    f"On the default tune's {n_train} training plants (`--scenarios {n_train}`) and on {n_held} "
    f"held-out plants (`--scenarios {n_held + 2} --scenario-stream validation`, without its "
    "first two plants, the nominal ones):", "", plants_table,
    f"The {n_train} training plants (hover speed = 2272.8 rad/s × sqrt(mass × / kF ×), against the "
    "2618 rad/s limit):", "", plant_rows(train),
    f"The {n_held} held-out plants:", "", plant_rows(held), *lines]) + "\n"
L.write_text(f"{out}/summary.md", summary)
print(summary)

# The numbers the README's prose quotes.
public = ["public_95_6", "public_100_5", "public_90_10"]
crazys = {s: by[(s, "crazys")] for s in sets}
values = {"train_plants": str(n_train), "held_plants": str(n_held)}
for s in sets:
    c = crazys[s]
    k = L.SET_KEYS.get(s, s)
    share, both = lower_share(s, held)
    tshare, tboth = lower_share(s, train)
    values.update({
        f"{k}_rms": L.sig(1000 * c["rms_position_error_m"], 3) + " mm",
        f"{k}_z": L.sig(1000 * c["rms_error_z_m"], 2) + " mm",
        f"{k}_clamped": L.sig(100 * c["saturation_fraction"], 2) + " %",
        f"{k}_chatter": L.sig(c["chattering"], 2) + " rad/s²",
        f"{k}_tilt": f"{c['commanded_tilt_p99_deg']:.0f}° (99th percentile) and {c['commanded_tilt_max_deg']:.0f}° (maximum)",
        f"{k}_tilt_p99": f"{c['commanded_tilt_p99_deg']:.0f}°",
        f"{k}_tilt_max": f"{c['commanded_tilt_max_deg']:.0f}°",
        f"{k}_cost": f"{c['cost']:.2f}",
        f"{k}_yaw": f"{np.degrees(c['rms_yaw_error_rad']):.1f}°",
        f"{k}_terms": ", ".join(f"{name} {c[term]:.2f}" for name, term in
                                zip(["tracking", "heading", "saturation", "chattering"], PERFORMANCE)),
        f"{k}_noisy_over": L.sig(100 * train[s][1]["commanded_tilt_over_limit_fraction"], 2) + " %",
        f"{k}_train_failures": L.names(f"{r['scenario']} ({L.status_text(r)})"
                                       for r in train[s] if not ok(r)) or "none",
        f"{k}_held_tilt_p99": L.span([r["commanded_tilt_p99_deg"] for r in held[s] if violates(r)],
                                     lambda v: f"{v:.0f}", "°") if any(map(violates, held[s])) else "–",
        f"{k}_design": L.mm(by[(s, "design")]["rms_position_error_m"]) + " mm" if ok(by[(s, "design")])
        else L.status_text(by[(s, "design")]),
        f"{k}_train_flown": train_flown(s),
        f"{k}_train_violating": str(sum(violates(r) for r in train[s])),
        f"{k}_train_rms": L.mm(median(flown_rms(train[s]))) + " mm" if flown_rms(train[s]) else "–",
        f"{k}_train_better": f"{100 * tshare:.0f} %" if tboth else "–",
        f"{k}_mean_cost": L.sig(by_mean[s]["cost"], 3),
        f"{k}_worst_cost": L.sig(by_worst[s]["cost"], 3),
        f"{k}_held_flown": held_flown(s),
        f"{k}_held_violating": str(sum(violates(r) for r in held[s])),
        f"{k}_held_rms": L.mm(median(flown_rms(held[s]))) + " mm" if flown_rms(held[s]) else "–",
        f"{k}_held_sat": (L.sig(100 * median([r["saturation_fraction"] for r in held[s] if ok(r)]), 2)
                          + " %") if flown_rms(held[s]) else "–",
        f"{k}_held_better": f"{100 * share:.0f} % of the {both}" if both else "–",
    })
    if s != "published":
        pub = crazys["published"]
        values[f"{k}_rms_ratio"] = f"{c['rms_position_error_m'] / pub['rms_position_error_m']:.2f}"
        values[f"{k}_chatter_factor"] = f"{c['chattering'] / pub['chattering']:.1f}"
values["train_max_hover"] = f"{max(hover_of(r) for r in train['published']):.0f} rad/s"
over = [hover_of(r) for r in held["default_tune"] if violates(r)]
within = [hover_of(r) for r in held["default_tune"] if ok(r) and not violates(r)]
values["def_held_violating_hover"] = f"{min(over):.0f}–{max(over):.0f} rad/s" if over else "–"
values["def_held_within_hover"] = f"{min(within):.0f}–{max(within):.0f} rad/s" if within else "–"
values["public_rms"] = L.span([1000 * crazys[s]["rms_position_error_m"] for s in public], unit=" mm")
values["public_clamped"] = L.span([100 * crazys[s]["saturation_fraction"] for s in public], unit=" %")
values["public_tilt_p99"] = L.span([crazys[s]["commanded_tilt_p99_deg"] for s in public],
                                   lambda v: f"{v:.0f}", "°")
values["public_violating"] = L.names(f"`{s}`" for s in public if violates(crazys[s])) or "none"
values["design_ok"] = L.names(design_flown) or "no set"
values["design_failed"] = str(len(design_failed))
L.write_values(out, values)
