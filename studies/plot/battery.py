"""Study: the out-of-distribution battery, survival first.

usage: battery.py RESULTS_DIR   (every *.csv there: one sweep of the sets on one kind of case)
"""
import glob
import os
import sys

import studylib as L

if len(sys.argv) != 2 or sys.argv[1] in ("-h", "--help"):
    print(__doc__.strip())
    sys.exit(0 if len(sys.argv) == 2 else 2)
out = sys.argv[1]

# case name -> set -> row; the case is the file's kind and the value its axis varies.
cases, sets = {}, []
for path in sorted(glob.glob(f"{out}/*.csv")):
    kind = os.path.basename(path)[:-4]
    _, rows = L.read_table(path)
    axes = [c for c in rows[0] if c not in ("point", "gains")]
    axis = axes[0] if axes and axes[0] != "status" else None
    for r in rows:
        case = f"{kind}: {r[axis]}" if axis else kind
        cases.setdefault(case, {})[r["gains"]] = r
        if r["gains"] not in sets:
            sets.append(r["gains"])


def flew(row):
    return row["status"] == "ok"


published = "published"


def label(s):
    return f"default tune, seed {s.rsplit('_', 1)[1]}" if s.startswith("default_seed_") else L.set_label(s)


# The per-case table shows the named sets; the default tune's other seeds are counted above it.
shown = [s for s in sets if not s.startswith("default_seed_")]
seed_sets = ["default_tune"] + [s for s in sets if s.startswith("default_seed_")]
table, values, lost_lines = [], {"cases": len(cases)}, []
for s in sets:
    flown = [c for c in cases if flew(cases[c][s])]
    line = [label(s), f"{len(flown)} of {len(cases)}"]
    if s != published:
        lost = [c for c in cases if flew(cases[c][published]) and not flew(cases[c][s])]
        both = [c for c in cases if flew(cases[c][published]) and flew(cases[c][s])]
        better = [c for c in both if cases[c][s]["rms_position_error_m"] <
                  cases[c][published]["rms_position_error_m"]]
        beyond = [c for c in cases if flew(cases[c][s]) and not flew(cases[c][published])]
        share = 100.0 * len(better) / len(both) if both else float("nan")
        line += [str(len(lost)), f"{len(better)} of {len(both)} ({share:.1f} %)", str(len(beyond))]
        key = L.SET_KEYS.get(s, s)
        values[f"{key}_lost"] = len(lost)
        values[f"{key}_better"] = f"{len(better)} of {len(both)}"
        values[f"{key}_better_share"] = f"{share:.1f} %"
        values[f"{key}_beyond"] = len(beyond)
        if s in seed_sets:
            values["seeds_lost_max"] = max(values.get("seeds_lost_max", 0), len(lost))
            values["seeds_better_share_min"] = min(values.get("seeds_better_share_min", 100.0),
                                                   share)
        if lost:
            lost_lines.append(f"- {label(s)} crashes where the published set flies: "
                              + "; ".join(f"{c} ({L.status_text(cases[c][s])})" for c in lost))
    else:
        line += ["-", "-", "-"]
        values["pub_flown"] = len(flown)
    table.append(line)

headers = ["set", "flown", "lost (published flies, it does not)",
           "tracks better than the published set", "flown where the published set fails"]
summary = (L.md_table(headers, table) + "\n"
           + ("\n".join(lost_lines) if lost_lines else
              "No set loses a case the published set flies.") + "\n\n"
           + "The cases, each set's RMS 3-D error (mm; the failure where it failed):\n\n"
           + L.md_table(["case"] + [label(s) for s in shown],
                        [[c] + [L.mm(cases[c][s]["rms_position_error_m"]) if flew(cases[c][s])
                                else f"**{L.status_text(cases[c][s])}**" for s in shown]
                         for c in cases]) + "\n")
if "seeds_better_share_min" in values:
    values["seeds"] = len(seed_sets)
    values["seeds_better_share_min"] = f"{values['seeds_better_share_min']:.1f} %"
L.write_text(f"{out}/summary.md", summary)
L.write_values(out, values)
print(summary)
