#!/usr/bin/env python3
"""Renders each command's options, grouped as its --help groups them, into docs/options/CMD.md,
which the command's page (docs/CMD.md) carries as its "Options" section; with --check, only
compares (exit 1 naming the first file that differs), for the test that keeps them current.

usage: /usr/bin/python3 scripts/options_reference.py QUADTUNE [--check] [--out DIR]

QUADTUNE is the binary whose --help is rendered; DIR defaults to docs/options beside this
script. The one value of --help that depends on the machine, --threads' default (the cores), is
written as "cores".
"""
import argparse
import os
import re
import subprocess
import sys

COMMANDS = ["tune", "pareto", "simulate", "sweep", "identify", "export", "bench", "optbench"]
# A group's title: a line at the margin that ends with ':' (boost's "Search:", "tune:", or a
# sentence such as "Gains (each overrides --gains):"), after a blank line or the start.
TITLE = re.compile(r"^\S.*:$")
THREADS = re.compile(r"^(  --threads arg \(=)[0-9]+(\))")


def groups_of(help_text):
    """[(title, lines)] of the help after its usage and description, in order. A group starts
    at a line at the margin after a blank line: "Search:" over its options is a title alone, and
    once groups have begun "Trajectories (--trajectory SPEC): stop-and-go ..." is a title and its
    first line."""
    out, previous_blank = [], True
    lines = help_text.rstrip("\n").splitlines()
    for i, line in enumerate(lines):
        at_margin = previous_blank and line[:1].strip() and not line.startswith("usage:")
        # The first group is the first title over an option ("  -h [ --help ]"): before it
        # come the usage and the description, whose own lists ("Axes:") stay out.
        following = lines[i + 1] if i + 1 < len(lines) else ""
        opens = following.startswith("  -") if not out else following.startswith("  ")
        if at_margin and TITLE.match(line) and opens:
            out.append((line[:-1], []))
        elif at_margin and out and ": " in line:
            title, rest = line.split(": ", 1)
            out.append((title, [rest]))
        elif out:
            out[-1][1].append(THREADS.sub(r"\1cores\2", line))
        previous_blank = not line.strip()
    trimmed = []
    for title, body in out:
        while body and not body[-1].strip():
            body.pop()
        trimmed.append((title, body))
    return trimmed


def render(command, help_text):
    parts = [f"As `quadtune {command} --help` groups them (`scripts/options_reference.py` renders "
             "this section from it).\n"]
    for title, body in groups_of(help_text):
        if not any(line.strip() for line in body):
            continue
        parts.append(f"#### {title}\n\n```text\n" + "\n".join(body) + "\n```\n")
    return "\n".join(parts)


def main():
    parser = argparse.ArgumentParser(description="Renders docs/options/CMD.md from --help.")
    parser.add_argument("quadtune")
    parser.add_argument("--check", action="store_true", help="compare instead of writing")
    parser.add_argument("--out", default=os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                                      "..", "docs", "options"))
    args = parser.parse_args()
    if not args.check:
        os.makedirs(args.out, exist_ok=True)
    for command in COMMANDS:
        result = subprocess.run([args.quadtune, command, "--help"], capture_output=True,
                                text=True, check=False)
        if result.returncode != 0:
            sys.exit(f"options_reference: quadtune {command} --help exited {result.returncode}: "
                     f"{result.stderr.strip()}")
        text = render(command, result.stdout)
        path = os.path.join(args.out, f"{command}.md")
        if args.check:
            try:
                with open(path) as f:
                    current = f.read()
            except OSError:
                current = None
            if current != text:
                sys.exit(f"options_reference: {path} is not what `quadtune {command} --help` "
                         "renders: run scripts/options_reference.py build/quadtune, then copy it "
                         f"into docs/{command}.md's Options section")
        else:
            with open(path, "w") as f:
                f.write(text)
    print(f"options_reference: {len(COMMANDS)} commands "
          f"{'current' if args.check else 'written'} in {os.path.normpath(args.out)}")


if __name__ == "__main__":
    main()
