#!/usr/bin/env bash
# Flight stage: a minimum-snap grasp trajectory (HDF5 + CSV for the grasp planner), the thesis
# Fig. 4-1 experiment (20 steps to the unit circle), Lee et al. 2010 case 2, and the grasp
# trajectory flown by the adaptive controller. Writes under results/flight/.
set -euo pipefail
CLI=${1:?usage: 50_flight.sh PATH_TO_SOFTDRONE}
OUT=results/flight
mkdir -p "$OUT"
"$CLI" trajectory studies/trajectory_grasp.json --out "$OUT/trajectory_grasp.h5" \
  --csv "$OUT/trajectory_grasp.csv" --json > "$OUT/trajectory_grasp.json"
"$CLI" simulate studies/sim_fig4_1_unit_circle.json --out "$OUT/fig4_1" --json > "$OUT/fig4_1.json"
"$CLI" simulate studies/sim_lee2010_case2.json --out "$OUT/lee2010_case2" --json > "$OUT/lee2010_case2.json"
"$CLI" simulate studies/sim_grasp_trajectory.json --out "$OUT/grasp" --json > "$OUT/grasp.json"
# A 10 s flight with the Design 2 FEM gripper re-solved at every control step, on its reduced
# model (stage 15; the full FEM takes minutes: BENCHMARKS.md).
"$CLI" simulate studies/sim_fem_design2_10s.json --rom auto --out "$OUT/fem_design2_rom" --json \
  --no-plots > "$OUT/fem_design2_rom.json"
echo "flight: results in $OUT"
