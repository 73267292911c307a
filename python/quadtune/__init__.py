"""quadtune from Python: fly, sweep and tune the seed's sliding-mode controller in-process.

Every function builds the argument vector the `quadtune` command line would parse and runs the
same command function (no copy of its options lives here), so results are the CLI's bit for bit:

    simulate(plant="design", kd=5, noise_position=1e-3)
        is  quadtune simulate --plant=design --kd=5 --noise-position=0.001 --json

Options are the CLI's with underscores for dashes; True gives a switch alone (`polish=True` is
`--polish`; on an option that takes a value, `out=True`, it is the CLI's usage error), False gives
`--name=false`, a list or tuple repeats the option (`vary=[...]`), None leaves it out, and floats
are passed in their shortest round-trip form. Usage errors raise
ValueError and failures at run time RuntimeError, each with the CLI's message.

The law on the four surfaces is the CLI's too: `simulate(controller="super-twisting", alpha1=2)`.
A dict of gains is the `gains` object of simulate's JSON: the 14, and for a law other than the
seed's its name under "controller" and its own gains (`controllers()` lists them).
"""

import csv
import json
import os
import re
import signal
import sys
import tempfile

from . import _quadtune

__version__ = _quadtune.version
revision = _quadtune.revision

__all__ = ["fly", "simulate", "sweep", "tune", "Problem", "Tuner", "Pareto", "run", "gain_sets",
           "gain_names", "controllers", "default_gains", "read_gains", "write_gains", "read_trace",
           "read_sweep", "arguments"]


def _word(value):
    if isinstance(value, float):
        return float.__repr__(value)  # Shortest round trip, also for numpy's float64.
    if isinstance(value, os.PathLike):
        return os.fspath(value)
    return str(value)


def arguments(**options):
    """The command-line words for `options`, as the functions below pass them."""
    words = []
    for name, value in options.items():
        if value is None:
            continue
        flag = "--" + name.replace("_", "-")
        if isinstance(value, bool):
            words.append(flag if value else flag + "=false")
        elif isinstance(value, (list, tuple)):
            words.extend(f"{flag}={_word(item)}" for item in value)
        else:
            words.append(f"{flag}={_word(value)}")
    return words


def _gain_options(gains, options):
    """`options` with the gains: a dict of a law's gains as the per-gain options (which win over
    --gains) and its "controller", which must agree with a controller= option; else --gains."""
    if gains is None:
        return dict(options)
    if not isinstance(gains, dict):
        return dict(options, gains=gains)
    law = gains.get("controller", "seed")
    missing = [name for name in gain_names(law) if name not in gains]
    if missing:
        raise ValueError(f"the gains lack {', '.join(missing)}: give all {len(gain_names(law))} "
                         f"of the {law} controller")
    asked = options.get("controller")
    if asked is not None and asked != law:
        raise ValueError(f"the gains are for the {law} controller, not for the {asked} controller "
                         f"that controller= names")
    return dict(options, **gains)


def _run(command, words, progress=None):
    """Runs a command; returns its stdout. Passes its stderr notes on to sys.stderr.

    A Ctrl-C that comes after the command has finished (its files written) raises its
    KeyboardInterrupt with the output kept: printed on sys.stdout, and as the exception's
    `output`."""
    code, out, err, callback_error, late_interrupt = _quadtune.run(command, words, progress)
    out, err = out.decode(), err.decode()
    lines = err.splitlines()
    if code == 0:
        sys.stderr.write(err)
        if late_interrupt is not None:
            sys.stdout.write(out)
            if isinstance(late_interrupt, KeyboardInterrupt):
                late_interrupt.args = (f"quadtune {command}: interrupted after it had finished: "
                                       "every file it wrote is complete, its output is above",)
            late_interrupt.output = out
            raise late_interrupt
        return out
    # A stopped command's last line says why and what it left.
    message = lines[-1] if lines else f"quadtune {command}: stopped"
    sys.stderr.write("".join(line + "\n" for line in lines[:-1]))
    if callback_error is not None:
        raise callback_error
    if code == 128 + signal.SIGINT:
        raise KeyboardInterrupt(message)
    if code > 128:  # Another signal: let the process's own disposition of it act, as in the CLI.
        signal.raise_signal(code - 128)
    raise RuntimeError(message)


def run(command, *, progress=None, **options):
    """Any quadtune command (`run("export", format="json")`, `run("optbench", dim=2, json=True)`);
    returns what it prints on stdout."""
    return _run(command, arguments(**options), progress)


def read_trace(path):
    """A trace CSV written by simulate --trace, as a dict of column -> 1-D float64 array."""
    return _quadtune.read_trace(os.fspath(path))


