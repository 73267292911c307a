"""Shared helpers of the study plots: reading quadtune's CSV tables, markdown tables, figures.

Everything here is deterministic: the same CSV gives the same markdown and the same PNG bytes
(matplotlib's Agg backend, no timestamps in the metadata).
"""
import csv
import json
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

# One colour per gain set, the same in every figure.
SET_COLOURS = {
    "published": "#d62728",
    "public_95_6": "#9467bd",
    "public_100_5": "#8c564b",
    "public_90_10": "#e377c2",
    "default_tune": "#1f77b4",
    "nominal_tune": "#ff7f0e",
    "robust_worst": "#2ca02c",
    "handout_tune": "#7f7f7f",
    "sigmoid_tune": "#17becf",
    "super-twisting_tune": "#bcbd22",
    "smooth_tune": "#9edae5",
}
SET_NAMES = {
    "published": "published (seed V.B)",
    "public_95_6": "public 95/6",
    "public_100_5": "public 100/5",
    "public_90_10": "public 90/10",
    "default_tune": "default tune",
    "nominal_tune": "nominal tune (1 plant)",
    "robust_worst": "worst-of-plants tune",
    "handout_tune": "handout preset's tune",
    "sigmoid_tune": "sigmoid law's tune",
    "super-twisting_tune": "super-twisting's tune",
    "smooth_tune": "smooth law's tune",
}
# The short names of the sets in the keys of values.json ("def_rms_1000", ...).
SET_KEYS = {"published": "pub", "default_tune": "def", "nominal_tune": "nom",
            "robust_worst": "worst", "handout_tune": "hand"}
ROTOR_LIMIT = 2618.0

plt.rcParams.update({
    "figure.dpi": 100,
    "savefig.dpi": 110,
    "font.size": 9,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "legend.fontsize": 8,
})


def _value(text):
    try:
        return int(text)
    except ValueError:
        pass
    try:
        return float(text)
    except ValueError:
        return text


def read_table(path):
    """(comment lines without '# ', rows as dicts with numbers converted)."""
    comments, lines = [], []
    with open(path, newline="") as f:
        for line in f:
            if line.startswith("#"):
                comments.append(line[1:].strip())
            else:
                lines.append(line)
    rows = [{k: _value(v) for k, v in row.items()} for row in csv.DictReader(lines)]
    return comments, rows


def command_of(comments):
    for c in comments:
        if c.startswith("command: "):
            return c[len("command: "):]
    return ""


def write_csv(path, columns, rows, comments, digits=None):
    """A CSV with '# ' comment lines first; floats in repr (shortest round trip), or to `digits`
    significant digits."""
    def text(v):
        if not isinstance(v, float):
            return v
        return repr(v) if digits is None else f"{v:.{digits}g}"

    with open(path + ".tmp", "w", newline="") as f:
        for c in comments:
            f.write("# " + c + "\n")
        w = csv.writer(f, lineterminator="\n")
        w.writerow(columns)
        for r in rows:
            w.writerow([text(v) for v in r])
    os.replace(path + ".tmp", path)


def write_text(path, text):
    with open(path + ".tmp", "w") as f:
        f.write(text)
    os.replace(path + ".tmp", path)


def md_table(headers, rows, align=None):
    """A GitHub markdown table; `align` a string of 'l'/'r' per column (default: first left)."""
    align = align or "l" + "r" * (len(headers) - 1)
    out = ["| " + " | ".join(headers) + " |",
           "|" + "|".join(":---" if a == "l" else "---:" for a in align) + "|"]
    for r in rows:
        out.append("| " + " | ".join(str(c) for c in r) + " |")
    return "\n".join(out) + "\n"


def sig(x, digits=3):
    """x to `digits` significant digits, plainly (no exponent for ordinary magnitudes)."""
    if isinstance(x, str):
        return x
    if x == 0 or not math.isfinite(x):
        return f"{x:g}"
    magnitude = math.floor(math.log10(abs(x)))
    if magnitude >= 9 or magnitude < -4:
        return f"{x:.{digits - 1}e}"
    if magnitude >= digits:  # A whole number, rounded to `digits` significant digits.
        return f"{round(x, digits - 1 - magnitude):.0f}"
    decimals = max(0, digits - 1 - magnitude)
    return f"{x:.{decimals}f}"


def mm(x):
    return sig(1000.0 * x, 3)


def pct(x):
    return sig(100.0 * x, 3)


def status_text(row):
    if row["status"] == "ok":
        return "ok"
    return f"{row['failure_reason']} at {row['failure_time_s']:.1f} s"


def set_label(name):
    return SET_NAMES.get(name, name)


def set_colour(name):
    return SET_COLOURS.get(name, "black")


def save(fig, path):
    fig.savefig(path, metadata={"Software": None})
    plt.close(fig)


def footer(fig, text):
    """The regenerating command, small, in the bottom right corner of a figure (keep the bottom
    2.5 % of the figure free for it, and put figure legends above that)."""
    fig.text(0.997, 0.003, text, fontsize=6.5, color="0.4", ha="right", va="bottom")


def headroom(ax, share=0.2):
    """Raises the top of the y axis so that the data keep clear of the failure markers."""
    lo, hi = ax.get_ylim()
    if ax.get_yscale() == "log":
        ax.set_ylim(lo, hi * (hi / lo) ** share)
    else:
        ax.set_ylim(lo, hi + (hi - lo) * share)


def mark_failures(ax, x, colour, slot=0, marker="x"):
    """Failed flights as markers along the top edge of `ax` (their metrics cover only the part
    flown, so they are not plotted as values); `slot` stacks several series downwards."""
    if len(x):
        ax.plot(x, [0.965 - 0.045 * slot] * len(x), marker, ms=6, mew=1.8, color=colour,
                transform=ax.get_xaxis_transform(), clip_on=False, ls="none")


def write_values(out, values):
    """The numbers the README's prose quotes, as text: {{study.key}} in studies/results_readme.md
    is replaced by values[key] of results/<study>/values.json."""
    write_text(f"{out}/values.json", json.dumps({k: str(v) for k, v in values.items()},
                                                indent=1, sort_keys=True, ensure_ascii=False) + "\n")


def span(values, fmt=lambda v: sig(v, 2), unit=""):
    """'a–b unit' for the range of `values` (or 'a unit' when they agree at that precision)."""
    lo, hi = fmt(min(values)), fmt(max(values))
    return (lo if lo == hi else f"{lo}–{hi}") + unit


def names(items):
    """'a', 'a and b', 'a, b and c'."""
    items = list(items)
    if len(items) <= 1:
        return "".join(items)
    return ", ".join(items[:-1]) + " and " + items[-1]
