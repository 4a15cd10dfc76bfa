#!/usr/bin/env bash
# Demo stage: one dynamic grasp trial (docs/grasping.md): the post-prototype drone hovers over a
# 0.1 kg ball, the Design 2 fingers (12 mm linear tets, the full FEM in time) close on it and
# the drone climbs with it. Writes only under results/.
set -euo pipefail
cli=$1
out=results/grasp
mkdir -p "$out"
"$cli" grasp studies/grasp_hover_trial.json --out "$out/hover" --json > "$out/hover.json" || {
  echo "grasp: the trial's gripper step failed; see $out/hover.json"; }
python3 - "$out/hover.json" <<'PY' || true
import json, sys
r = json.load(open(sys.argv[1]))
print(f"grasp: {r['outcome']} ({r['reason']}), lift {r['object_lift_m']:.3f} m, "
      f"{r['steps']} steps in {r['time_s']:.0f} s")
PY
echo "grasp: $out/hover/{side_view.gif,fingers.pvd,object.pvd,history.h5,grasp.json}"
