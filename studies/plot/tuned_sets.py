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
                gains[key] = float(value)
    columns[n] = gains
    with open(f"{root}/{n}/summary.json") as f:
        summaries[n] = json.load(f)

label = {"nominal": "nominal_tune"}
rows = [[g] + [L.sig(columns[c][g], 3) for c in columns] for g in GAINS]
table = L.md_table(["gain"] + [L.set_label(label.get(c, c)) for c in columns], rows)
runs = []
for n in names:
    s = summaries[n]
    with open(f"{root}/{n}/tune_command.txt") as f:
        command = f.read().split(" | ")[0].strip()
    runs.append([L.set_label(label.get(n, n)), f"`{command}`",
                 s["algorithm"], str(s["scenarios"]), s["aggregate"], str(s["rollouts"]),
                 L.sig(s["best_cost"], 4), L.sig(s["published_cost"], 4), f"{100 * s['improvement']:.0f} %"])
run_table = L.md_table(["set", "command", "algorithm", "plants", "aggregate", "rollouts",
                        "best cost", "published set's cost", "lower by"], runs, "lllrlrrrr")
text = run_table + "\n" + table
L.write_text(f"{root}/summary.md", text)
print(text)

values = {}
for n in names:
    values[f"{n}_cost"] = f"{summaries[n]['best_cost']:.3f}"
    values[f"{n}_rollouts"] = str(summaries[n]["rollouts"])
    for g in ("kp", "kd", "k1", "k2", "lambda2", "b1", "b2"):
        values[f"{n}_{g}"] = L.sig(columns[n][g], 3)
L.write_values(root, values)
