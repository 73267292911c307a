"""Study 1: the metric table and a figure per gain set and plant.

usage: published_vs_tuned.py RESULTS_DIR
"""
import sys

import numpy as np

import studylib as L

out = sys.argv[1]
_, nominal = L.read_table(f"{out}/nominal_plants.csv")
_, mean = L.read_table(f"{out}/perturbed_mean.csv")
_, worst = L.read_table(f"{out}/perturbed_worst.csv")
_, flights = L.read_table(f"{out}/perturbed_flights.csv")
sets = [r["gains"] for r in nominal if r["plant"] == "design"]
by = {(r["gains"], r["plant"]): r for r in nominal}
by_mean = {r["gains"]: r for r in mean}
by_worst = {r["gains"]: r for r in worst}
by_flight = {(r["gains"], r["scenario"]): r for r in flights}
scenarios = sorted({r["scenario"] for r in flights})
HOVER = 2272.8  # rad/s on the controller's model.


def flown(r, text):
    return text if r["status"] == "ok" else f"**{L.status_text(r)}**"


rows = []
for s in sets:
    d, c, m, w = by[(s, "design")], by[(s, "crazys")], by_mean[s], by_worst[s]
    ok8 = [by_flight[(s, k)] for k in scenarios if by_flight[(s, k)]["status"] == "ok"]
    rows.append([
        L.set_label(s),
        flown(d, L.mm(d["rms_position_error_m"])),
        flown(c, L.mm(c["rms_position_error_m"])),
        L.mm(c["max_position_error_m"]),
        L.pct(c["saturation_fraction"]),
        L.sig(c["chattering"], 3),
        L.sig(c["cost"], 3),
        f"{len(ok8)} of {len(scenarios)}",
        L.mm(np.mean([r["rms_position_error_m"] for r in ok8])) if ok8 else "–",
        L.sig(m["cost"], 3),
        L.sig(w["cost"], 3),
    ])
table = L.md_table(
    ["gain set", "design: RMS error (mm)", "CrazyS: RMS error (mm)", "CrazyS: max error (mm)",
     "CrazyS: clamped steps (%)", "CrazyS: chattering (rad/s²)", "CrazyS: cost",
     "8 plants: flown", "8 plants: RMS error of those flown (mm)", "8 plants: mean cost",
     "8 plants: worst cost"], rows)

# The 8 plants, described.
plant_rows = []
for k in scenarios:
    r = by_flight[(sets[0], k)]
    hover = HOVER * (r["scenario_mass_scale"] / r["scenario_thrust_coefficient_scale"]) ** 0.5
    wind = (r["scenario_wind_x_m_s"] ** 2 + r["scenario_wind_y_m_s"] ** 2) ** 0.5
    plant_rows.append([str(k), L.sig(r["scenario_mass_scale"], 3), L.sig(r["scenario_inertia_scale"], 3),
                       L.sig(r["scenario_thrust_coefficient_scale"], 3),
                       L.sig(r["scenario_moment_coefficient_scale"], 3),
                       L.sig(r["scenario_motor_time_constant_scale"], 3), f"{hover:.0f}",
                       L.sig(wind, 2), L.sig(r["scenario_gust_intensity_m_s"], 2)])
plant_table = L.md_table(["plant", "mass ×", "inertia ×", "kF ×", "kM ×", "motor lag ×",
                          "hover speed (rad/s)", "wind (m/s)", "gusts (m/s)"], plant_rows)

# Figure: cost terms on the CrazyS plant; each set on each of the 8 plants; the design model.
terms = ["cost_tracking", "cost_heading", "cost_saturation", "cost_chattering"]
term_names = ["tracking", "heading", "saturation", "chattering"]
term_colours = ["#1f77b4", "#ff7f0e", "#d62728", "#7f7f7f"]
fig, axes = L.plt.subplots(1, 3, figsize=(15, 5.2), gridspec_kw={"width_ratios": [1, 1.5, 0.8]})
y = np.arange(len(sets))
ax = axes[0]
left = np.zeros(len(sets))
for term, name, colour in zip(terms, term_names, term_colours):
    v = np.array([by[(s, "crazys")][term] for s in sets])
    ax.barh(y, v, left=left, color=colour, label=name)
    left += v
for i in range(len(sets)):
    ax.text(left[i] + 0.05, i, f"{left[i]:.2f}", va="center", fontsize=8)
