"""Study 6: tracking and saturation against the control rate.

usage: control_rate.py RESULTS_DIR
"""
import sys

import numpy as np

import studylib as L

out = sys.argv[1]
_, rows = L.read_table(f"{out}/control_rate.csv")
sets = list(dict.fromkeys(r["gains"] for r in rows))
rates = sorted({r["control-rate"] for r in rows}, reverse=True)

fig, axes = L.plt.subplots(1, 3, figsize=(13, 4))
panels = [("rms_position_error_m", 1000.0, "RMS 3-D position error (mm, log)", True),
          ("saturation_fraction", 100.0, "steps with a clamped rotor command (%)", False),
          ("chattering", 1.0, "chattering (rad/s², log)", True)]
for ax, (metric, scale, ylabel, logy) in zip(axes, panels):
    failures = []
    for k, s in enumerate(sets):
        rs = sorted((r for r in rows if r["gains"] == s), key=lambda r: r["control-rate"])
        x = np.array([r["control-rate"] for r in rs])
        v = np.array([scale * r[metric] for r in rs])
        ok = np.array([r["status"] == "ok" for r in rs])
        ax.plot(x[ok], v[ok], "-o", ms=4, color=L.set_colour(s), label=L.set_label(s))
        failures.append((x[~ok], L.set_colour(s), k))
    ax.set_xscale("log")
    ax.set_xticks(rates, [f"{r:g}" for r in rates], rotation=45)
    ax.minorticks_off()
    if logy:
        ax.set_yscale("log")
    L.headroom(ax)
    for x_fail, colour, k in failures:
        L.mark_failures(ax, x_fail, colour, k)
    ax.set_xlabel("control rate (Hz)")
    ax.set_ylabel(ylabel)
axes[0].legend()
fig.suptitle("Control rate on the CrazyS plant, noise-free (x along the top edge: the flight failed "
             "at that rate)")
L.footer(fig, "regenerate: studies/control_rate.sh")
fig.tight_layout(rect=(0, 0.025, 1, 1))
L.save(fig, f"{out}/control_rate.png")

by = {(r["gains"], r["control-rate"]): r for r in rows}
table_rows = []
for s in sets:
    for rate in rates:
        r = by[(s, rate)]
        table_rows.append([L.set_label(s), f"{rate:g}", L.status_text(r),
                           L.mm(r["rms_position_error_m"]), L.mm(r["max_position_error_m"]),
                           L.pct(r["saturation_fraction"]), L.sig(r["chattering"], 3),
                           L.sig(r["cost"], 3)])
table = L.md_table(["gain set", "rate (Hz)", "status", "RMS error (mm)", "max error (mm)",
                    "clamped steps (%)", "chattering (rad/s²)", "cost"], table_rows, "lrlrrrrr")
lines = []
for s in sets:
    ok = [rate for rate in rates if by[(s, rate)]["status"] == "ok"]
    bad = [rate for rate in rates if by[(s, rate)]["status"] != "ok"]
    text = f"- {L.set_label(s)}: "
    if not bad:
        text += f"flies every rate down to {min(rates):g} Hz"
    else:
        text += (f"flies at {', '.join(f'{r:g}' for r in ok) or 'no rate'} Hz and fails at "
                 + ", ".join(f"{r:g} Hz ({by[(s, r)]['failure_reason']} at "
                             f"{by[(s, r)]['failure_time_s']:.1f} s)" for r in bad))
    if ok and 1000 in ok and min(ok) < 1000:
        a, b = by[(s, 1000)], by[(s, min(ok))]
        text += (f"; RMS error {L.mm(a['rms_position_error_m'])} mm at 1000 Hz and "
                 f"{L.mm(b['rms_position_error_m'])} mm at {min(ok):g} Hz, clamped steps "
                 f"{L.pct(a['saturation_fraction'])} % and {L.pct(b['saturation_fraction'])} %, "
                 f"chattering per control update {a['chattering'] / 1000:.3g} and "
                 f"{b['chattering'] / min(ok):.3g} rad/s")
    lines.append(text + ".")
summary = table + "\n" + "\n".join(lines) + "\n"
L.write_text(f"{out}/summary.md", summary)
print(summary)

# The numbers the README's prose quotes.
values = {"rates": ", ".join(f"{r:g}" for r in rates), "lowest": f"{min(rates):g} Hz"}
steady = []
for s in sets:
    k = L.SET_KEYS.get(s, s)
    ok = [r for r in rates if by[(s, r)]["status"] == "ok"]
    bad = [r for r in rates if by[(s, r)]["status"] != "ok"]
    values[f"{k}_fails"] = L.names(f"{r:g}" for r in sorted(bad)) + " Hz" if bad else "no rate"
    values[f"{k}_flies"] = L.names(f"{r:g}" for r in sorted(ok)) + " Hz" if ok else "no rate"
    a, b = by[(s, 1000)], by[(s, min(rates))]
    values[f"{k}_rms_1000"] = L.mm(a["rms_position_error_m"]) + " mm"
    values[f"{k}_rms_low"] = L.mm(b["rms_position_error_m"]) + " mm" if b["status"] == "ok" else "failed"
    values[f"{k}_per_update_1000"] = L.sig(a["chattering"] / 1000, 2)
    values[f"{k}_per_update_low"] = L.sig(b["chattering"] / min(rates), 2)
    values[f"{k}_chatter_1000"] = L.sig(a["chattering"], 3)
    values[f"{k}_chatter_low"] = L.sig(b["chattering"], 3)
    if not bad:
        steady.append(L.set_label(s))
values["steady"] = L.names(steady) or "no set"
L.write_values(out, values)
