#!/usr/bin/env bash
# Demo stage: one dynamic grasp trial (docs/grasping.md): the post-prototype drone flies the C2
# mission at 1 m/s over a 0.1 kg ball, the Design 2 fingers (12 mm linear tets, in time on their
# reduced model with contact snapshots: `--rom auto`, trained at the first demo in under a
# minute; without it the trial runs on the full FEM, the reference, about 6 min) follow the
# plan's open-loop schedule through winches of at most 0.3 m/s, grasp the ball on the fly and
# carry it up. Writes only under results/.
set -euo pipefail
cli=$1
out=results/grasp
mkdir -p "$out"
"$cli" grasp studies/grasp_trial.json --rom auto --out "$out/c2" --json > "$out/c2.json" || {
  echo "grasp: the trial's gripper step failed; see $out/c2.json"; }
python3 - "$out/c2.json" <<'PY' || true
import json, sys
r = json.load(open(sys.argv[1]))
print(f"grasp: {r['outcome']} ({r['reason']}), lift {r['object_lift_m']:.3f} m, "
      f"{r['steps']} steps in {r['time_s']:.0f} s on the {r['model']} model")
PY
echo "grasp: $out/c2/{side_view.gif,fingers.pvd,object.pvd,history.h5,grasp.json}"