ax.set_yticks(y, [L.set_label(s) for s in sets])
ax.invert_yaxis()
ax.set_xlim(0, max(left) * 1.6)
ax.set_xlabel("cost J on the CrazyS plant, by term")
ax.set_title("nominal CrazyS plant")
ax.legend(loc="lower right")

ax = axes[1]
grid = np.array([[1000 * by_flight[(s, k)]["rms_position_error_m"] for k in scenarios] for s in sets])
failed = np.array([[by_flight[(s, k)]["status"] != "ok" for k in scenarios] for s in sets])
shown = np.where(failed, np.nan, grid)
vmin, vmax = (np.log10(np.nanmin(shown)) if np.isfinite(shown).any() else 1.0), np.log10(300.0)
image = ax.imshow(np.log10(shown), cmap="viridis_r", aspect="auto", vmin=vmin, vmax=vmax)
for i, s in enumerate(sets):
    for j, k in enumerate(scenarios):
        r = by_flight[(s, k)]
        if failed[i, j]:
            ax.add_patch(L.plt.Rectangle((j - 0.5, i - 0.5), 1, 1, color="#f4a6a6"))
            ax.text(j, i, f"{r['failure_reason'].replace('_', ' ')}\n{r['failure_time_s']:.1f} s",
                    ha="center", va="center", fontsize=6.5, color="#8b0000")
        else:
            dark = (np.log10(grid[i, j]) - vmin) / (vmax - vmin) > 0.45
            ax.text(j, i, f"{grid[i, j]:.0f} mm", ha="center", va="center", fontsize=7.5,
                    color="white" if dark else "black")
labels = []
for k in scenarios:
    r = by_flight[(sets[0], k)]
    hover = HOVER * (r["scenario_mass_scale"] / r["scenario_thrust_coefficient_scale"]) ** 0.5
    labels.append(f"{k}\nm×{r['scenario_mass_scale']:.2f}\nkF×{r['scenario_thrust_coefficient_scale']:.2f}"
                  f"\nτ×{r['scenario_motor_time_constant_scale']:.2f}\nhover {hover:.0f}")
ax.set_xticks(range(len(scenarios)), labels, fontsize=6.5)
ax.set_yticks(y, [])
ax.grid(False)
ax.set_title("the 8 plants of the robust tunes: RMS error, or how the flight failed")
fig.colorbar(image, ax=ax, fraction=0.04, pad=0.02, label="log10 RMS error (mm)")

ax = axes[2]
width = 0.38
for k, (plant, label, colour) in enumerate((("design", "design model", "#bcbd22"),
                                           ("crazys", "CrazyS", "#17becf"))):
    vals = [1000 * by[(s, plant)]["rms_position_error_m"] for s in sets]
    ax.barh(y + (k - 0.5) * width, vals, height=width, color=colour, label=label)
    for i, s in enumerate(sets):
        r = by[(s, plant)]
        if r["status"] != "ok":
            ax.text(vals[i] * 1.15, y[i] + (k - 0.5) * width, f"{r['failure_reason']} {r['failure_time_s']:.1f} s",
                    va="center", fontsize=6.5, color="#8b0000")
ax.set_xscale("log")
ax.set_xlim(0.05, 3e4)
ax.set_yticks(y, [])
ax.invert_yaxis()
ax.set_xlabel("RMS position error (mm, log;\nover the flown part)")
ax.set_title("design model vs CrazyS")
ax.legend(loc="lower right", fontsize=7)
fig.suptitle("Published, public and tuned gain sets (tune's odometry noise on every flight)")
L.footer(fig, "regenerate: studies/published_vs_tuned.sh")
fig.tight_layout(rect=(0, 0.025, 1, 1))
L.save(fig, f"{out}/sets.png")

# Findings in numbers.
def brief(s):
    r = by[(s, "crazys")]
    return (f"{L.set_label(s)} {r['cost']:.3g} (RMS error {L.mm(r['rms_position_error_m'])} mm, "
            f"{L.pct(r['saturation_fraction'])} % clamped steps)")


best = min(sets, key=lambda s: by[(s, "crazys")]["cost"])
lines = ["- Cost on the nominal CrazyS plant: " + "; ".join(brief(s) for s in sets)
         + f". Lowest: {L.set_label(best)}."]