def simulate(plant=None, gains=None, *, trace=False, **options):
    """Flies once; returns the dict of `quadtune simulate --json`.

    plant: "crazys" or "design" (None: the CLI's default, crazys). gains: "published", a gains
    file, or a dict of gains (the 14, or a law's with "controller"; None: the CLI's default,
    published); left out unless given, so that a config= file can set them as on the command
    line. controller= and the laws' own gains (alpha1=...) are options as on the command line.
    trace: True, or a file name to keep the CSV there, adds "trace": {column: float64 array} to
    the result.
    """
    words = arguments(plant=plant, **_gain_options(gains, options))
    with tempfile.TemporaryDirectory(prefix="quadtune-") as scratch:
        trace_path = None
        if trace is not False and trace is not None:
            trace_path = os.path.join(scratch, "trace.csv") if trace is True else os.fspath(trace)
            words += arguments(trace=trace_path)
        result = json.loads(_run("simulate", words + ["--json"]))
        if trace_path is not None:
            result["trace"] = read_trace(trace_path)
    return result


def fly(plant=None, gains=None, *, trace=False, **options):
    """Flies once through the library (no command line, no files); returns what simulate returns:
    the dict of `quadtune simulate --json`, with "trace": {column: float64 array} when trace is
    True. The same options as simulate, the same values bit for bit; the trace's columns are
    those of a trace file. (simulate(trace="file.csv") writes the file; fly keeps the trace in
    memory.)"""
    text, columns = _quadtune.fly(arguments(plant=plant, **_gain_options(gains, options)),
                                  bool(trace))
    result = json.loads(text)
    if columns is not None:
        result["trace"] = columns
    return result


_INTEGER = re.compile(r"[-+]?[0-9]+\Z")


def _number(text):
    try:
        return float(text)
    except ValueError:
        return None


def _typed_columns(rows):
    """Each column as int if every value is an integer, else float if every value is a number,
    else text (as pandas reads a CSV)."""
    if not rows:
        return rows
    for name in rows[0]:
        values = [row[name] for row in rows]
        if all(_INTEGER.match(v) for v in values):
            convert = int
        elif all(_number(v) is not None for v in values):
            convert = float
        else:
            continue
        for row in rows:
            row[name] = convert(row[name])
    return rows


def read_sweep(path):
    """A sweep CSV as a list of dicts, one per row, below its comment lines."""
    with open(path, newline="") as f:
        lines = [line for line in f if not line.startswith("#")]
    return _typed_columns([dict(row) for row in csv.DictReader(lines)])


def sweep(*, out=None, progress=None, gains=None, **options):
    """Flies a grid (`vary=["kd=0.5:20:9", ...]`, a law's own gains too: `controller="smooth",
    vary=["eps1=0.1,1"]`); returns its rows as dicts, as `quadtune sweep` writes them, and keeps
    the CSV at `out` when given. gains as for simulate. progress(points_done, points, nan) is
    called after each batch; an exception from it (or Ctrl-C) abandons the sweep."""
    with tempfile.TemporaryDirectory(prefix="quadtune-") as scratch:
        path = os.fspath(out) if out is not None else os.path.join(scratch, "sweep.csv")
        _run("sweep", arguments(out=path, **_gain_options(gains, options)), progress)
        return read_sweep(path)


def tune(*, progress=None, gains=None, **options):
    """Tunes; returns the run's summary.json as a dict (best_gains among its keys). gains (the
    start) as for simulate; controller= tunes another law with its own gains.

    progress(evaluations, planned, best_cost) is called after each batch. Ctrl-C (SIGINT), or an
    exception raised by progress, stops the run as the CLI's SIGINT does: the batch in flight
    finishes, every file in the output folder is complete, and the exception (KeyboardInterrupt
    for Ctrl-C) is raised. tune(resume=DIR) then continues it to the files of an uninterrupted
    run.
    """
    folder = options.get("resume") or options.get("out") or _quadtune.tune_default_out()
    _run("tune", arguments(**_gain_options(gains, options)), progress)
    with open(os.path.join(os.fspath(folder), "summary.json")) as f:
        return json.load(f)


class Problem:
    """tune's training problem, for an optimiser of your own (Optuna, pycma, Nevergrad, ...).

    Problem(**options) takes tune's options (the defaults: the default tune's twelve training
    scenarios, its cost and its tracking scales, taken from the start gains' flights) and builds
    the problem `quadtune tune` would search; gains= is the start (as for simulate: its law and
    structure are every row's). evaluate(X) flies each row of X (n x len(names), or one row) on
    every training scenario with the GIL released, on `threads` threads, and returns the costs
    tune's search would record for those gains, bit for bit; evaluate(X, details=True) returns a
    dict of arrays: the cost, its terms, and the flights' mean metrics. A Problem evaluates one
    batch at a time (a second thread's call raises RuntimeError; give each thread its own).
    names, start, lower, upper, log_scaled: the gains in file order, the start, tune's bounds and
    which of them tune searches in log space. Options that choose how a tune runs (out, resume,
    plot) are refused; those of the search (budget, algo) are read and do nothing here.
    """

    def __init__(self, *, gains=None, **options):
        self._problem = _quadtune.Problem(arguments(**_gain_options(gains, options)))

    def evaluate(self, x, details=False):
        return self._problem.evaluate(x, details)

    def __getattr__(self, name):
        if name in ("names", "start", "lower", "upper", "log_scaled", "scenarios",
                    "tracking_scales", "threads", "evaluations", "last_evaluator_seconds"):
            return getattr(self._problem, name)
        raise AttributeError(name)


