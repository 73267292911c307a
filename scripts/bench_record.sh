#!/usr/bin/env bash
# Records this machine's bench: runs `quadtune bench --json` RUNS times (default 3) and writes
# bench/records/<date>_<cpu>.json with the machine (CPU model, cores, kernel), the date, the
# binary's revision and every run's figures; then renders bench/records/report.md
# (scripts/bench_report.py), which docs/bench.md carries. Run it on a quiet machine: the flights
# are timed in CPU time, the tunes by the wall clock.
# usage: scripts/bench_record.sh [RUNS]   (QUADTUNE=... another binary than build/quadtune)
set -euo pipefail
if [[ "${1:-}" == "--help" || "${1:-}" == "-h" ]]; then sed -n '2,/^[^#]/s/^# \{0,1\}//p' "$0"; exit 0; fi
cd "$(dirname "$0")/.."
runs=${1:-3}
if ! [[ $runs =~ ^[1-9][0-9]*$ ]]; then
  echo "bench_record: RUNS must be a positive whole number, not '$runs'" >&2
  exit 2
fi
quadtune=${QUADTUNE:-build/quadtune}
model=$(awk -F': ' '/^model name/ {print $2; exit}' /proc/cpuinfo)
family=$(awk -F': ' '/^cpu family/ {print $2; exit}' /proc/cpuinfo)
number=$(awk -F': ' '/^model\t/ {print $2; exit}' /proc/cpuinfo)
cpu="$model (family $family, model $number)"
slug=$(echo "$model-$family-$number" | tr -cs 'A-Za-z0-9' '-' | sed 's/-$//' | cut -c1-40)
day=$(date -u +%Y-%m-%d)
out=bench/records/${day}_${slug}.json
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
for ((i = 1; i <= runs; i++)); do
  echo "bench_record: run $i of $runs" >&2
  "$quadtune" bench --json > "$scratch/run_$i.json"
done
python3 - "$out" "$cpu" "$day" "$scratch" "$runs" <<'PY'
import json, os, platform, sys
out, cpu, day, scratch, runs = sys.argv[1:6]
record = {"machine": {"cpu": cpu, "cores": os.cpu_count(), "kernel": platform.release()},
          "date": day,
          "runs": [json.load(open(os.path.join(scratch, f"run_{i}.json")))
                   for i in range(1, int(runs) + 1)]}
record["revision"] = record["runs"][0].get("revision", "unknown")
tmp = out + ".tmp"
with open(tmp, "w") as f:
    json.dump(record, f, indent=1, sort_keys=True)
    f.write("\n")
os.replace(tmp, out)
print(f"bench_record: wrote {out}", file=sys.stderr)
PY
python3 scripts/bench_report.py bench/records/*.json --out bench/records/report.md
