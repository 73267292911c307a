"""Study: each gain set's envelope, the edge of what it flies along five axes, and its RMS error
along them.

usage: envelope.py RESULTS_DIR   (speed.csv, step.csv, mass.csv, thrust.csv, wind.csv there)
"""
import sys

import numpy as np

import studylib as L

if len(sys.argv) != 2 or sys.argv[1] in ("-h", "--help"):
    print(__doc__.strip())
    sys.exit(0 if len(sys.argv) == 2 else 2)
out = sys.argv[1]


def step_metres(label):
    return float(label[len("step_"):-1])  # step_0.5m


# Each axis: its table, its column, how a row's value reads as a number, whether milder means a
# smaller value, how it is written, and its label.
AXES = [
    ("speed", "time-scale", float, False, lambda v: f"x{v:.2f}", "handout time scale (smaller: faster)"),
    ("step", "trajectory", step_metres, True, lambda v: f"{v:.1f} m", "sideways step in 1 s (m)"),
    ("mass", "mass-scale", float, True, lambda v: f"x{v:.2f}", "plant mass / model mass"),
    ("thrust", "thrust-coefficient-scale", float, False, lambda v: f"x{v:.2f}",
     "plant kF / model kF (smaller: weaker)"),
    ("wind", "wind-x", float, True, lambda v: f"{v:.2f} m/s", "steady wind along x (m/s)"),
]

tables = {name: L.read_table(f"{out}/{name}.csv")[1] for name, *_ in AXES}
sets = list(dict.fromkeys(r["gains"] for r in tables["speed"]))


def series(rows, column, value_of, s):
    rs = sorted((r for r in rows if r["gains"] == s), key=lambda r: value_of(r[column]))
    x = np.array([value_of(r[column]) for r in rs])
    rms = np.array([1000.0 * r["rms_position_error_m"] for r in rs])
    ok = np.array([r["status"] == "ok" for r in rs])
    return x, rms, ok


def edge(x, rms, ok, milder_is_smaller):
    """The last value of the axis, going away from its mildest end, up to which every value flies,
    and the RMS error there; None when even the mildest fails."""
    order = range(len(x)) if milder_is_smaller else range(len(x) - 1, -1, -1)
    last = None
    for i in order:
        if not ok[i]:
            break
        last = i
    return (x[last], rms[last]) if last is not None else (None, None)


rows, values = [], {}
for s in sets:
    cells = [L.set_label(s)]
    for name, column, value_of, milder_smaller, fmt, _ in AXES:
        x, rms, ok = series(tables[name], column, value_of, s)
        v, e = edge(x, rms, ok, milder_smaller)
        cells.append("none" if v is None else f"{fmt(v)} ({e:.0f} mm)")
        values[f"{s}_{name}"] = "none" if v is None else fmt(v)
    rows.append(cells)
table = L.md_table(["set"] + [label for *_, label in AXES], rows)

fig, axes = L.plt.subplots(1, 5, figsize=(17, 4.2))
for ax, (name, column, value_of, milder_smaller, fmt, label) in zip(axes, AXES):
    failures = []
    for k, s in enumerate(sets):
        x, rms, ok = series(tables[name], column, value_of, s)
        ax.plot(x[ok], rms[ok], "-o", ms=3, color=L.set_colour(s), label=L.set_label(s))
        failures.append((x[~ok], L.set_colour(s), k))
    ax.set_yscale("log")
    L.headroom(ax, 0.35)
    for x_fail, colour, k in failures:
        L.mark_failures(ax, x_fail, colour, k)
    ax.set_xlabel(label)
axes[0].set_ylabel("RMS 3-D position error (mm, log)")
axes[0].invert_xaxis()  # Faster to the right, as the other axes grow harder to the right.
axes[3].invert_xaxis()
axes[0].legend(loc="upper left", fontsize=7)
fig.suptitle("The envelope on the CrazyS plant, noise-free (x along the top edge: the flight "
             "failed there)")
L.footer(fig, "regenerate: studies/envelope.sh")
fig.tight_layout(rect=(0, 0.03, 1, 1))
L.save(fig, f"{out}/envelope.png")

summary = f"""The edge of what each set flies along five axes, each value from the mildest on (the handout at
its own speed, no step beyond 0.1 m, the model's mass and kF, no wind) flown, with the RMS 3-D
error at the edge; `none`: even the mildest value fails. The sets fly with the structure their
gains files name (the tunes: the flight stack's, but for the handout preset's tune and the
published set: the seed's).

{table}
"""
L.write_text(f"{out}/summary.md", summary)
L.write_values(out, values)
