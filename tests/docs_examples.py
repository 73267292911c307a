#!/usr/bin/env python3
"""Runs every example of one documentation page, in the order written, so that an example that
stops working fails the suite.

Contract: every fenced block of a page names its language. Blocks in ```sh are run by bash (set
-e, one script per block, in the page's order) and blocks in ```python by python3, both in a
scratch folder laid out like a fresh clone after the quick start: the repository's folders as
links, a `build/` whose `quadtune` caps the budgets (below), and `runs/tune` from the quick
start's tune. Other languages (text, ini, cmake, slurm, and build for a second build of the
project, which the suite's own build checks) are shown, not run; a fence without a language is
an error, so no example is skipped by accident. In the quick start, `scripts/setup.sh &&` (the
install and build that made this build) and `ctest` (the suite running this test) are left
out.

Budgets: `build/quadtune` in the scratch folder runs the real binary with tune's and pareto's
--budget capped and bench at its smallest, so that a page runs in a minute or so; every other
argument is the example's own.

A copy of a generated file (`<!-- results/.../summary.md -->`, the file's text, `<!-- end -->`)
must equal that file, so that a page cannot keep figures a study no longer writes.

Where the build has no MPI or no Python module (--without mpi,python), the blocks that need them
are skipped, with a line saying so.

usage: docs_examples.py --repo DIR --build DIR --binary QUADTUNE --scratch DIR [--without mpi,python]
       [--quick-start DIR] PAGE.md|quick-start
"""
import argparse
import os
import re
import shutil
import subprocess
import sys

RUN_LANGUAGES = {"sh", "python"}

WRAPPER = r'''#!/usr/bin/env python3
# The documentation test's quadtune: the real binary with the budgets capped.
import os, sys
real = REAL_BINARY
args = sys.argv[1:]
command = args[0] if args else ""

def value(name):
    for i, a in enumerate(args):
        if a == name and i + 1 < len(args):
            return i, args[i + 1]
        if a.startswith(name + "="):
            return i, a.split("=", 1)[1]
    return None, None

def cap(name, limit):
    i, v = value(name)
    if i is None:
        args.extend([name, f"{limit:g}"])
    elif args[i] == name:
        args[i + 1] = f"{min(float(v), limit):g}"
    else:
        args[i] = name + "=" + f"{min(float(v), limit):g}"

def given(name):
    return value(name)[0] is not None or name in args

helping = given("--help") or given("-h")
if not helping and command == "tune" and not given("--resume"):
    cap("--budget", 400)
    if not given("--plot"):
        args.extend(["--plot", "false"])  # Report.page checks the report.
elif not helping and command == "pareto" and not given("--pick") and not given("--resume"):
    cap("--budget", 1200)
    if not given("--plot"):
        args.extend(["--plot", "false"])
elif not helping and command == "bench":
    for option, limit in (("--repetitions", 1), ("--tune-evaluations", 4), ("--tune-scenarios", 2),
                          ("--scaling-pairs", 1), ("--default-tune-fraction", 0.005),
                          ("--robust-tune-fraction", 0.002)):
        cap(option, limit)
os.execv(real, [real] + args)
'''


def blocks(page_text, page_name):
    """The page's fenced blocks as (language, text, line), in order; a fence with no language
    is an error."""
    found = []
    lines = page_text.splitlines()
    i = 0
    while i < len(lines):
        match = re.match(r"^```(.*)$", lines[i])
        if not match:
            i += 1
            continue
        language = match.group(1).strip()
        start = i + 1
        if not language:
            sys.exit(f"{page_name}:{start}: a code block without a language (sh and python run; "
                     "text, ini, cmake, slurm, ... are shown)")
        i += 1
        body = []
        while i < len(lines) and not lines[i].startswith("```"):
            body.append(lines[i])
            i += 1
        if i == len(lines):
            sys.exit(f"{page_name}:{start}: a code block that is never closed")
        found.append((language, "\n".join(body) + "\n", start))
        i += 1
    return found


def check_copies(page_text, page_name, repo):
    """Every `<!-- PATH -->` ... `<!-- end -->` section equals the file at PATH."""
    pattern = re.compile(r"^<!-- ([^ ]+) -->\n(.*?)^<!-- end -->$", re.S | re.M)
    for match in pattern.finditer(page_text):
        path = os.path.join(repo, match.group(1))
        if not os.path.isfile(path):
            sys.exit(f"{page_name}: a copy of {match.group(1)}, which does not exist")
        with open(path) as f:
            if f.read().strip() != match.group(2).strip():
                sys.exit(f"{page_name}: the copy of {match.group(1)} differs from the file; copy "
                         "it again")


