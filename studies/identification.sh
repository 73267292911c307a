#!/usr/bin/env bash
# Study 10: tune for the vehicle you have. (1) Gains tuned on the crazys plant flown on the
# crazyflie plant (a real Crazyflie's published identification: a hundredth of CrazyS's rotor
# drag, 0.072 s motors, thrust-to-weight 1.95) and the other way round, beside the published
# set. On each plant the controller's model is that plant's vehicle (--model-file), as a user
# who weighed and measured the vehicle would have it. (2) Identify, then tune: a perturbed CrazyS
# plant (hidden from the tuner) flies the published set once; quadtune identify fits mass,
# inertia, motor time constants and rotor drag to that trace; a tune on the identified plant and
# a tune on the nominal plant, at the same budget, then fly the true plant.
# Writes $OUT (default results/identification/): cross_plant.csv, identified.ini,
# identification.json, identify_then_tune.csv, summary.md, values.json (the numbers the
# README's prose quotes). BUDGET (rollouts per tune, default
# 16000, the default tune's) sets the cost: four tunes and one identification of the 70 s
# flight (the identification alone 41 s of CPU and 1.7 GB; see results/README.md for the
# study's run time).
set -euo pipefail
source "$(dirname "$0")/common.sh"

BUDGET=${BUDGET:-16000}
OUT=${OUT:-results/identification}
work=$SCRATCH/identification
mkdir -p "$OUT" "$work"
plants=$REPO/plants

# The hidden plant: crazys with mass +10 %, inertia -20 % / -20 % / +15 %, motor lag up x1.3 and
# down x0.8, rotor drag x1.25 (each within what a Gazebo model and a vehicle can differ by).
sed -e 's/^mass = .*/mass = 0.0297/' \
    -e 's/^inertia-xx = .*/inertia-xx = 1.3257368e-05/' \
    -e 's/^inertia-yy = .*/inertia-yy = 1.3257368e-05/' \
    -e 's/^inertia-zz = .*/inertia-zz = 3.36508998e-05/' \
    -e 's/^motor-time-constant-up = .*/motor-time-constant-up = 0.01625/' \
    -e 's/^motor-time-constant-down = .*/motor-time-constant-down = 0.02/' \
    -e 's/^rotor-drag-coefficient = .*/rotor-drag-coefficient = 0.000100803500/' \
    -e '1i # The hidden plant of studies/identification.sh: crazys, perturbed.' \
    "$plants/crazys.ini" > "$work/true_plant.ini"

tune() {  # tune NAME OPTIONS...: a tune at the study's budget into $work/NAME, reused when done.
  local name=$1
  shift
  if [[ ! -f $work/$name/summary.json ]] || ! grep -q '"complete": true' "$work/$name/summary.json"; then
    run "$QUADTUNE" tune --budget "$BUDGET" --threads "$THREADS" --overwrite \
      --out "$work/$name" "$@" > "$work/$name.log"
  fi
}

# (1) Across plants.
tune crazys
tune crazyflie --plant crazyflie --model-file "$plants/crazyflie.ini"
fly() {  # fly GAINS PLANT_OPTIONS...: one JSON line of the flight's metrics.
  local gains=$1
  shift
  "$QUADTUNE" simulate --json --gains "$gains" "$@" | tr -d '\n'
  echo
}
{
  for gains in published "$work/crazys/best_gains.ini" "$work/crazyflie/best_gains.ini"; do
    echo "crazys $gains $(fly "$gains")"
    echo "crazyflie $gains $(fly "$gains" --plant crazyflie --model-file "$plants/crazyflie.ini")"
  done
} > "$work/cross_plant.jsonl"

# (2) Identify, then tune.
run "$QUADTUNE" simulate --overwrite --plant-file "$work/true_plant.ini" --trace "$work/true_flight.csv" \
  > /dev/null
run "$QUADTUNE" identify --overwrite --trace "$work/true_flight.csv" --fit mass,inertia,motor-time-constant,drag \
  --out "$OUT/identified.ini" --report "$work/identified.html" --json > "$OUT/identification.json"
tune identified --plant-file "$OUT/identified.ini"
# The default's rotor-limit budget (16.5 % of steps on the nominal plant) was set for crazys; a
# heavier vehicle cannot track as tightly within it. The same tune without the budget shows what
# the identified plant buys at the saturation the nominal tune runs into on the true plant.
tune identified_no_budget --plant-file "$OUT/identified.ini" --nominal-saturation-limit 1
{
  for gains in published "$work/crazys/best_gains.ini" "$work/identified/best_gains.ini" \
               "$work/identified_no_budget/best_gains.ini"; do
    echo "true $gains $(fly "$gains" --plant-file "$work/true_plant.ini")"
    echo "true_noisy $gains $(fly "$gains" --plant-file "$work/true_plant.ini" "${SENSOR_NOISE[@]}")"
  done
} > "$work/identify_then_tune.jsonl"

