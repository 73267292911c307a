"""Study 5: best-so-far cost against rollouts per optimiser, median and quartiles over seeds.

usage: optimizers.py RESULTS_DIR RUNS_DIR BUDGET SEEDS ALGO...   (runs in RUNS_DIR/<algo>-<seed>/)
"""
import json
import sys

import numpy as np

import studylib as L

out, runs, budget, n_seeds, algorithms = (sys.argv[1], sys.argv[2], int(sys.argv[3]),
                                          int(sys.argv[4]), sys.argv[5:])
seeds = list(range(1, n_seeds + 1))
STEP = 10  # best_so_far.csv keeps every 10th evaluation.

curves, summaries, revision = {}, {}, ""
for a in algorithms:
    for s in seeds:
        comments, rows = L.read_table(f"{runs}/{a}-{s}/history.csv")
        revision = next((c for c in comments if c.startswith("revision")), revision)
        cost = np.array([r["cost"] for r in rows], dtype=float)
        curves[(a, s)] = np.minimum.accumulate(cost)
        with open(f"{runs}/{a}-{s}/summary.json") as f:
            summaries[(a, s)] = json.load(f)

# Every run flies one rollout per evaluation (one scenario), so evaluations = rollouts. A run
# that stops early (converged) keeps its last best for the rest of the budget.
grid = np.arange(STEP, budget + 1, STEP)
rows = []
for a in algorithms:
    for s in seeds:
        c = curves[(a, s)]
        for n in grid:
            rows.append([a, s, int(n), float(c[min(n, len(c)) - 1])])
L.write_csv(f"{out}/best_so_far.csv", ["algorithm", "seed", "rollouts", "best_cost"], rows,
            [f"best cost so far against rollouts, every {STEP}th, from runs/studies/optimizers/"
             f"budget{budget}/<algorithm>-<seed>/history.csv",
             f"runs: quadtune tune --scenarios 1 --validation-plants 0 --algo ALGORITHM "
             f"--seed SEED --budget {budget}",
             revision, "regenerate: studies/optimizers.sh"])

_, reflown = L.read_table(f"{out}/final_reflown.csv")
reflown = {r["gains"]: r for r in reflown}
final_rows = []
for a in algorithms:
    for s in seeds:
        sm, r = summaries[(a, s)], reflown[f"{a}-{s}"]
        final_rows.append([a, s, len(curves[(a, s)]), float(curves[(a, s)][-1]),
                           float(sm["published_cost"]), sm.get("stop_reason", ""), r["cost"],
                           r["failed_flights"]])
L.write_csv(f"{out}/final.csv",
            ["algorithm", "seed", "evaluations", "best_cost", "published_cost", "stop_reason",
             "reflown_cost_seed0", "reflown_failed"], final_rows,
            ["per run: evaluations used, best cost found, the published set's cost, why it "
             "stopped, and the best gains re-flown by sweep (final_reflown.csv; the nominal "
             "plant is noise-free, so a re-flown cost equals the run's)",
             f"runs: quadtune tune --scenarios 1 --validation-plants 0 --algo ALGORITHM "
             f"--seed SEED --budget {budget}",
             revision,
             "regenerate: studies/optimizers.sh"])


def quartiles(values):
    return np.percentile(values, [25, 50, 75], method="linear")