class Tuner:
    """tune's search as an object, through the library: no command line, no files.

    Tuner(**options) takes tune's options (gains= is the start, as for simulate; those that keep
    a run on disk, out, resume and plot, are refused) and builds the search `quadtune tune` would
    run. run(observer=None) searches with the GIL released and returns a dict: best_gains,
    best_cost, best_terms, evaluations, rollouts, stopped_early, search and refine (how each
    stopped) and history ({"cost": n, "gains": n x len(names)} arrays, in evaluation order). The
    best gains are those `quadtune tune` writes for the same options, bit for bit, on any thread
    count (tune then also flies the validation and writes the run's files).

    observer(evaluations, planned, best_cost) is called after each batch. Returning False stops
    the search between batches (stopped_early); an exception it raises, or Ctrl-C, stops it and
    is raised from run(). The observer may call the package (fly, Problem.evaluate, a command);
    a Tuner runs one search at a time, and a second run() while one runs raises RuntimeError.
    """

    def __init__(self, *, gains=None, **options):
        self._tuner = _quadtune.Tuner(arguments(**_gain_options(gains, options)))

    def run(self, observer=None):
        return self._tuner.run(observer)

    def __getattr__(self, name):
        if name in ("names", "planned", "threads"):
            return getattr(self._tuner, name)
        raise AttributeError(name)


class Pareto:
    """pareto's trade-off search as an object, through the library: no command line, no files.

    Pareto(**options) takes pareto's options (algo, objectives, population, budget or
    generations, hv_reference, seed, threads, and tune's flight, training-plant, cost and
    searched-gain options; gains= is the start, as for simulate; out, resume, plot and mark,
    which keep a run on disk or fly sets beside it, are refused) and builds the search
    `quadtune pareto` would run. run(observer=None) searches with the GIL released and returns a
    dict: "front" and "all" (every evaluation, in index order), each a dict of columns with a row
    per point: index, generation, feasibility (feasible, violating, failed), feasible (bool),
    failed_flights, violating_flights, objectives (n x len(objectives), physical units, the
    columns objective_columns of all.csv), fitness (what the search minimised: the scaled
    objectives, or the penalty of an infeasible point in every coordinate) and gains (n x
    len(names)); gain_names, objective_names, hypervolume (the front's), history (per
    generation: generation, evaluations, rollouts, hypervolume, front_size), evaluations,
    rollouts, generations and stopped_early. The front and all are front.csv's and all.csv's
    rows for the same options, bit for bit, on any thread count (pareto then also validates the
    front on held-out plants and writes the run's files).

    observer(generations, evaluations, hypervolume, front_size) is called after the initial
    population (generations 0) and after each generation; the hypervolume is NaN for more than
    four objectives, where pareto keeps none per generation either. Returning False stops the
    search before the next generation (stopped_early; None and True go on, as for Tuner); an exception it raises, or Ctrl-C,
    stops it and is raised from run(). A Pareto runs one search at a time, and a second run()
    while one runs raises RuntimeError.
    """

    def __init__(self, *, gains=None, **options):
        self._pareto = _quadtune.Pareto(arguments(**_gain_options(gains, options)))

    def run(self, observer=None):
        return self._pareto.run(observer)

    def __getattr__(self, name):
        if name in ("names", "objectives", "objective_columns", "planned", "generations",
                    "population", "reference", "threads"):
            return getattr(self._pareto, name)
        raise AttributeError(name)


def gain_names(controller="seed"):
    """The gains of a law in file order: the 14 in index order (kp, kd, k1..k4, lambda1..lambda4,
    b1..b4), then the law's own (super-twisting: alpha1..alpha4, beta1..beta4)."""
    return _quadtune.gain_names(controller)


def controllers():
    """The laws of controller=: name -> its own gains -> {"default", "neutral", "lower", "upper"
    (the tuner's bounds), "log_scaled", "law" (1..4: z, roll, pitch, yaw)}; the seed's has none."""
    return _quadtune.controllers()


def default_gains(controller="seed"):
    """The gains `simulate(controller=...)` flies: the published set and the law's defaults."""
    return _quadtune.default_gains(controller)


def gain_sets():
    """The named gain sets (published and the other public sets): name -> dict of 14 gains."""
    return _quadtune.gain_sets()


def read_gains(path):
    """A gains file (as tune's best_gains.ini) as a dict: the 14 gains, and for a law other than
    the seed's its "controller" and its own gains."""
    return _quadtune.read_gains(os.fspath(path))


def write_gains(path, gains, comments=()):
    """Writes a dict of gains (the 14, or a law's with "controller") as a gains file
    (atomically), readable by --gains (with that --controller)."""
    _quadtune.write_gains(os.fspath(path), dict(gains), list(comments))
