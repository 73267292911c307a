"""What every quadtune report page shares (scripts/report.py, scripts/identify_report.py): one
self-contained HTML page, its figures inline PNG drawn with matplotlib, its style, its tables'
cells, and the closing script that tells a headless browser whether every figure decoded.

Exit status of a page script: 2 when its input is not what quadtune writes (fail() says which),
3 when matplotlib or numpy is missing (import_plotting()).
"""
import base64
import csv
import html
import io
import os
import sys

plt = np = None  # matplotlib.pyplot and numpy, once import_plotting() has run.


def fail(message):
    print(f"{os.path.basename(sys.argv[0]).split('.tmp-')[0].lstrip('.')}: {message}",
          file=sys.stderr)
    sys.exit(2)


def import_plotting():
    """matplotlib.pyplot and numpy (Agg backend), or exit 3 naming the missing module."""
    global plt, np
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot
        import numpy
    except ImportError as e:
        print(f"{e.name} is not installed for {sys.executable}")
        sys.exit(3)
    plt, np = matplotlib.pyplot, numpy
    return plt, np


def read_table(path):
    """The comment lines (without '# ') and the rows of a CSV as dicts of text."""
    if not os.path.isfile(path):
        fail(f"{path} is not a file")
    comments, lines = [], []
    with open(path) as f:
        for line in f:
            if not lines and line.startswith("#"):
                comments.append(line[1:].strip())
            elif line.strip():
                lines.append(line)
    if not lines:
        fail(f"{path} has no header row")
    return comments, list(csv.DictReader(lines))


def png(fig):
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=80)
    plt.close(fig)
    data = base64.b64encode(buffer.getvalue()).decode("ascii")
    return f'<img class="figure" alt="" src="data:image/png;base64,{data}">'


def png_file(path):
    """A PNG another script drew, inline as the page's own figures are."""
    with open(path, "rb") as f:
        data = base64.b64encode(f.read()).decode("ascii")
    return f'<img class="figure" alt="" src="data:image/png;base64,{data}">'


def line_figure(fig, ax, xlabel, ylabel):
    """A one-axes figure finished: its labels, grid and legend, as inline PNG."""
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    return png(fig)


def number(text, scale=1.0, digits=3):
    try:
        return f"{float(text) * scale:.{digits}g}"
    except ValueError:
        return text


def cells(values, mark=""):
    """Table cells of `values` (text, escaped here), each of class `mark` when given."""
    attribute = f' class="{mark}"' if mark else ""
    return "".join(f"<td{attribute}>{html.escape(v)}</td>" for v in values)


def definition_list(items):
    """<dl> of (name, value) pairs, those whose value is None left out."""
    return "<dl>" + "".join(f"<dt>{k}</dt><dd>{html.escape(str(v))}</dd>" for k, v in items
                            if v is not None) + "</dl>"


def command_sections(entries):
    """Each LABEL=COMMAND entry as a paragraph and the command to copy."""
    out = []
    for entry in entries:
        label, _, command = entry.partition("=")
        out += [f"<p>{html.escape(label)}</p>", f"<pre>{html.escape(command)}</pre>"]
    return out


STYLE = """
body { font-family: sans-serif; max-width: 1300px; margin: 1em auto; padding: 0 1em; }
dl { display: grid; grid-template-columns: max-content auto; gap: 0.2em 1em; }
dt { font-weight: bold; }
dd { margin: 0; }
table { border-collapse: collapse; font-size: 0.85em; margin: 0.5em 0 1.5em; }
th, td { border: 1px solid #bbb; padding: 0.2em 0.4em; text-align: left; }
td:first-child { max-width: 22em; }
td.fail { background: #f4c7c3; color: #a50e0e; font-weight: bold; }
td.violates { background: #fce8b2; }
img.figure { display: block; max-width: 100%; }
pre { background: #f3f3f3; padding: 0.5em; overflow-x: auto; }
"""

# Counts the figures that decoded, once the page has loaded.
SCRIPT = """
window.addEventListener("load", function () {
  var figures = document.querySelectorAll("img.figure");
  var missing = 0;
  figures.forEach(function (f) { if (!f.complete || f.naturalWidth === 0) missing++; });
  document.body.dataset.figures =
      missing === 0 ? "drawn " + figures.length : "missing " + missing;
});
"""


def write_page(path, sections):
    """The page of `sections` (HTML fragments, in order) written to `path`."""
    page = (f'<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">'
            f"<title>quadtune report</title><style>{STYLE}</style></head>\n<body>\n"
            + "\n".join(sections) + f"\n<script>{SCRIPT}</script>\n</body></html>\n")
    with open(path, "w") as f:
        f.write(page)
