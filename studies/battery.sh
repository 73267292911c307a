#!/usr/bin/env bash
# Study: an out-of-distribution battery. The published set, the default tune (seed 0, and seeds
# 1-5 of studies/default_seeds.sh) and the handout preset's tune (the earlier default), each with
# the structure its gains name, on cases none of them was tuned on, one kind at a time, on the CrazyS plant, noise-free unless the case is noise:
#   trajectories: the handout at 0.5-0.8 and 1.5 x its segment times; sideways steps of 0.1-1 m in
#     0.2-12 s, diagonal and vertical moves; circles and figure-eights at 1-2 s a waypoint;
#     Lissajous curves; random sequences within 0.2-0.4 m/s;
#   plants: mass 0.7-1.2 x, kF 0.88-1.1 x, inertia 0.7-1.3 x, motor lag 0.5-3 x, control delay
#     1-5 periods, the multibody preset;
#   disturbances: sensor noise 1-10 x a Crazyflie's, steady wind up to 0.05 m/s along x and y,
#     gusts of 0.05 m/s;
#   more directions and combinations: sideways steps along y and backwards, a descent, a 3-D
#     diagonal, other circle and figure-eight sizes, other random sequences; a heavy vehicle
#     flying faster, in wind or on circles; a weak and light one; motor lag with delay; inertia
#     with motor lag; wind with gusts; noise or the multibody plant on a faster handout.
# For each set: the cases it flies, those the published set flies that it does not (lost, by
# name) and the share of the cases both fly on which it tracks better. Writes results/battery/:
# trajectories.csv, plants_<axis>.csv, noise.csv, summary.md, values.json.
# Usage: studies/battery.sh [--help]
set -euo pipefail
source "$(dirname "$0")/common.sh"
ensure_tuned_sets

out=results/battery
mkdir -p "$out"
sets="gains=published,default_tune=$DEFAULT_GAINS,handout_tune=$HANDOUT_GAINS"
# The default tune on seeds 1-5 beside seed 0, the default tune itself (studies/default_seeds.sh
# tunes those that are not up to date for this revision).
bash "$STUDIES/default_seeds.sh"
for seed in 1 2 3 4 5; do
  sets+=",default_seed_$seed=$SCRATCH/default_seeds/seed_$seed/best_gains.ini"
done
# sweep NAME ARGS...: the gain sets flown over ARGS' axes into $out/NAME.csv.
sweep() { sweep_sets "$out/$1.csv" "$sets" "${@:2}"; }

# The trajectories, each its own spec (LABEL=SPEC items of a trajectory axis).
t=""
for s in 0.5 0.55 0.6 0.7 0.8 1.5; do t+="handout_x$s=handout:time-scale=$s,"; done
for case in 1:2 1:3 1:4 1:5 1:6 1:8 1:12 0.5:1 0.5:1.5 0.5:2 0.5:3 0.25:0.5 0.25:1 0.25:2 \
            0.1:0.2 0.1:0.5; do
  d=${case%:*} T=${case#*:}
  t+="step_${d}m_${T}s=step:dx=$d:duration=$T:takeoff=5:settle=5,"
done
t+="diagonal_1m_4s=step:dx=0.7071:dy=0.7071:duration=4,diagonal_1m_6s=step:dx=0.7071:dy=0.7071:duration=6,"
t+="climb_0.5m_1s=step:dx=0:dz=0.5:duration=1,"
for seg in 1 1.25 1.5 2; do
  t+="circle_${seg}s=circle:segment=$seg:laps=2,figure8_${seg}s=figure8:segment=$seg:laps=2,"
done
t+="lissajous=lissajous:segment=1,lissajous_slow=lissajous:segment=1.5,"
for seed in 1 2 3; do t+="random_$seed=random:seed=$seed:max-speed=0.3,"; done
t+="random_fast=random:seed=4:max-speed=0.4,random_slow=random:seed=5:max-speed=0.2"
sweep trajectories --vary "trajectory=$t"

sweep plants_mass --vary mass-scale=0.7,0.8,0.9,1.1,1.12,1.15,1.18,1.2
sweep plants_thrust --vary thrust-coefficient-scale=0.88,0.9,0.95,1.05,1.1
sweep plants_inertia --vary inertia-scale=0.7,1.3
sweep plants_motor --vary motor-time-constant-scale=0.5,2,3
sweep plants_delay --vary control-delay=1,2,3,5
sweep plants_multibody --vary plant=crazys-multibody
sweep wind_x --vary wind-x=0.02,0.05
sweep wind_y --vary wind-y=0.02,0.05
sweep gusts --vary gust-intensity=0.05
# Sensor noise: a Crazyflie's times 1, 3 and 10, every channel at once (one config per level).
for k in 1 3 10; do
  cat > "$SCRATCH/noise_x$k.ini" <<EOF
noise-position = $(awk "BEGIN {print 5e-4 * $k}")
noise-velocity = $(awk "BEGIN {print 5e-3 * $k}")
noise-attitude = $(awk "BEGIN {print 1e-3 * $k}")
noise-rate = $(awk "BEGIN {print 5e-3 * $k}")
EOF
  sweep "noise_x$k" --config "$SCRATCH/noise_x$k.ini"
done

# More directions and combinations of the kinds above.
t=""
for case in 1:3 1:5 0.5:1.5 0.25:1; do
  d=${case%:*} T=${case#*:}
  t+="step_y_${d}m_${T}s=step:dx=0:dy=$d:duration=$T:takeoff=5:settle=5,"
  t+="step_back_${d}m_${T}s=step:dx=-$d:duration=$T:takeoff=5:settle=5,"
done
t+="descent_0.5m_1s=step:dx=0:dz=-0.5:duration=1,diagonal_3d_3s=step:dx=0.6:dy=0.6:dz=0.5:duration=3,"
t+="circle_r0.3_1s=circle:radius=0.3:segment=1:laps=2,circle_r0.7_1.25s=circle:radius=0.7:segment=1.25:laps=2,"
t+="figure8_0.7_1.25s=figure8:size=0.7:segment=1.25:laps=2,"
for seed in 11 12 13 14; do t+="random_$seed=random:seed=$seed:max-speed=0.35,"; done
t+="handout_x0.65=handout:time-scale=0.65"
sweep more_trajectories --vary "trajectory=$t"
sweep heavy_x1.1_faster --mass-scale 1.1 --vary time-scale=0.6,0.8
sweep heavy_x1.1_wind_x --mass-scale 1.1 --vary wind-x=0.03,0.05
sweep heavy_x1.1_on --mass-scale 1.1 \
  --vary trajectory=circle_1.5s=circle:segment=1.5:laps=2,figure8_1.5s=figure8:segment=1.5:laps=2
sweep weak_kF_x0.9_mass --thrust-coefficient-scale 0.9 --vary mass-scale=0.8,0.9
sweep lag_x3_delay --motor-time-constant-scale 3 --vary control-delay=3,5
sweep inertia_x1.3_lag --inertia-scale 1.3 --vary motor-time-constant-scale=2,3
sweep wind_y_0.03_gusts --wind-y 0.03 --vary gust-intensity=0.03,0.05
sweep noise_x3_faster --config "$SCRATCH/noise_x3.ini" --vary time-scale=0.6,0.8
sweep multibody_faster --plant crazys-multibody --vary time-scale=0.6,0.8
run "$PYTHON" "$STUDIES/plot/battery.py" "$out"