def quick_start_lines(text):
    """The quick start's commands without the install and the suite."""
    kept = []
    for line in text.splitlines():
        if line.startswith("ctest "):
            continue
        kept.append(re.sub(r"^scripts/setup\.sh\s*&&\s*", "", line))
    return "\n".join(kept) + "\n"


def make_scratch(repo, build, binary, scratch):
    if os.path.exists(scratch):
        shutil.rmtree(scratch)
    os.makedirs(os.path.join(scratch, "build"))
    for entry in os.listdir(repo):
        if entry in ("build", "runs", ".git") or entry.startswith("build-"):
            continue
        os.symlink(os.path.join(repo, entry), os.path.join(scratch, entry))
    for entry in os.listdir(build):
        if entry != "quadtune":
            os.symlink(os.path.join(build, entry), os.path.join(scratch, "build", entry))
    wrapper = os.path.join(scratch, "build", "quadtune")
    with open(wrapper, "w") as f:
        f.write(WRAPPER.replace("REAL_BINARY", repr(binary)))
    os.chmod(wrapper, 0o755)


def needs_of(language, body):
    """What a block needs beyond the binary: mpi (mpirun), python (the module)."""
    needs = set()
    if "mpirun" in body or "srun" in body:
        needs.add("mpi")
    if language == "python" or "import quadtune" in body or "PYTHONPATH" in body:
        needs.add("python")
    return needs


def run(language, text, where, scratch, env):
    if language == "sh":
        command = ["bash", "-e", "-o", "pipefail", "-c", text]
    else:
        command = [sys.executable, "-c", text]
    print(f"--- {where} ({language})\n{text}", flush=True)
    result = subprocess.run(command, cwd=scratch, env=env)
    if result.returncode != 0:
        sys.exit(f"{where}: the example exited {result.returncode}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repo", required=True)
    parser.add_argument("--build", required=True)
    parser.add_argument("--binary", required=True)
    parser.add_argument("--scratch", required=True)
    parser.add_argument("--without", default="", help="mpi,python: what the build lacks")
    parser.add_argument("--quick-start", help="a scratch folder of --page quick-start, whose "
                        "runs/tune the page starts from instead of running the tune again")
    parser.add_argument("page", help="README.md, docs/NAME.md, or quick-start: the quick "
                        "start's tune alone, for the pages to start from")
    options = parser.parse_args()
    repo, build = os.path.abspath(options.repo), os.path.abspath(options.build)
    scratch = os.path.abspath(options.scratch)
    make_scratch(repo, build, os.path.abspath(options.binary), scratch)
    env = dict(os.environ, HOME=scratch, PYTHONPATH=os.path.join(scratch, "build", "python"),
               PATH=os.path.join(scratch, "build") + os.pathsep + os.environ.get("PATH", ""),
               OMPI_MCA_btl_vader_single_copy_mechanism="none")
    if options.page == "quick-start":
        run("sh", "build/quadtune tune\n", "the quick start's tune", scratch, env)
        return
    with open(os.path.join(repo, options.page)) as f:
        text = f.read()
    page_blocks = blocks(text, options.page)
    check_copies(text, options.page, repo)
    without = {w for w in options.without.split(",") if w}
    if not any(language in RUN_LANGUAGES for language, _, _ in page_blocks):
        print(f"{options.page}: no examples")
        return
    is_readme = options.page == "README.md"
    if not is_readme:
        if options.quick_start:
            shutil.copytree(os.path.join(os.path.abspath(options.quick_start), "runs", "tune"),
                            os.path.join(scratch, "runs", "tune"))
        else:
            run("sh", "build/quadtune tune\n", f"{options.page}: the quick start's tune", scratch,
                env)
    ran = 0
    for language, body, line in page_blocks:
        if language not in RUN_LANGUAGES:
            continue
        needs = needs_of(language, body)
        if needs & without:
            print(f"--- {options.page}:{line}: skipped, the build has no "
                  f"{', '.join(sorted(needs & without))}")
            continue
        if is_readme and ran == 0:
            body = quick_start_lines(body)
        run(language, body, f"{options.page}:{line}", scratch, env)
        ran += 1
    print(f"{options.page}: {ran} examples ran")


if __name__ == "__main__":
    main()
