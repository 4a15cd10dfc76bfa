#!/usr/bin/env bash
# Tendon IK and grasp plan (docs/ik.md): an approach and a grasp IK on the Design 2 scene, and
# the open-loop grasp plan (schedule CSV/HDF5, serial byte stream, plots, VTU series).
set -euo pipefail
cli="$1"
out=results/ik
mkdir -p "$out"
"$cli" ik geometry/design2_scene.json --objective approach-c2 --target 0.05,0,-0.15 \
  --drone-position 0,0,0 --json > "$out/ik_approach.json"
"$cli" ik geometry/design2_scene.json --objective grasp --target 0,0,-0.15 \
  --drone-position 0,0,0 --json > "$out/ik_grasp.json"
"$cli" plan-grasp studies/grasp_plan_kinematic.json --out "$out/plan_kinematic" --json \
  > "$out/plan_kinematic.json"
"$cli" plan-grasp studies/grasp_plan.json --out "$out/plan" --json > "$out/plan.json"
