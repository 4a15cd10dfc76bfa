#!/usr/bin/env bash
# Tendon IK and grasp plan (docs/ik.md, docs/rom.md). The open-loop grasp plan on the kinematic
# stand-in (schedule CSV/HDF5, serial byte stream, plots, VTU series); the approach and grasp IKs
# of the Design 2 gripper and the FEM grasp plan on its reduced model (`--rom auto`, stage 15),
# the grasp IK polished on the full FEM at its answer. With SOFTDRONE_DEMO_FULL_FEM_IK=1 also
# both IKs on the full FEM (about a minute each, BENCHMARKS.md).
set -euo pipefail
cli="$1"
out=results/ik
mkdir -p "$out"
"$cli" plan-grasp studies/grasp_plan_kinematic.json --out "$out/plan_kinematic" --json \
  > "$out/plan_kinematic.json"
"$cli" ik geometry/design2_scene.json --objective approach-c2 --target 0.05,0,-0.15 \
  --drone-position 0,0,0 --rom auto --json > "$out/ik_approach_rom.json"
"$cli" ik geometry/design2_scene.json --objective grasp --target 0,0,-0.15 \
  --drone-position 0,0,0 --rom auto --polish --json > "$out/ik_grasp_rom.json" ||
  echo "   ik_grasp_rom: the polish on the full FEM did not converge (see the JSON)"
"$cli" plan-grasp studies/grasp_plan.json --rom auto --out "$out/plan_rom" --json \
  > "$out/plan_rom.json"
python3 - "$out" <<'PY'
import json, sys
d = sys.argv[1]
for name in ("ik_approach_rom", "ik_grasp_rom"):
    r = json.load(open(f"{d}/{name}.json"))
    mm = " ".join(f"{1e3 * l:.1f}" for l in r["rest_lengths_m"])
    line = f"   {name}: {r['status']}, rest lengths {mm} mm, {r['time_s']:.2f} s"
    if "polish" in r:
        p = r["polish"]
        line += (f"; polished on the full FEM: {p['status']}, fingertips moved "
                 f"{1e3 * p['fingertip_shift_m']:.1f} mm, objective {100 * p['objective_change']:+.1f} %")
    print(line)
p = json.load(open(f"{d}/plan_rom.json"))
print(f"   plan_rom: {p['status']}, t_a = {p['t_a_s']:.3f} s, {p['time_s']:.2f} s")
PY
if [[ "${SOFTDRONE_DEMO_FULL_FEM_IK:-0}" == 1 ]]; then
  "$cli" ik geometry/design2_scene.json --objective approach-c2 --target 0.05,0,-0.15 \
    --drone-position 0,0,0 --full --json > "$out/ik_approach.json"
  "$cli" ik geometry/design2_scene.json --objective grasp --target 0,0,-0.15 \
    --drone-position 0,0,0 --full --json > "$out/ik_grasp.json"
  "$cli" plan-grasp studies/grasp_plan.json --full --out "$out/plan" --json > "$out/plan.json"
fi
