"""Study 4: RMS error against mass mismatch and wind, and where each set fails.

usage: robustness.py RESULTS_DIR
"""
import sys

import numpy as np

import studylib as L

out = sys.argv[1]
_, mass = L.read_table(f"{out}/mass.csv")
_, wind = L.read_table(f"{out}/wind.csv")
_, fine = L.read_table(f"{out}/wind_fine.csv")
sets = list(dict.fromkeys(r["gains"] for r in mass))


def series(rows, column, s, metric="rms_position_error_m", scale=1000.0):
    rs = [r for r in rows if r["gains"] == s]
    x = np.array([r[column] for r in rs])
    v = np.array([scale * r[metric] for r in rs])
    ok = np.array([r["status"] == "ok" for r in rs])
    return x, v, ok, rs


fig, axes = L.plt.subplots(2, 3, figsize=(13, 7.5), sharex="col",
                           gridspec_kw={"height_ratios": [2, 1]})
panels = [(mass, "mass-scale", "plant mass / model mass", 100.0, -100.0, "mass mismatch (%)"),
          (wind, "wind-x", "steady wind, 0 to 1 m/s", 1.0, 0.0, "wind along x (m/s)"),
          (fine, "wind-x", "steady wind, 0 to 0.12 m/s", 1.0, 0.0, "wind along x (m/s)")]
for col, (rows, column, title, xscale, xshift, xlabel) in enumerate(panels):
    ax, ax2 = axes[0][col], axes[1][col]
    failures = []
    for k, s in enumerate(sets):
        x, v, ok, rs = series(rows, column, s)
        x = xscale * x + xshift
        colour = L.set_colour(s)
        ax.plot(x[ok], v[ok], "-o", ms=3.5, color=colour, label=L.set_label(s))
        _, sat, _, _ = series(rows, column, s, "saturation_fraction", 100.0)
        ax2.plot(x[ok], sat[ok], "-o", ms=3, color=colour)
        failures.append((x[~ok], colour, k))
    ax.set_yscale("log")
    L.headroom(ax)
    ax.set_title(title)
    ax2.set_xlabel(xlabel)
    ax2.set_ylim(0, 120)
    ax2.set_yticks([0, 20, 40, 60, 80, 100])
    for x_fail, colour, k in failures:
        L.mark_failures(ax, x_fail, colour, k)
        L.mark_failures(ax2, x_fail, colour, k)
    if col == 0:
        ax.set_ylabel("RMS 3-D position error (mm, log;\nover the flown part)")
        ax2.set_ylabel("steps with a clamped\nrotor command (%)")
# Right of the last panel, where it covers none of the curves.
axes[0][2].legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0, fontsize=8)
fig.suptitle("Robustness on the CrazyS plant, noise-free (x along the top edge: the flight failed at that value)")
L.footer(fig, "regenerate: studies/robustness.sh")
fig.tight_layout(rect=(0, 0.025, 1, 1))
L.save(fig, f"{out}/robustness.png")


def flyable(rows, column, s):
    """The values at which the set flew, and the first failure with its reason."""
    rs = [r for r in rows if r["gains"] == s]
    ok = [r[column] for r in rs if r["status"] == "ok"]
    bad = [r for r in rs if r["status"] != "ok"]
    return ok, bad


def cell(r):
    return L.mm(r["rms_position_error_m"]) if r["status"] == "ok" else f"**{r['failure_reason']}**"


# Table 1: RMS error (mm) against mass.
mass_values = sorted({r["mass-scale"] for r in mass})
pick = [m for m in mass_values if round(100 * m) % 10 == 0]
rows = [[L.set_label(s)] + [cell(next(r for r in mass if r["gains"] == s and r["mass-scale"] == m))
                            for m in pick] for s in sets]
mass_table = L.md_table(["gain set"] + [f"{round(100 * m - 100):+d} %".replace("+0", "0") for m in pick], rows)

# Table 2: RMS error (mm) against wind, the fine sweep and the coarse one above 0.3 m/s.
combined = fine + [r for r in wind if r["wind-x"] > max(f["wind-x"] for f in fine) + 1e-9]
wind_values = sorted({r["wind-x"] for r in combined})
pick_w = [w for w in wind_values if round(w * 100) % 2 == 0 and w <= 0.12 + 1e-9 or w in (0.2, 0.5, 1.0)]
rows = [[L.set_label(s)] + [cell(next(r for r in combined if r["gains"] == s and r["wind-x"] == w))
                            for w in pick_w] for s in sets]
wind_table = L.md_table(["gain set"] + [f"{L.sig(w, 2)} m/s" for w in pick_w], rows)

def around_nominal(values, ok, nominal):
    """The contiguous run of flown values that holds the nominal one (or None)."""
    values = sorted(values)
    if nominal not in ok:
        return None
    i = values.index(nominal)
    lo = hi = i
    while lo > 0 and values[lo - 1] in ok:
        lo -= 1
    while hi < len(values) - 1 and values[hi + 1] in ok:
        hi += 1
    return values[lo], values[hi]


