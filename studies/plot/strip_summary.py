"""Copies a tune's summary.json without what varies from run to run (wall time, thread count),
with the paths of the scratch folder replaced by the results folder.

usage: strip_summary.py SUMMARY.json FROM_DIR TO_DIR > OUT.json
"""
import json
import sys

path, old, new = sys.argv[1:4]
with open(path) as f:
    summary = json.load(f)
for key in ("wall_time_s", "threads"):
    summary.pop(key, None)
for key, value in summary.items():
    if isinstance(value, str):
        summary[key] = value.replace(old, new)
summary["regenerate"] = "studies/tuned_sets.sh"
json.dump(summary, sys.stdout, indent=2)
sys.stdout.write("\n")
