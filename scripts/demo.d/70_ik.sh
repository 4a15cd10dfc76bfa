#!/usr/bin/env bash
# Tendon IK and grasp plan (docs/ik.md). Always: the open-loop grasp plan on the kinematic
# stand-in (schedule CSV/HDF5, serial byte stream, plots, VTU series). With
# SOFTDRONE_DEMO_FEM_IK=1 also an approach and a grasp IK and the plan on the Design 2 FEM
# scene (slow at the default resolution: about a minute per IK on a loaded machine, see
# BENCHMARKS.md and docs/ik.md).
set -euo pipefail
cli="$1"
out=results/ik
mkdir -p "$out"
"$cli" plan-grasp studies/grasp_plan_kinematic.json --out "$out/plan_kinematic" --json \
  > "$out/plan_kinematic.json"
if [[ "${SOFTDRONE_DEMO_FEM_IK:-0}" == 1 ]]; then
  "$cli" ik geometry/design2_scene.json --objective approach-c2 --target 0.05,0,-0.15 \
    --drone-position 0,0,0 --json > "$out/ik_approach.json"
  "$cli" ik geometry/design2_scene.json --objective grasp --target 0,0,-0.15 \
    --drone-position 0,0,0 --json > "$out/ik_grasp.json"
  "$cli" plan-grasp studies/grasp_plan.json --out "$out/plan" --json > "$out/plan.json"
fi
