#!/usr/bin/env bash
# Stage 20 (issue 3): quasi-static FEM equilibrium of the Design 2 gripper (four fingers, Dragon
# Skin 30, calibrated rest lengths 190/190/208/208 mm, gravity) into results/solve/:
# design2.h5 (docs/architecture.md layout), design2.vtu (ParaView), design2.json (status, tips).
set -euo pipefail
cli="$1"
out=results/solve
mkdir -p "$out"
"$cli" solve geometry/design2_scene.json --out "$out/design2.h5" --vtu "$out/design2.vtu" --json \
  > "$out/.design2.json"
mv "$out/.design2.json" "$out/design2.json"
echo "   $(grep -E '"(status|iterations|residual|solve_s)"' "$out/design2.json" | tr -d ' \n')"
echo "   open $out/design2.vtu in ParaView (displacement, volume_ratio)"
