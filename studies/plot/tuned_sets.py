"""The tuned sets beside the published one: their gains and what each tune reported.

usage: tuned_sets.py TUNED_DIR SET...   (TUNED_DIR/<set>/best_gains.ini and summary.json)
"""
import json
import sys

import studylib as L

root, names = sys.argv[1], sys.argv[2:]
GAINS = ["kp", "kd", "k1", "k2", "k3", "k4", "lambda1", "lambda2", "lambda3", "lambda4",
         "b1", "b2", "b3", "b4"]
PUBLISHED = dict(zip(GAINS, [40, 1, 15, 100, 100, 10, 7, 15, 15, 5, 1, 1, 1, 1]))

columns, summaries = {"published": PUBLISHED}, {}
for n in names:
    gains = {}
    with open(f"{root}/{n}/best_gains.ini") as f:
        for line in f:
            if "=" in line and not line.startswith("#"):
                key, value = (part.strip() for part in line.split("=", 1))
                if key in GAINS:  # The structure's keys follow the gains.
                    gains[key] = float(value)
    columns[n] = gains
    with open(f"{root}/{n}/summary.json") as f:
        summaries[n] = json.load(f)

label = {"default": "default_tune", "nominal": "nominal_tune", "handout": "handout_tune"}
rows = [[g] + [L.sig(columns[c][g], 3) for c in columns] for g in GAINS]
table = L.md_table(["gain"] + [L.set_label(label.get(c, c)) for c in columns], rows)
runs = []
for n in names:
    s, v = summaries[n], summaries[n]["validation"]
    with open(f"{root}/{n}/tune_command.txt") as f:
        command = f.read().split(" | ")[0].strip()
    runs.append([L.set_label(label.get(n, n)), f"`{command}`", str(s["scenarios"]), s["aggregate"],
                 str(s["rollouts"]), L.sig(s["best_cost"], 4), L.sig(s["published_cost"], 4),
                 f"{v['flown_best']} / {v['flown_published']} of {v['plants']}",
                 f"{100 * v['dominates_share']:.0f} %",
                 f"{L.mm(v['rms_best_median_m'])} / {L.mm(v['rms_published_median_m'])}",
                 v["verdict"]])
run_table = L.md_table(["set", "command", "training plants", "aggregate", "rollouts",
                        "best cost", "published set's cost", "held-out flown (tuned / published)",
                        "tracks better on", "held-out median RMS (mm, tuned / published)",
                        "verdict"], runs, "llrlrrrrrrl")
text = (run_table + "\nThe held-out columns are each tune's own validation (summary.json, "
        "`validation`): 16 plants drawn like the default's perturbed training plants from a "
        "stream no training sees.\n\n" + table)
L.write_text(f"{root}/summary.md", text)
print(text)

def at_bounds(n):
    """The gains of set n within 25 % of an end of tune's default search range (the published
    value / 20 to x 20, boundary layers / 100 to x 100), tied roll/pitch gains once."""
    near = []
    for g in GAINS:
        if g in ("k3", "lambda3", "b3"):
            continue
        factor = 100.0 if g.startswith("b") else 20.0
        ratio = columns[n][g] / PUBLISHED[g]
        if ratio < 1.25 / factor or ratio > factor / 1.25:
            near.append(g)
    return near


values = {}
for n in names:
    values[f"{n}_cost"] = f"{summaries[n]['best_cost']:.3f}"
    values[f"{n}_rollouts"] = str(summaries[n]["rollouts"])
    v = summaries[n]["validation"]
    values[f"{n}_flown"] = f"{v['flown_best']} of {v['plants']}"
    values[f"{n}_published_flown"] = f"{v['flown_published']} of {v['plants']}"
    values[f"{n}_verdict"] = v["verdict"]
    for g in GAINS:
        values[f"{n}_{g}"] = L.sig(columns[n][g], 3)
    values[f"{n}_at_bounds"] = L.names(f"{g} = {L.sig(columns[n][g], 3)}" for g in at_bounds(n)) or "none"
L.write_values(root, values)