def pct_mass(m):
    return f"{round(100 * m - 100):+d} %".replace("+0 %", "0 %")


lines = []
for s in sets:
    ok_m, bad_m = flyable(mass, "mass-scale", s)
    ok_w, bad_w = flyable(combined, "wind-x", s)
    span = around_nominal([r["mass-scale"] for r in mass if r["gains"] == s], set(ok_m), 1.0)
    reasons = sorted({r["failure_reason"] for r in bad_m})
    mass_note = ("flies the whole -30 % to +30 % mass range" if not bad_m else
                 (f"flies mass mismatch from {pct_mass(span[0])} to {pct_mass(span[1])}" if span else
                  "fails even without mass mismatch")
                 + (f" and fails outside it ({', '.join(reasons)})" if span else ""))
    if len(ok_m) > (0 if span is None else sum(span[0] <= m <= span[1] for m in ok_m)):
        mass_note += " (it flies some values beyond a failure too)"
    first_bad = min(bad_w, key=lambda r: r["wind-x"], default=None)
    if first_bad is None:
        wind_note = f"flies every wind up to {L.sig(max(ok_w), 2)} m/s"
    elif first_bad["wind-x"] == min(r["wind-x"] for r in combined if r["wind-x"] > 0):
        wind_note = (f"fails already at the first wind tried, {L.sig(first_bad['wind-x'], 2)} m/s "
                     f"({first_bad['failure_reason']} at {first_bad['failure_time_s']:.1f} s)")
    else:
        last_ok = max(w for w in ok_w if w < first_bad["wind-x"])
        wind_note = (f"flies steady wind up to {L.sig(last_ok, 2)} m/s and fails from "
                     f"{L.sig(first_bad['wind-x'], 2)} m/s ({first_bad['failure_reason']} at "
                     f"{first_bad['failure_time_s']:.1f} s)")
    lines.append(f"- {L.set_label(s)}: {mass_note}; {wind_note}.")
summary = ("RMS 3-D position error (mm) against mass mismatch; **bold**: the flight failed, and why.\n\n"
           + mass_table + "\nRMS 3-D position error (mm) against steady wind along x.\n\n" + wind_table
           + "\n" + "\n".join(lines) + "\n")
L.write_text(f"{out}/summary.md", summary)
print(summary)

# The numbers the README's prose quotes.
values = {}
for s in sets:
    k = L.SET_KEYS.get(s, s)
    ok_m, bad_m = flyable(mass, "mass-scale", s)
    span_m = around_nominal([r["mass-scale"] for r in mass if r["gains"] == s], set(ok_m), 1.0)
    heavy_bad = [r["mass-scale"] for r in bad_m if r["mass-scale"] > 1.0]
    values[f"{k}_mass_span"] = (f"{pct_mass(span_m[0])} to {pct_mass(span_m[1])}" if span_m
                                else "not even 0 %")
    values[f"{k}_mass_fail"] = pct_mass(min(heavy_bad)) if heavy_bad else "beyond +30 %"
    ok_w, bad_w = flyable(combined, "wind-x", s)
    first_bad = min((r["wind-x"] for r in bad_w), default=None)
    values[f"{k}_wind_fail"] = f"{L.sig(first_bad, 2)} m/s" if first_bad is not None else "beyond 1 m/s"
    calm = next(r for r in combined if r["gains"] == s and r["wind-x"] == 0.0)
    last = max((r for r in combined if r["gains"] == s and r["status"] == "ok"
                and (first_bad is None or r["wind-x"] < first_bad)), key=lambda r: r["wind-x"])
    values[f"{k}_wind_last"] = f"{L.sig(last['wind-x'], 2)} m/s"
    beyond = sorted(w for w in ok_w if first_bad is not None and w > first_bad)
    values[f"{k}_wind_beyond"] = (L.names(L.sig(w, 2) for w in beyond) + " m/s") if beyond else "none"
    values[f"{k}_wind_growth"] = L.sig(last["rms_position_error_m"] / calm["rms_position_error_m"], 2)
    light = next(r for r in mass if r["gains"] == s and r["mass-scale"] == min(mass_values))
    values[f"{k}_rms_light"] = (L.mm(light["rms_position_error_m"]) + " mm"
                                if light["status"] == "ok" else f"fails ({light['failure_reason']})")
    values[f"{k}_rms_nominal"] = L.mm(calm["rms_position_error_m"]) + " mm"
all_fail = [w for w in wind_values
            if all(r["status"] != "ok" for r in combined if r["wind-x"] == w)]
values["all_fail_from"] = f"{L.sig(min(all_fail), 2)} m/s" if all_fail else "nowhere"
coarse_all_fail = [r["wind-x"] for r in wind if all(q["status"] != "ok" for q in wind if q["wind-x"] == r["wind-x"])]
values["coarse_all_fail_from"] = f"{L.sig(min(coarse_all_fail), 2)} m/s" if coarse_all_fail else "nowhere"
L.write_values(out, values)
