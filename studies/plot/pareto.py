"""Tables and figures of studies/pareto.sh: the hypervolume of each run's front against rollouts
(summary.json's hypervolume.by_generation), the final hypervolume per run, the best run.

usage: pareto.py OUT SCRATCH BUDGET SEEDS ALGORITHM...
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

NAMES = {"nsga2": "NSGA-II", "moead": "MOEA/D", "nspso": "NSPSO",
         "weighted-cmaes": "weighted-sum CMA-ES family"}


def main():
    out, scratch, budget, seeds = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4])
    algorithms = sys.argv[5:]
    runs = {}
    for algo in algorithms:
        for seed in range(1, seeds + 1):
            with open(os.path.join(scratch, f"{algo}-{seed}", "summary.json")) as f:
                runs[(algo, seed)] = json.load(f)
    with open(os.path.join(out, "hypervolume.csv"), "w") as f:
        f.write(f"# regenerate: BUDGET={budget} SEEDS={seeds} studies/pareto.sh\n")
        f.write("algorithm,seed,rollouts,hypervolume\n")
        for (algo, seed), s in runs.items():
            for rollouts, hv in s["hypervolume"]["by_generation"]:
                f.write(f"{algo},{seed},{rollouts},{hv!r}\n")
    with open(os.path.join(out, "final.csv"), "w") as f:
        f.write(f"# regenerate: BUDGET={budget} SEEDS={seeds} studies/pareto.sh\n")
        f.write("algorithm,seed,rollouts,hypervolume,front_points,feasible,violating,failed\n")
        for (algo, seed), s in runs.items():
            f.write(f"{algo},{seed},{s['rollouts']},{s['hypervolume']['value']!r},"
                    f"{s['front_points']},{s['feasible_evaluations']},"
                    f"{s['violating_evaluations']},{s['failed_evaluations']}\n")
    best = max(runs, key=lambda k: runs[k]["hypervolume"]["value"])
    with open(os.path.join(out, "best_run.txt"), "w") as f:
        f.write(f"{best[0]}-{best[1]}\n")

    fig, ax = plt.subplots(figsize=(7, 4.5))
    for i, algo in enumerate(algorithms):
        for seed in range(1, seeds + 1):
            points = runs[(algo, seed)]["hypervolume"]["by_generation"]
            ax.plot([p[0] for p in points], [p[1] for p in points], color=f"C{i}",
                    alpha=0.8, label=NAMES.get(algo, algo) if seed == 1 else None)
    ax.set_xlabel("rollouts")
    ax.set_ylabel("hypervolume of the front (reference 10 scales per objective)")
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(out, "hypervolume.png"), dpi=110)

    lines = [f"# Trade-off searches at {budget} rollouts, seeds 1..{seeds}", "",
             "| algorithm | final hypervolume (per seed) | front points | feasible evaluations |",
             "|---|---|---|---|"]
    for algo in algorithms:
        s = [runs[(algo, seed)] for seed in range(1, seeds + 1)]
        lines.append("| {} | {} | {} | {} |".format(
            NAMES.get(algo, algo), ", ".join(f"{r['hypervolume']['value']:.1f}" for r in s),
            ", ".join(str(r["front_points"]) for r in s),
            ", ".join(str(r["feasible_evaluations"]) for r in s)))
    lines += ["", f"Largest final hypervolume: {NAMES.get(best[0], best[0])}, seed {best[1]} "
              "(its front: front.png).", ""]
    with open(os.path.join(out, "summary.md"), "w") as f:
        f.write("\n".join(lines))

    # The numbers results/README.md's prose quotes.
    def median(xs):
        xs = sorted(xs)
        n = len(xs)
        return xs[n // 2] if n % 2 else 0.5 * (xs[n // 2 - 1] + xs[n // 2])
    medians = {a: median([runs[(a, seed)]["hypervolume"]["value"] for seed in range(1, seeds + 1)])
               for a in algorithms}
    order = sorted(algorithms, key=lambda a: -medians[a])
    values = {"budget": str(budget), "seeds": str(seeds),
              "ranking": ", ".join(NAMES.get(a, a) for a in order),
              "best_run": f"{NAMES.get(best[0], best[0])} seed {best[1]}",
              "best_front_points": str(runs[best]["front_points"])}
    for a in algorithms:
        values[f"{a.replace('-', '_')}_median"] = f"{medians[a]:.0f}"
    with open(os.path.join(out, "values.json"), "w") as f:
        json.dump(values, f, indent=1, sort_keys=True)
        f.write("\n")


if __name__ == "__main__":
    sys.exit(main())
