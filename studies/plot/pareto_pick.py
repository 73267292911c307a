"""The point of the front a user should fly, for studies/pareto.sh.

usage: pareto_pick.py bounds MARKED      prints the pick rule's bounds for quadtune pareto --pick
       pareto_pick.py report OUT MARKED  writes OUT/recommended.md and adds to OUT/values.json

The rule: on the training plants, no more saturation than the published set and at most twice
its chattering (levels the seed's own design already flies at), and of those the lowest RMS
error. The bounds are read from the run's own summary.json (the published set's objectives on
the same training plants), so the rule moves with the plant and the scenario.
"""
import csv
import json
import os
import statistics
import sys

SETS = ["published", "default", "recommended", "knee"]


def published_objectives(marked):
    with open(os.path.join(marked, "summary.json")) as f:
        return json.load(f)["published"]["objectives"]


def bounds(marked):
    p = published_objectives(marked)
    print(f"--max-saturation {p['saturation']!r} --max-chattering {2.0 * p['chattering']!r}")


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def report(out, marked):
    flights = rows(os.path.join(out, "recommended_flights.csv"))
    by_set = {s: [r for r in flights if r["gains"] == s] for s in SETS}
    nominal = {s: next(r for r in by_set[s] if r["scenario_kind"] == "nominal") for s in SETS}
    held_out = {s: [r for r in by_set[s] if r["scenario_kind"] != "nominal"] for s in SETS}
    front = {r["index"]: r for r in rows(os.path.join(marked, "front.csv"))}
    with open(os.path.join(out, "recommended.ini")) as f:
        header = f.readline() + f.readline() + f.readline()
    index = header.split("front.csv index ")[1].split()[0]
    picked = front[index]

    def median(s, column, scale=1.0):
        flown = [float(r[column]) * scale for r in held_out[s] if r["status"] == "ok"]
        return statistics.median(flown) if flown else float("nan")

    def flown(s):
        return sum(r["status"] == "ok" for r in held_out[s])

    def within_tilt(s):
        return sum(r["status"] == "ok" and float(r["commanded_tilt_p99_deg"]) <= 40.0 and
                   float(r["commanded_tilt_max_deg"]) < 60.0 for r in held_out[s])

    def better(s):
        pairs = [(a, b) for a, b in zip(held_out[s], held_out["published"])
                 if a["status"] == "ok" and b["status"] == "ok"]
        return sum(float(a["rms_position_error_m"]) < float(b["rms_position_error_m"])
                   for a, b in pairs), len(pairs)

    n = len(held_out["published"])
    lines = [
        "# A point picked by a rule, against the default tune",
        "",
        f"The rule's point (recommended.ini) was picked from the marked front (`{os.path.basename(marked)}`, front.csv index {index}) by "
        "the rule: saturation no more than the published set's and chattering at most twice its "
        "on the training plants, then the lowest RMS error "
        f"(`{header.splitlines()[1].lstrip('# ')}`). Re-flown with `quadtune sweep` on the "
        f"nominal plant and {n} held-out plants of the validation stream, seed 7, which neither "
        "the tunes nor the front's validation drew.",
        "",
        "| set | nominal RMS (z) | nominal saturation | nominal chattering | nominal yaw | "
        f"held-out flown | within the tilt limit | tracks better than published | "
        "median RMS | median saturation | median chattering |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for s in SETS:
        r = nominal[s]
        won, both = better(s)
        lines.append(
            "| {} | {:.1f} mm ({:.1f}) | {:.1f} % | {:.1f} | {:.3f} rad | {} of {} | {} | {} | "
            "{:.1f} mm | {:.1f} % | {:.3g} |".format(
                s, 1e3 * float(r["rms_position_error_m"]), 1e3 * float(r["rms_error_z_m"]),
                100 * float(r["saturation_fraction"]), float(r["chattering"]),
                float(r["rms_yaw_error_rad"]), flown(s), n, within_tilt(s),
                "-" if s == "published" else f"{won} of {both}",
                median(s, "rms_position_error_m", 1e3), median(s, "saturation_fraction", 100),
                median(s, "chattering")))
    lines += ["",
              "The front's own validation of the picked point (its training run's held-out "
              f"plants): flown {picked['validation_flown']} of {picked['validation_plants']}, "
              f"median RMS {1e3 * float(picked['validation_rms_median_m']):.1f} mm, verdict "
              f"\"{picked['validation_verdict']}\".", ""]
    with open(os.path.join(out, "recommended.md"), "w") as f:
        f.write("\n".join(lines))

    values_path = os.path.join(out, "values.json")
    with open(values_path) as f:
        values = json.load(f)
    for s in SETS:
        r = nominal[s]
        values[f"{s}_nominal_rms_mm"] = f"{1e3 * float(r['rms_position_error_m']):.1f}"
        values[f"{s}_nominal_saturation"] = f"{100 * float(r['saturation_fraction']):.1f}"
        values[f"{s}_nominal_yaw"] = f"{float(r['rms_yaw_error_rad']):.3f}"
        values[f"{s}_held_out_rms_mm"] = f"{median(s, 'rms_position_error_m', 1e3):.1f}"
        values[f"{s}_held_out_saturation"] = f"{median(s, 'saturation_fraction', 100):.1f}"
        values[f"{s}_held_out_chattering"] = f"{median(s, 'chattering'):.3g}"
        values[f"{s}_held_out_flown"] = str(flown(s))
        values[f"{s}_held_out_within_tilt"] = str(within_tilt(s))
    values["recommended_training_rms_mm"] = f"{1e3 * float(picked['rms_position_error_m']):.1f}"
    values["recommended_training_saturation"] = f"{100 * float(picked['saturation_fraction']):.1f}"
    values["held_out_plants"] = str(n)
    with open(values_path, "w") as f:
        json.dump(values, f, indent=1, sort_keys=True)
        f.write("\n")


def main():
    if len(sys.argv) == 3 and sys.argv[1] == "bounds":
        bounds(sys.argv[2])
        return 0
    if len(sys.argv) == 4 and sys.argv[1] == "report":
        report(sys.argv[2], sys.argv[3])
        return 0
    print(__doc__, file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main())
