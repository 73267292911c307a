"""The default tune on several seeds: each seed's nominal flight and held-out validation.

usage: default_seeds.py RUNS_DIR OUT_DIR SEED...
  RUNS_DIR/seed_<S>/summary.json (the tune's own validation) and nominal.json (`simulate
  --json` of its best gains on the nominal plant), RUNS_DIR/published_nominal.json; writes
  OUT_DIR/summary.md and values.json.
"""
import json
import sys

import studylib as L

runs, out, seeds = sys.argv[1], sys.argv[2], sys.argv[3:]


def load(path):
    with open(path) as f:
        return json.load(f)


def group(v, name):
    """A held-out group's flown counts and share tracked better, or "-" without the group."""
    g = v.get(name)
    if not g or not g["cases"]:
        return "-"
    share = f"{100 * g['best_lower_rms'] / g['both_flown']:.0f} %" if g["both_flown"] else "-"
    return f"{g['flown_best']} ({g['flown_published']}) of {g['cases']}, {share}"


published = load(f"{runs}/published_nominal.json")
rows, ratios, yaw_ratios, violating_published = [], [], [], []
for s in seeds:
    summary = load(f"{runs}/seed_{s}/summary.json")
    nominal = load(f"{runs}/seed_{s}/nominal.json")
    v = summary["validation"]
    noisy = v["nominal_with_sensor_noise"]["best"]
    ratios.append(published["rms_position_error_m"] / nominal["rms_position_error_m"])
    yaw_ratios.append(nominal["rms_yaw_error_rad"] / published["rms_yaw_error_rad"])
    violating_published.append(v["violating_published"])
    rows.append([
        s,
        f"{L.mm(nominal['rms_position_error_m'])} mm ({L.sig(1e3 * nominal['rms_error_z_m'], 2)})",
        f"{L.pct(nominal['saturation_fraction'])} %",
        L.sig(nominal["chattering"], 3),
        f"{nominal['commanded_tilt_p99_deg']:.1f} / {nominal['commanded_tilt_max_deg']:.1f} deg",
        f"{nominal['rms_yaw_error_rad']:.3f} rad",
        f"{L.mm(noisy['rms_position_error_m'])} mm",
        f"{v['flown_best']} ({v['flown_published']}) of {v['plants']}",
        f"{100 * v['dominates_share']:.0f} %",
        f"{L.mm(v['rms_best_median_m'])} mm ({L.sig(1e3 * v['rms_published_median_m'], 3)})",
        f"{L.pct(v['saturation_best_median'])} % ({L.pct(v['saturation_published_median'])})",
        f"{v['violating_best']} ({v['violating_published']})",
        group(v, "trajectories"),
        group(v, "wide_plants"),
        str(len(v.get("lost", []))),
    ])
headers = ["seed", "nominal RMS (z)", "saturation", "chattering", "commanded tilt p99 / max",
           "yaw", "noisy nominal RMS", "held-out: flown (published)", "tracks better",
           "median RMS (published)", "median saturation (published)",
           "breaking the tilt constraint (published)",
           "held-out trajectories: flown (published), tracked better",
           "wider box: flown (published), tracked better", "lost"]
text = (L.md_table(headers, rows) + "\nNominal: the CrazyS plant noise-free, as the seed flew it "
        f"(the published set: {L.mm(published['rms_position_error_m'])} mm, z "
        f"{L.sig(1e3 * published['rms_error_z_m'], 2)} mm, "
        f"{L.pct(published['saturation_fraction'])} %, chattering "
        f"{L.sig(published['chattering'], 3)}, yaw {published['rms_yaw_error_rad']:.3f} rad); "
        "held-out: each tune's own validation on 16 plants of its seed's validation stream, 16 "
        "held-out trajectories on the nominal plant and 16 plants of a box 1.5 times as wide; "
        "lost: held-out cases the published set flies and the tune does not.\n")
L.write_text(f"{out}/summary.md", text)
print(text)
L.write_values(out, {
    "seeds": len(seeds),
    "rms_factor": f"{min(ratios):.1f}-{max(ratios):.1f}",
    "yaw_factor": f"{min(yaw_ratios):.1f}-{max(yaw_ratios):.1f}",
    "published_violating": f"{min(violating_published)}-{max(violating_published)}",
})
