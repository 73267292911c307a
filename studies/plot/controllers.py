"""The laws compared, each tuned by the default tune: a table of the tunes and their validation,
the fronts together, the best gains per law.

usage: controllers.py OUT SCRATCH SEEDS LAW...
  (SCRATCH/tune-<law>-<seed>/ and SCRATCH/pareto-<law>/ as studies/controllers.sh leaves them)
"""
import json
import os
import shutil
import statistics
import sys

import matplotlib.pyplot as plt

import studylib as L

out, scratch, seeds, laws = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4:]
COLOURS = {"seed": "tab:blue", "sigmoid": "tab:orange", "super-twisting": "tab:green",
           "smooth": "tab:red"}


def tune_row(law, seed):
    with open(f"{scratch}/tune-{law}-{seed}/summary.json") as f:
        s = json.load(f)
    v, nominal = s["validation"], s["validation"]["nominal"]["best"]
    return s, {
        "law": law, "seed": seed, "cost": s["best_cost"],
        "rms_m": nominal["rms_position_error_m"], "rms_z_m": nominal["rms_error_z_m"],
        "saturation": nominal["saturation_fraction"], "chattering": nominal["chattering"],
        "tilt_p99_deg": nominal["commanded_tilt_p99_deg"],
        "tilt_max_deg": nominal["commanded_tilt_max_deg"],
        "noisy_rms_m": v["nominal_with_sensor_noise"]["best"]["rms_position_error_m"],
        "noisy_chattering": v["nominal_with_sensor_noise"]["best"]["chattering"],
        "flown": f"{v['flown_best']} of {v['plants']}",
        "held_out_rms_m": v["rms_best_median_m"], "held_out_saturation": v["saturation_best_median"],
        "violating": v["violating_best"], "verdict": v["verdict"],
    }


rows, best = [], {}
for law in laws:
    for seed in range(1, seeds + 1):
        summary, row = tune_row(law, seed)
        rows.append(row)
        if law not in best or row["cost"] < best[law]["cost"]:
            best[law] = row
    os.makedirs(f"{out}/{law}", exist_ok=True)
    shutil.copy(f"{scratch}/tune-{law}-{best[law]['seed']}/best_gains.ini",
                f"{out}/{law}/best_gains.ini")


def mm(x):
    return "–" if x is None else L.mm(x)


def pct(x):
    return "–" if x is None else L.pct(x)


def table_row(r, label):
    return [label, L.sig(r["cost"], 4), L.mm(r["rms_m"]), L.mm(r["rms_z_m"]), L.pct(r["saturation"]),
            L.sig(r["chattering"], 3), f"{r['tilt_p99_deg']:.1f} / {r['tilt_max_deg']:.1f}",
            L.mm(r["noisy_rms_m"]), L.sig(r["noisy_chattering"], 3), r["flown"],
            mm(r["held_out_rms_m"]), pct(r["held_out_saturation"]), str(r["violating"]),
            r["verdict"]]


headers = ["tune", "cost", "nominal RMS (mm)", "z (mm)", "saturation (%)", "chattering (rad/s^2)",
           "commanded tilt p99 / max (deg)", "noisy RMS (mm)", "noisy chattering",
           "held-out flown", "held-out median RMS (mm)", "held-out median saturation (%)",
           "held-out violating", "verdict"]
table_rows = [table_row(r, f"{r['law']} seed {r['seed']}") for r in rows]
means = {}
for law in laws:
    mine = [r for r in rows if r["law"] == law]
    means[law] = {k: statistics.mean(r[k] for r in mine)
                  for k in ("cost", "rms_m", "saturation", "chattering")}
    held_out = [r["held_out_rms_m"] for r in mine if r["held_out_rms_m"] is not None]
    means[law]["held_out_rms_m"] = statistics.mean(held_out) if held_out else None
    table_rows.append([f"**{law}, mean**", L.sig(means[law]["cost"], 4), L.mm(means[law]["rms_m"]),
                       "", L.pct(means[law]["saturation"]), L.sig(means[law]["chattering"], 3),
                       "", "", "", "", mm(means[law]["held_out_rms_m"]), "", "", ""])
text = L.md_table(headers, table_rows, "l" + "r" * (len(headers) - 2) + "l")

fig, ax = plt.subplots(figsize=(7, 4.5))
front_rows = []
for law in laws:
    _, front = L.read_table(f"{scratch}/pareto-{law}/front.csv")
    rms = [r["rms_position_error_m"] * 1000 for r in front]
    sat = [r["saturation_fraction"] * 100 for r in front]
    ax.plot(rms, sat, "o", ms=4, color=COLOURS.get(law, "black"), label=f"{law} ({len(rms)})")
    front_rows.append([law, str(len(rms)), L.sig(min(rms), 3) if rms else "",
                       L.sig(min(sat), 3) if sat else ""])
ax.set_xscale("log")
ax.set_xlabel("mean RMS position error over the training plants (mm)")
ax.set_ylabel("mean saturation (%)")
ax.legend(title="law (front size)")
L.footer(fig, "studies/controllers.sh")
L.save(fig, f"{out}/fronts.png")
text += "\n" + L.md_table(["law", "front points", "lowest RMS (mm)", "lowest saturation (%)"],
                          front_rows)
L.write_text(f"{out}/summary.md", text)
best_law = min(laws, key=lambda law: means[law]["cost"])
values = {"best_law": best_law}
for law in laws:
    key = law.replace("-", "_")
    values[f"{key}_cost"] = L.sig(means[law]["cost"], 4)
    values[f"{key}_rms_mm"] = L.mm(means[law]["rms_m"])
    values[f"{key}_saturation_pct"] = L.pct(means[law]["saturation"])
L.write_values(out, values)
print(text)