published = float(np.median([summaries[(a, s)]["published_cost"] for a in algorithms for s in seeds]))
TARGET = round(published / 2, 1)  # A cost worth having: about half the published set's.
stats = {}
for a in algorithms:
    best = np.array([curves[(a, s)][-1] for s in seeds])
    again = np.array([reflown[f"{a}-{s}"]["cost"] for s in seeds])
    half = np.array([curves[(a, s)][min(budget // 4, len(curves[(a, s)])) - 1] for s in seeds])
    # Rollouts until the best cost first falls below TARGET (inf if never): the median over seeds.
    reach = [np.argmax(curves[(a, s)] < TARGET) + 1 if (curves[(a, s)] < TARGET).any() else np.inf
             for s in seeds]
    stats[a] = dict(q=quartiles(best), best=best, again=quartiles(again), again_all=again,
                    quarter=np.median(half), evals=np.median([len(curves[(a, s)]) for s in seeds]),
                    reach=np.median(reach), reached=sum(np.isfinite(reach)))
order = sorted(algorithms, key=lambda a: stats[a]["q"][1])

# Convergence, one panel per algorithm: each seed faint, the median bold, the quartile band, and
# CMA-ES's median dashed for comparison.
cols = 4
nrows = (len(order) + cols - 1) // cols
fig, axes = L.plt.subplots(nrows, cols, figsize=(13, 2.6 * nrows + 0.8), sharex=True, sharey=True,
                           squeeze=False)
x = np.arange(1, budget + 1)


def padded(c):
    return np.concatenate([c, np.full(budget - len(c), c[-1])]) if len(c) < budget else c[:budget]


matrix = {a: np.stack([padded(curves[(a, s)]) for s in seeds]) for a in algorithms}
lo = min(stats[a]["q"][0] for a in algorithms)
for k, a in enumerate(order):
    ax = axes[k // cols][k % cols]
    m = matrix[a]
    q1, med, q3 = np.percentile(m, [25, 50, 75], axis=0, method="linear")
    for row in m:
        ax.plot(x, row, color="0.6", lw=0.5)
    ax.fill_between(x, q1, q3, color="#1f77b4", alpha=0.3, lw=0)
    ax.plot(x, med, color="#1f77b4", lw=1.6, label="median (band: quartiles)")
    if "cmaes" in matrix and a != "cmaes":
        ax.plot(x, np.median(matrix["cmaes"], axis=0), "k--", lw=0.9, label="CMA-ES median")
    ax.axhline(published, color="#d62728", lw=0.8, ls=":", label="published set")
    ax.set_title(f"{a}: median {stats[a]['q'][1]:.3f}", fontsize=9)
    ax.set_ylim(lo * 0.95, published * 1.25)
    ax.set_xscale("log")
    if k % cols == 0:
        ax.set_ylabel("best cost so far")
    if k // cols == nrows - 1:
        ax.set_xlabel("rollouts (log)")
for k in range(len(order), nrows * cols):
    axes[k // cols][k % cols].axis("off")
axes[0][1].legend(loc="upper right", fontsize=7)
fig.suptitle(f"Best cost against rollouts, {len(seeds)} seeds per optimiser, budget {budget} "
             "(grey: each seed; sorted by final median)")
L.footer(fig, f"regenerate: BUDGET={budget} SEEDS={n_seeds} studies/optimizers.sh")
fig.tight_layout(rect=(0, 0.025, 1, 1))
L.save(fig, f"{out}/convergence.png")

# Final best per optimiser: the run's best and re-flown by sweep.
fig, ax = L.plt.subplots(figsize=(11, 4.2))
pos = np.arange(len(order))
ax.boxplot([stats[a]["best"] for a in order], positions=pos - 0.18, widths=0.3, whis=(0, 100),
           patch_artist=True, boxprops=dict(facecolor="#aec7e8"), medianprops=dict(color="k"))
ax.boxplot([stats[a]["again_all"] for a in order], positions=pos + 0.18, widths=0.3, whis=(0, 100),
           patch_artist=True, boxprops=dict(facecolor="#ffbb78"), medianprops=dict(color="k"))
ax.axhline(published, color="#d62728", lw=0.8, ls=":")
ax.set_xticks(pos, order)
ax.set_ylabel("cost")
ax.set_ylim(lo * 0.95, published * 1.1)
ax.legend([L.plt.Rectangle((0, 0), 1, 1, fc="#aec7e8"), L.plt.Rectangle((0, 0), 1, 1, fc="#ffbb78"),
           L.plt.Line2D([], [], color="#d62728", ls=":")],
          ["best found", "best gains re-flown by sweep", "published set"],
          loc="upper left")
ax.set_title(f"Final best cost after {budget} rollouts over {len(seeds)} seeds "
             "(box: quartiles, whiskers: min and max)")
L.footer(fig, f"regenerate: BUDGET={budget} SEEDS={n_seeds} studies/optimizers.sh")
fig.tight_layout(rect=(0, 0.025, 1, 1))
L.save(fig, f"{out}/final.png")

table_rows = [[a, L.sig(stats[a]["quarter"], 4), L.sig(stats[a]["q"][1], 4),
               f"{L.sig(stats[a]['q'][0], 4)} – {L.sig(stats[a]['q'][2], 4)}",
               f"{L.sig(stats[a]['best'].min(), 4)} – {L.sig(stats[a]['best'].max(), 4)}",
               L.sig(stats[a]["again"][1], 4),
               (f"{stats[a]['reach']:.0f}" if np.isfinite(stats[a]["reach"]) else "–")
               + f" ({stats[a]['reached']} of {len(seeds)})",
               f"{stats[a]['evals']:.0f}"] for a in order]
table = L.md_table(["optimiser", f"median best after {budget // 4}", f"median best after {budget}",
                    "quartiles", "min – max", "median re-flown",
                    f"median rollouts to J < {TARGET:g} (seeds that got there)",
                    "median rollouts used"], table_rows)
best_a, worst_a = order[0], order[-1]
lines = [f"- Budget {budget} rollouts, {len(seeds)} seeds, on the nominal plant (noise-free); the "
         f"published set costs {published:.3g} there. Best median: {best_a} ({stats[best_a]['q'][1]:.3f}); worst: {worst_a} "
         f"({stats[worst_a]['q'][1]:.3f}).",
         "- Ranking by median final cost: " + ", ".join(order) + "."]
summary = table + "\n" + "\n".join(lines) + "\n"
L.write_text(f"{out}/summary.md", summary)
print(summary)

# The numbers the README's prose quotes.
NAMES = {"cmaes": "CMA-ES", "random": "random search", "bobyqa": "BOBYQA", "cobyla": "COBYLA",
         "sbplx": "Sbplx", "neldermead": "Nelder-Mead", "praxis": "PRAXIS", "crs2": "CRS2",
         "isres": "ISRES", "esch": "ESCH", "direct-l": "DIRECT-L", "mlsl": "MLSL"}


def reach_text(a):
    return f"{stats[a]['reach']:.0f}" if np.isfinite(stats[a]["reach"]) else "never"


top = order[:3]
top_reach = [stats[a]["reach"] for a in top if np.isfinite(stats[a]["reach"])]
runs_best = min(((a, s) for a in algorithms for s in seeds), key=lambda k: curves[k][-1])
values = {
    "budget": str(budget),
    "seeds": str(len(seeds)),
    "top3": L.names(NAMES[a] for a in top),
    "top3_reach": L.span(top_reach, lambda v: f"{v:.0f}") if top_reach else "never",
    "top3_final": L.span([stats[a]["q"][1] for a in top], lambda v: f"{v:.2f}"),
    "ranking": ", ".join(NAMES[a] for a in order),
    "best_run": f"{NAMES[runs_best[0]]} seed {runs_best[1]}, {curves[runs_best][-1]:.3f}",
    "published": f"{published:.2f}",
    "target": f"{TARGET:g}",
    "max_reflown_gap": f"{100 * max(abs(reflown[f'{a}-{s}']['cost'] / curves[(a, s)][-1] - 1) for a in algorithms for s in seeds):.1f} %",
    "median_reflown_gap": f"{100 * np.median([abs(reflown[f'{a}-{s}']['cost'] / curves[(a, s)][-1] - 1) for a in algorithms for s in seeds]):.1f} %",
    "never_below": L.names(NAMES[a] for a in order if stats[a]["reached"] == 0) or "none",
    "same_every_seed": L.names(NAMES[a] for a in order if stats[a]["best"].min() == stats[a]["best"].max())
    or "none",
    "differ_by_seed": L.names(NAMES[a] for a in order if stats[a]["best"].min() != stats[a]["best"].max())
    or "none",
    "worst": NAMES[order[-1]],
    "worst_final": f"{stats[order[-1]]['q'][1]:.2f}",
}
for a in algorithms:
    k = a.replace("-", "")
    values[f"{k}_final"] = f"{stats[a]['q'][1]:.3f}"
    values[f"{k}_reach"] = reach_text(a)
    values[f"{k}_reached"] = f"{stats[a]['reached']} of {len(seeds)}"
    values[f"{k}_evals"] = f"{stats[a]['evals']:.0f}"
    values[f"{k}_rank"] = str(order.index(a) + 1)
    values[f"{k}_spread"] = f"{stats[a]['q'][2] - stats[a]['q'][0]:.3f}"
L.write_values(out, values)