failed_design = [L.set_label(s) for s in sets if by[(s, "design")]["status"] != "ok"]
ok_design = [f"{L.set_label(s)} ({L.mm(by[(s, 'design')]['rms_position_error_m'])} mm)"
             for s in sets if by[(s, "design")]["status"] == "ok"]
lines.append(f"- On the design model {', '.join(failed_design) or 'no set'} "
             f"{'diverge' if len(failed_design) != 1 else 'diverges'}; "
             f"{', '.join(ok_design) or 'none'} {'fly' if len(ok_design) != 1 else 'flies'} it.")
lines.append("- On the 8 perturbed plants, flights flown to the end: " + ", ".join(
    f"{L.set_label(s)} {sum(by_flight[(s, k)]['status'] == 'ok' for k in scenarios)}" for s in sets) + ".")
summary = "\n".join([table, "The 8 perturbed plants (plant 0 is the nominal one; hover speed = "
                     "2272.8 rad/s × sqrt(mass × / kF ×), against the 2618 rad/s limit):", "",
                     plant_table, *lines]) + "\n"
L.write_text(f"{out}/summary.md", summary)
print(summary)

# The numbers the README's prose quotes.
public = ["public_95_6", "public_100_5", "public_90_10"]
crazys = {s: by[(s, "crazys")] for s in sets}
pub, nom = crazys["published"], crazys["nominal_tune"]


def flown_rms(s):
    return [by_flight[(s, k)]["rms_position_error_m"] for k in scenarios
            if by_flight[(s, k)]["status"] == "ok"]


hardest = max(scenarios, key=lambda k: by_flight[(sets[0], k)]["scenario_mass_scale"]
              / by_flight[(sets[0], k)]["scenario_thrust_coefficient_scale"])
hr = by_flight[(sets[0], hardest)]
hover = HOVER * (hr["scenario_mass_scale"] / hr["scenario_thrust_coefficient_scale"]) ** 0.5
design_ok = [s for s in sets if by[(s, "design")]["status"] == "ok"]
L.write_values(out, {
    "pub_rms": L.sig(1000 * pub["rms_position_error_m"], 2) + " mm",
    "nom_rms": L.sig(1000 * nom["rms_position_error_m"], 2) + " mm",
    "nom_rms_drop": f"{100 * (1 - nom['rms_position_error_m'] / pub['rms_position_error_m']):.0f} %",
    "pub_clamped": L.sig(100 * pub["saturation_fraction"], 2) + " %",
    "nom_clamped": L.sig(100 * nom["saturation_fraction"], 2) + " %",
    "nom_chatter_share": f"{100 * nom['chattering'] / pub['chattering']:.0f} %",
    "nom_heading_drop": f"{pub['cost_heading']:.2f} to {nom['cost_heading']:.2f}",
    "public_rms": L.span([1000 * crazys[s]["rms_position_error_m"] for s in public], unit=" mm"),
    "public_clamped": L.span([100 * crazys[s]["saturation_fraction"] for s in public], unit=" %"),
    "public_chatter_factor": L.span([crazys[s]["chattering"] / pub["chattering"] for s in public]),
    "public_cost": L.span([crazys[s]["cost"] for s in public], lambda v: f"{v:.2f}"),
    "pub_cost": f"{pub['cost']:.2f}",
    "design_ok": L.names(f"`{s}` ({L.mm(by[(s, 'design')]['rms_position_error_m'])} mm)"
                         for s in design_ok) or "no set",
    "design_failed": str(len(sets) - len(design_ok)),
    "nom_flown8": str(len(flown_rms("nominal_tune"))),
    "worst_flown8": str(len(flown_rms("robust_worst"))),
    "mean_flown8": str(len(flown_rms("robust_mean"))),
    "worst_rms8": L.span(flown_rms("robust_worst"), unit=" m") if flown_rms("robust_worst") else "–",
    "mean_rms": L.sig(1000 * crazys["robust_mean"]["rms_position_error_m"], 2) + " mm",
    "mean_cost": f"{crazys['robust_mean']['cost']:.2f}",
    "nom_cost": f"{nom['cost']:.2f}",
    "worst_rms": L.sig(1000 * crazys["robust_worst"]["rms_position_error_m"], 2) + " mm",
    "hardest_plant": str(hardest),
    "hardest_hover": f"{hover:.0f} rad/s",
    "hardest_share": f"{100 * hover / L.ROTOR_LIMIT:.1f} %",
})
