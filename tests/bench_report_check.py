#!/usr/bin/env python3
"""bench/records/report.md equals what scripts/bench_report.py renders from bench/records/*.json,
so that no figure in the documentation lacks its record.  usage: bench_report_check.py REPO"""
import glob
import os
import subprocess
import sys

repo = sys.argv[1]
records = sorted(glob.glob(os.path.join(repo, "bench", "records", "*.json")))
if not records:
    sys.exit("bench_report_check: no record in bench/records/ (scripts/bench_record.sh adds one)")
rendered = subprocess.run([sys.executable, "-B", os.path.join(repo, "scripts", "bench_report.py"),
                           *records], check=True, capture_output=True, text=True).stdout
with open(os.path.join(repo, "bench", "records", "report.md")) as f:
    if f.read() != rendered:
        sys.exit("bench_report_check: bench/records/report.md is not what the records render: "
                 "run scripts/bench_report.py bench/records/*.json --out bench/records/report.md")
print(f"bench_report_check: report.md renders {len(records)} record(s)")
