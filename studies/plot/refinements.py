"""The default tune's refinements on the same seeds: the default (two Sbplx runs side by side),
one Sbplx run, and CMA-ES; cost, nominal flight, held-out validation, wall time.

usage: refinements.py DEFAULT_RUNS ONE_RUN_RUNS CMAES_RUNS OUT_DIR SEED...
  <RUNS>/seed_<S>/summary.json (the tune and its own validation), history.csv (its
  evaluations) and nominal.json (`simulate --json` of its best gains on the nominal plant);
  writes OUT_DIR/summary.md and values.json.
"""
import csv
import json
import sys

import studylib as L

default_runs, one_run_runs, cmaes_runs, out = sys.argv[1:5]
seeds = sys.argv[5:]
# Name, the tune's option, its folders.
REFINEMENTS = [("two Sbplx runs (default)", "two_runs", default_runs),
               ("one Sbplx run", "one_run", one_run_runs),
               ("CMA-ES", "cmaes", cmaes_runs)]


def load(path):
    with open(path) as f:
        return json.load(f)


def refinement_violations(runs, seed, summary):
    """How many of the refinement's evaluations broke a constraint (the commanded tilt's)."""
    with open(f"{runs}/seed_{seed}/history.csv") as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    refined = rows[len(rows) - summary["refine"]["evaluations"]:]
    return sum(float(r["cost_constraint"]) > 0 for r in refined), len(refined)


def mean(values):
    return sum(values) / len(values)


rows, refined = [], set()
# Per refinement: the lists the summary is made of.
stats = {key: {"cost": [], "rms": [], "held_out": [], "violating": [], "wall": []}
         for _, key, _ in REFINEMENTS}
for s in seeds:
    for name, key, runs in REFINEMENTS:
        summary = load(f"{runs}/seed_{s}/summary.json")
        # Each folder must hold the refinement it is labelled with.
        runs_flown = len(summary["refine"].get("runs", [])) or 1
        expected = {"two_runs": 2, "one_run": 1, "cmaes": 1}[key]
        if summary["refine"]["algorithm"] != ("cmaes" if key == "cmaes" else "sbplx") or \
                runs_flown != expected:
            sys.exit(f"{runs}/seed_{s}: refined by {summary['refine']['algorithm']} in "
                     f"{runs_flown} run(s), not by the {name}")
        nominal = load(f"{runs}/seed_{s}/nominal.json")
        v = summary["validation"]
        broke, count = refinement_violations(runs, s, summary)
        refined.add(count)
        st = stats[key]
        st["cost"].append(summary["best_cost"])
        st["rms"].append(nominal["rms_position_error_m"])
        st["held_out"].append(v["rms_best_median_m"])
        st["violating"].append(broke)
        st["wall"].append(summary["wall_time_s"])
        rows.append([
            s, name, f"{summary['best_cost']:.3f}",
            f"{L.mm(nominal['rms_position_error_m'])} mm",
            f"{L.pct(nominal['saturation_fraction'])} %",
            f"{nominal['rms_yaw_error_rad']:.3f} rad",
            f"{L.mm(v['rms_best_median_m'])} mm",
            f"{L.pct(v['saturation_best_median'])} %",
            L.sig(v["chattering_best_median"], 3),
            f"{v['violating_best']} of {v['plants']}",
            v["verdict"],
            f"{summary['wall_time_s']:.1f} s",
        ])


def against_default(key):
    """Ratios of refinement `key` to the default's, seed by seed."""
    base, other = stats["two_runs"], stats[key]
    ratio = lambda field: [o / b for o, b in zip(other[field], base[field])]
    return ratio("cost"), ratio("rms"), ratio("held_out")


headers = ["seed", "refinement", "cost", "nominal RMS", "nominal saturation", "nominal yaw",
           "held-out median RMS", "held-out median saturation", "held-out median chattering",
           "breaking the tilt constraint", "verdict", "tune wall time"]
text = (L.md_table(headers, rows) +
        "\nThe same CMA-ES search on each seed (1600 evaluations), then 400 evaluations of each "
        "refinement on the whole cost; nominal: the CrazyS plant noise-free; held-out: each "
        "tune's own validation on 16 plants; wall time: the whole tune on the study's threads. "
        "Against the default, mean over the seeds:\n")
values = {"seeds": len(seeds), "refined_evaluations": "/".join(str(c) for c in sorted(refined))}
for name, key, _ in REFINEMENTS:
    values[f"{key}_violating"] = L.span(stats[key]["violating"], fmt=str)
    values[f"{key}_wall_s"] = f"{mean(stats[key]['wall']):.1f}"
for name, key, _ in REFINEMENTS[1:]:
    cost, rms, held_out = against_default(key)
    text += (f"- {name}: cost {mean(cost):.4f}x (range {min(cost):.4f}-{max(cost):.4f}, higher "
             f"on {sum(r > 1 for r in cost)} of {len(cost)}), nominal RMS {mean(rms):.3f}x, "
             f"held-out median RMS {mean(held_out):.3f}x, tune wall time "
             f"{mean(stats[key]['wall']) / mean(stats['two_runs']['wall']):.2f}x.\n")
    values.update({
        f"{key}_cost_ratio": f"{mean(cost):.4f}",
        f"{key}_cost_ratio_range": f"{min(cost):.4f}-{max(cost):.4f}",
        f"{key}_cost_percent": f"{100 * (mean(cost) - 1):.2f}",
        f"{key}_worse_seeds": sum(r > 1 for r in cost),
        f"{key}_nominal_rms_ratio": f"{mean(rms):.3f}",
        f"{key}_held_out_rms_ratio": f"{mean(held_out):.3f}",
        f"{key}_wall_ratio": f"{mean(stats[key]['wall']) / mean(stats['two_runs']['wall']):.2f}",
    })
L.write_text(f"{out}/summary.md", text)
print(text)
L.write_values(out, values)
