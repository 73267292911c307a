#!/usr/bin/python3
"""Tunes the gains with the quadtune module, flies the best set and the published one on the
tune's scenario, plots both flights against the reference and prints their metrics side by side.

    PYTHONPATH=build/python /usr/bin/python3 examples/tune_and_compare.py --budget 2000

Writes into --out (default runs/example): the tune's files, tracking.png and comparison.json
(each set's `simulate` result without the trace).
"""
import argparse
import json
import os

import matplotlib

matplotlib.use("Agg")  # Files only, no display.
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import quadtune  # noqa: E402

SHOWN = ["status", "rms_position_error_m", "max_position_error_m", "rms_yaw_error_rad",
         "saturation_fraction", "chattering", "cost"]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--budget", type=int, default=2000, help="rollouts of the tune")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--threads", type=int, default=None, help="default: every core")
    parser.add_argument("--out", default="runs/example")
    args = parser.parse_args()

    def progress(done, total, best):
        print(f"\r  {done:>5}/{total} evaluations, best cost {best:.4g}", end="", flush=True)

    summary = quadtune.tune(budget=args.budget, seed=args.seed, threads=args.threads, out=args.out,
                            progress=progress)
    # The tune's costs are over its training plants; the table below is its nominal plant alone.
    print(f"\n{summary['algorithm']}: {summary['evaluations']} evaluations, best cost "
          f"{summary['best_cost']:.4g} against the published set's {summary['published_cost']:.4g} "
          f"on the {summary['scenarios']} training plant(s)")

    # Both sets on the tune's nominal plant (scenario 0: its flight options and cost weights), as
    # `quadtune simulate --config scenario.ini` flies and prices it; with one training plant its
    # cost is the tune's.
    scenario = os.path.join(args.out, "scenario.ini")
    flights = {
        "published": quadtune.simulate(config=scenario, gains="published", trace=True),
        "tuned": quadtune.simulate(config=scenario, gains=summary["best_gains"], trace=True),
    }
    traces = {name: flight.pop("trace") for name, flight in flights.items()}

    print(f"the nominal plant (scenario.ini):\n{'':24}{'published':>14}{'tuned':>14}")
    for key in SHOWN:
        row = [flights[name][key] for name in flights]
        cells = "".join(f"{v:>14.4g}" if isinstance(v, (int, float)) else f"{v:>14}"
                        for v in row)
        print(f"{key:24}{cells}")

    figure, axes = plt.subplots(2, 2, figsize=(11, 7), sharex=True)
    reference = traces["published"]
    for axis, coordinate in zip(axes.flat, "xyz"):
        axis.plot(reference["time_s"], reference[f"{coordinate}_ref_m"], "k--", lw=1,
                  label="reference")
        for name, trace in traces.items():
            axis.plot(trace["time_s"], trace[f"{coordinate}_m"], lw=1, label=name)
        axis.set_ylabel(f"{coordinate} (m)")
    error = axes[1, 1]
    for name, trace in traces.items():
        distance = np.sqrt(sum((trace[f"{c}_m"] - trace[f"{c}_ref_m"]) ** 2 for c in "xyz"))
        error.semilogy(trace["time_s"], np.maximum(distance, 1e-6), lw=1, label=name)
    error.set_ylabel("position error (m)")
    for axis in axes[1]:
        axis.set_xlabel("time (s)")
    axes[0, 0].legend()
    figure.suptitle(f"published against tuned ({summary['evaluations']} evaluations, "
                    f"seed {args.seed})")
    figure.tight_layout()
    png = os.path.join(args.out, "tracking.png")
    figure.savefig(png, dpi=90)

    with open(os.path.join(args.out, "comparison.json"), "w") as f:
        json.dump(flights, f, indent=2)
    print(f"wrote {png} and {os.path.join(args.out, 'comparison.json')}")


if __name__ == "__main__":
    main()
