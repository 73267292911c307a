#!/usr/bin/env bash
# Study: the envelope of each gain set, how far beyond the handout's flight it keeps flying. The
# published set, the default tune, the handout preset's tune (the earlier default) and each law's
# best tune (studies/controllers.sh, when its results are there), each with the structure its
# gains file names, on the CrazyS plant, noise-free, against
#   speed:     the handout trajectory with every segment time scaled by 0.3 to 2 (35 values);
#   a step:    a sideways move of 0.1 to 2 m (20 values) in 1 s;
#   mass:      the plant's mass 1 to 1.5 x the model's (26 values);
#   thrust:    the plant's kF 0.6 to 1 x the model's (21 values);
#   wind:      a steady wind along x of 0 to 0.2 m/s (21 values).
# For each set and axis the envelope is the edge of the flown range: the fastest time scale, the
# largest step, the heaviest mass, the weakest kF and the strongest wind from which every milder
# value flies too, with the RMS error there. Writes results/envelope/: speed.csv, step.csv,
# mass.csv, thrust.csv, wind.csv, envelope.png (RMS error against each axis), summary.md,
# values.json. Usage: studies/envelope.sh [--help]
set -euo pipefail
source "$(dirname "$0")/common.sh"
ensure_tuned_sets

out=results/envelope
mkdir -p "$out"
sets="gains=published,default_tune=$DEFAULT_GAINS,handout_tune=$HANDOUT_GAINS"
for law in sigmoid super-twisting smooth; do
  if [[ -f results/controllers/$law/best_gains.ini ]]; then
    sets+=",${law}_tune=results/controllers/$law/best_gains.ini"
  fi
done
steps="trajectory="
for d in $(seq 0.1 0.1 2.0); do steps+="step_${d}m=step:dx=$d:duration=1,"; done
steps=${steps%,}

# sweep NAME ARGS...: the gain sets flown over ARGS' axes into $out/NAME.csv.
sweep() { sweep_sets "$out/$1.csv" "$sets" "${@:2}"; }
sweep speed --vary time-scale=0.3:2:35
sweep step --vary "$steps"
sweep mass --vary mass-scale=1:1.5:26
sweep thrust --vary thrust-coefficient-scale=0.6:1:21
sweep wind --vary wind-x=0:0.2:21
run "$PYTHON" "$STUDIES/plot/envelope.py" "$out"
