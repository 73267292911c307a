"""The laws compared, each tuned by the default tune: a table of the tunes and their validation,
the fronts together, the best gains per law.

usage: controllers.py OUT SCRATCH SEEDS LAW...
  (SCRATCH/tune-<law>-<seed>/ with its nominal.json re-flight, SCRATCH/pareto-<law>/ and
   SCRATCH/published-nominal.json, as studies/controllers.sh leaves them)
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


def read_json(path):
    with open(path) as f:
        return json.load(f)


def reflown(flight):
    """The figures of a nominal re-flight (simulate --json) that a tune's summary does not hold."""
    return {"rms_x_m": flight["rms_error_x_m"], "rms_y_m": flight["rms_error_y_m"],
            "yaw_rad": flight["rms_yaw_error_rad"], "effort": flight["control_effort_rad_s"]}


def tune_row(law, seed):
    s = read_json(f"{scratch}/tune-{law}-{seed}/summary.json")
    v, nominal = s["validation"], s["validation"]["nominal"]["best"]
    return s, {
        **reflown(read_json(f"{scratch}/tune-{law}-{seed}/nominal.json")),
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
        _, row = tune_row(law, seed)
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


def published_row(summary):
    """The published set (seed law) on the same plants, from a tune's validation and a re-flight."""
    v = summary["validation"]
    nominal, noisy = v["nominal"]["published"], v["nominal_with_sensor_noise"]["published"]
    return {
        **reflown(read_json(f"{scratch}/published-nominal.json")),
        "law": "published set", "seed": None, "cost": nominal["cost"],
        "rms_m": nominal["rms_position_error_m"], "rms_z_m": nominal["rms_error_z_m"],
        "saturation": nominal["saturation_fraction"], "chattering": nominal["chattering"],
        "tilt_p99_deg": nominal["commanded_tilt_p99_deg"],
        "tilt_max_deg": nominal["commanded_tilt_max_deg"],
        "noisy_rms_m": noisy["rms_position_error_m"], "noisy_chattering": noisy["chattering"],
        "flown": f"{v['flown_published']} of {v['plants']}",
        "held_out_rms_m": v["rms_published_median_m"],
        "held_out_saturation": v["saturation_published_median"],
        "violating": v["violating_published"], "verdict": "",
    }


def table_row(r, label):
    return [label, L.sig(r["cost"], 4), L.mm(r["rms_m"]),
            f"{L.mm(r['rms_x_m'])} / {L.mm(r['rms_y_m'])} / {L.mm(r['rms_z_m'])}",
            L.sig(r["yaw_rad"], 3), L.pct(r["saturation"]),
            L.sig(r["chattering"], 3), L.sig(r["effort"], 3),
            f"{r['tilt_p99_deg']:.1f} / {r['tilt_max_deg']:.1f}",
            L.mm(r["noisy_rms_m"]), L.sig(r["noisy_chattering"], 3), r["flown"],
            mm(r["held_out_rms_m"]), pct(r["held_out_saturation"]), str(r["violating"]),
            r["verdict"]]


headers = ["tune", "cost", "nominal RMS (mm)", "x / y / z (mm)", "heading RMS (rad)",
           "saturation (%)", "chattering (rad/s^2)", "control effort (rad/s)",
           "commanded tilt p99 / max (deg)", "noisy RMS (mm)", "noisy chattering",
           "held-out flown", "held-out median RMS (mm)", "held-out median saturation (%)",
           "held-out violating", "verdict"]
# Each tune seed draws its own held-out plants; the published set's row is on seed 1's.
published = published_row(read_json(f"{scratch}/tune-{laws[0]}-1/summary.json"))
table_rows = [table_row(published, "published set (seed law; held-out: seed 1's plants)")]
table_rows += [table_row(r, f"{r['law']} seed {r['seed']}") for r in rows]
means = {}
for law in laws:
    mine = [r for r in rows if r["law"] == law]
    means[law] = {k: statistics.mean(r[k] for r in mine)
                  for k in ("cost", "rms_m", "yaw_rad", "saturation", "chattering", "effort")}
    held_out = [r["held_out_rms_m"] for r in mine if r["held_out_rms_m"] is not None]
    means[law]["held_out_rms_m"] = statistics.mean(held_out) if held_out else None
    table_rows.append([f"**{law}, mean**", L.sig(means[law]["cost"], 4), L.mm(means[law]["rms_m"]),
                       "", L.sig(means[law]["yaw_rad"], 3), L.pct(means[law]["saturation"]),
                       L.sig(means[law]["chattering"], 3), L.sig(means[law]["effort"], 3),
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
    values[f"{key}_yaw_rad"] = L.sig(means[law]["yaw_rad"], 3)
    values[f"{key}_chattering"] = L.sig(means[law]["chattering"], 3)
    values[f"{key}_held_out_rms_mm"] = mm(means[law]["held_out_rms_m"])
    mine = [r for r in rows if r["law"] == law]
    values[f"{key}_saturation_range_pct"] = (f"{L.pct(min(r['saturation'] for r in mine))}-"
                                             f"{L.pct(max(r['saturation'] for r in mine))}")
    values[f"{key}_rms_range_mm"] = (f"{L.mm(min(r['rms_m'] for r in mine))}-"
                                     f"{L.mm(max(r['rms_m'] for r in mine))}")
values["published_yaw_rad"] = L.sig(published["yaw_rad"], 3)
values["published_chattering"] = L.sig(published["chattering"], 3)
values["published_rms_mm"] = L.mm(published["rms_m"])
values["published_saturation_pct"] = L.pct(published["saturation"])
values["published_held_out_rms_mm"] = mm(published["held_out_rms_m"])
values["seeds"] = seeds
L.write_values(out, values)
print(text)