"$PYTHON" - "$work" "$OUT" "$BUDGET" <<'EOF'
import json, sys
work, out, budget = sys.argv[1], sys.argv[2], sys.argv[3]
label = {"published": "published", f"{work}/crazys/best_gains.ini": "tuned on crazys",
         f"{work}/crazyflie/best_gains.ini": "tuned on crazyflie",
         f"{work}/identified/best_gains.ini": "tuned on the identified plant",
         f"{work}/identified_no_budget/best_gains.ini":
             "tuned on the identified plant, no rotor-limit budget"}
def rows(name):
    for line in open(f"{work}/{name}.jsonl"):
        plant, gains, text = line.split(" ", 2)
        yield plant, label[gains], json.loads(text)
def table(name, csv, title):
    lines = [f"### {title}", "",
             "| plant | gains | status | RMS (mm) | z (mm) | yaw (rad) | saturation | chattering | "
             "commanded tilt p99 (deg) |",
             "|---|---|---|---|---|---|---|---|---|"]
    with open(f"{out}/{csv}", "w") as f:
        f.write(f"# regenerate: studies/identification.sh (BUDGET={budget})\n")
        f.write("plant,gains,status,flown_s,rms_position_error_m,rms_z_m,rms_yaw_error_rad,"
                "saturation_fraction,chattering,commanded_tilt_p99_deg\n")
        for plant, gains, m in rows(name):
            z = m["rms_error_z_m"]
            f.write(f"{plant},{gains},{m['status']},{m['flown_time_s']},{m['rms_position_error_m']},"
                    f"{z},{m['rms_yaw_error_rad']},{m['saturation_fraction']},{m['chattering']},"
                    f"{m['commanded_tilt_p99_deg']}\n")
            status = m["status"] if m["status"] == "ok" else f"{m['status']} at {m['flown_time_s']:.1f} s"
            lines.append(f"| {plant} | {gains} | {status} | {1e3 * m['rms_position_error_m']:.1f} | "
                         f"{1e3 * z:.1f} | {m['rms_yaw_error_rad']:.3f} | "
                         f"{100 * m['saturation_fraction']:.1f} % | {m['chattering']:.3g} | "
                         f"{m['commanded_tilt_p99_deg']:.1f} |")
    return lines + [""]
ident = json.load(open(f"{out}/identification.json"))
truth = {}
for line in open(f"{work}/true_plant.ini"):
    if "=" in line and not line.startswith("#"):
        k, v = (s.strip() for s in line.split("=", 1))
        truth[k] = v
ilines = ["### Identified against the hidden plant", "",
          "| parameter | start (crazys) | true | identified | std dev |", "|---|---|---|---|---|"]
for k, p in ident["parameters"].items():
    ilines.append(f"| {k} | {p['start']:.6g} | {float(truth[k]):.6g} | {p['value']:.6g} | "
                  f"{p['std_dev']:.2g} |")
ilines += ["", f"Ceres: {ident['iterations']} iterations, {ident['termination']}; "
           f"{ident['windows']} windows. Not identifiable: "
           f"{'; '.join(ident['unidentifiable']) or 'none'}.", ""]
short = {"published": "published", "tuned on crazys": "crazys_tune",
         "tuned on crazyflie": "crazyflie_tune", "tuned on the identified plant": "identified_tune",
         "tuned on the identified plant, no rotor-limit budget": "identified_no_budget_tune"}
values = {"budget": int(budget), "windows": ident["windows"], "iterations": ident["iterations"]}
for name in ("cross_plant", "identify_then_tune"):
    for plant, gains, m in rows(name):
        key = f"{plant}_{short[gains]}"
        values[f"{key}_status"] = m["status"] if m["status"] == "ok" else \
            f"{m['status']} at {m['flown_time_s']:.1f} s"
        values[f"{key}_rms_mm"] = f"{1e3 * m['rms_position_error_m']:.1f}"
        values[f"{key}_saturation"] = f"{100 * m['saturation_fraction']:.1f} %"
        values[f"{key}_yaw_rad"] = f"{m['rms_yaw_error_rad']:.3f}"
        values[f"{key}_tilt_p99_deg"] = f"{m['commanded_tilt_p99_deg']:.1f}"
for k, p in ident["parameters"].items():
    key = k.replace("-", "_")
    values[f"{key}_error_pct"] = f"{100 * (p['value'] / float(truth[k]) - 1):+.2g} %"
    values[f"{key}_start_error_pct"] = f"{100 * (p['start'] / float(truth[k]) - 1):+.0f} %"
json.dump(values, open(f"{out}/values.json", "w"), indent=1, sort_keys=True)
text = [f"# Tune for the vehicle you have (studies/identification.sh, BUDGET={budget})", ""]
text += table("cross_plant", "cross_plant.csv", "Gains across plants")
text += ilines
text += table("identify_then_tune", "identify_then_tune.csv",
              "On the hidden plant: the tune on the identified plant against the tune on the nominal")
open(f"{out}/summary.md", "w").write("\n".join(text))
EOF
echo "wrote $OUT/summary.md" >&2
