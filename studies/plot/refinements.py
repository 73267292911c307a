"""The default tune's refinements (Sbplx, CMA-ES) on the same seeds: cost, nominal flight,
held-out validation.

usage: refinements.py SBPLX_RUNS CMAES_RUNS OUT_DIR SEED...
  <RUNS>/seed_<S>/summary.json (the tune and its own validation), history.csv (its
  evaluations) and nominal.json (`simulate --json` of its best gains on the nominal plant);
  writes OUT_DIR/summary.md and values.json.
"""
import csv
import json
import sys

import studylib as L

sbplx_runs, cmaes_runs, out, seeds = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4:]


def load(path):
    with open(path) as f:
        return json.load(f)


def refinement_violations(runs, seed, summary):
    """How many of the refinement's evaluations broke a constraint (the commanded tilt's)."""
    with open(f"{runs}/seed_{seed}/history.csv") as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    refined = rows[len(rows) - summary["refine"]["evaluations"]:]
    return sum(float(r["constraint"]) > 0 for r in refined), len(refined)


def load_run(runs, seed):
    summary = load(f"{runs}/seed_{seed}/summary.json")
    return summary, load(f"{runs}/seed_{seed}/nominal.json"), summary["validation"]


rows, cost_ratios, rms_ratios, held_out_ratios = [], [], [], []
violations = {"sbplx": [], "cmaes": []}
refined = set()
for s in seeds:
    results = {}
    for name, runs in (("sbplx", sbplx_runs), ("cmaes", cmaes_runs)):
        summary, nominal, v = load_run(runs, s)
        results[name] = (summary, nominal, v)
        broke, count = refinement_violations(runs, s, summary)
        violations[name].append(broke)
        refined.add(count)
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
        ])
    (sb, sn, sv), (cb, cn, cv) = results["sbplx"], results["cmaes"]
    cost_ratios.append(cb["best_cost"] / sb["best_cost"])
    rms_ratios.append(cn["rms_position_error_m"] / sn["rms_position_error_m"])
    held_out_ratios.append(cv["rms_best_median_m"] / sv["rms_best_median_m"])


def mean(values):
    return sum(values) / len(values)


headers = ["seed", "refinement", "cost", "nominal RMS", "nominal saturation", "nominal yaw",
           "held-out median RMS", "held-out median saturation", "held-out median chattering",
           "breaking the tilt constraint", "verdict"]
text = (L.md_table(headers, rows) +
        "\nThe same CMA-ES search on each seed (1600 evaluations), then 400 evaluations of each "
        "refinement on the whole cost; nominal: the CrazyS plant noise-free; held-out: each "
        "tune's own validation on 16 plants. CMA-ES against Sbplx, mean over the seeds: cost "
        f"{mean(cost_ratios):.4f}x (range {min(cost_ratios):.4f}-{max(cost_ratios):.4f}), "
        f"nominal RMS {mean(rms_ratios):.3f}x, held-out median RMS "
        f"{mean(held_out_ratios):.3f}x.\n")
L.write_text(f"{out}/summary.md", text)
print(text)
L.write_values(out, {
    "seeds": len(seeds),
    "cost_ratio": f"{mean(cost_ratios):.4f}",
    "cost_ratio_range": f"{min(cost_ratios):.4f}-{max(cost_ratios):.4f}",
    "cost_percent": f"{100 * (mean(cost_ratios) - 1):.1f}",
    "nominal_rms_ratio": f"{mean(rms_ratios):.3f}",
    "held_out_rms_ratio": f"{mean(held_out_ratios):.3f}",
    "cmaes_worse_seeds": sum(r > 1 for r in cost_ratios),
    "refined_evaluations": "/".join(str(c) for c in sorted(refined)),
    "sbplx_violating": L.span(violations["sbplx"], fmt=str),
    "cmaes_violating": L.span(violations["cmaes"], fmt=str),
})
