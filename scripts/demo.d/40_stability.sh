#!/usr/bin/env bash
# Theorem 2 numerics (issue 7) for the thesis' two gain sets: pre-prototype (k_v 5.6, k_r 8.81,
# k_Omega 2.54, m 1 kg, J 0.08) and real (k_v 6, k_r 80, k_Omega 1, m 1.9 kg, J 0.08), each with a
# rigid and a half-soft load, plus the sweep of studies/theorem2_gains.json (which also runs both
# gain sets with the Design 2 gripper's FEM load torque, here on its reduced model of stage 15:
# `--rom auto`; `--full` or no flag solves the curve on the full FEM, about 1.5 min). Writes
# results/stability/.
set -euo pipefail
cli="$1"
out=results/stability
mkdir -p "$out"
pre=(--kv 5.6 --kr 8.81 --kw 2.54 --mass 1.0 --inertia 0.08)
real=(--kv 6.0 --kr 80 --kw 1.0 --mass 1.9 --inertia 0.08)
for load in rigid soft:0.5; do
  tag=${load/:/_}
  "$cli" stability "${pre[@]}" --mL 0.02 --load "$load" --theta-d 0.4 --theta0 -0.2 --json \
    > "$out/preprototype_$tag.json"
  "$cli" stability "${real[@]}" --mL 0.02 --load "$load" --theta-d 0.4 --theta0 -0.2 --json \
    > "$out/real_$tag.json"
done
"$cli" stability --study studies/theorem2_gains.json --rom auto --out "$out/study" --json \
  > "$out/study.json"
echo "   stability: $(ls "$out"/*.json | wc -l) JSON reports, table in $out/study/summary.md"
# The real gains with the Design 2 gripper's FEM torque curve on its reduced model (stage 15),
# with its certificate. The curve tilts gravity to 90 degrees, beyond the default model's
# 5 m/s^2 box: the report says "extrapolated".
"$cli" stability "${real[@]}" --load fem:geometry/design2_scene.json --rom auto --theta-d 0.4 \
  --theta0 -0.2 --json > "$out/real_fem_rom.json" || true
python3 - "$out/real_fem_rom.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
rom = r["load_report"]["rom"]
print(f"   real gains, FEM curve on the reduced model: {r['status']}, "
      f"{r['load_report']['solve_s']:.1f} s for 31 angles, worst certificate residual "
      f"{rom['certificate_residual']:.3g}, extrapolated {rom['extrapolated']}")
PY
