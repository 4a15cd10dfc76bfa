#!/usr/bin/env bash
# The Design 2 finger's reduced-order model (docs/rom.md): `--rom auto` trains it from full-FEM
# equilibria over the whole winch travel at the first demo (a few minutes; progress on stderr)
# and reuses it from results/cache afterwards. Then the gripper at the calibrated lengths on the
# ROM, certified by the full model. Writes results/rom/.
set -euo pipefail
cli="$1"
out=results/rom
mkdir -p "$out"
"$cli" solve geometry/design2_scene.json --rom auto --out "$out/design2.h5" --vtu "$out/design2.vtu" \
  --json > "$out/design2.json"
python3 - "$out/design2.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
rom = r["rom"]
print(f"   reduced model {rom['file']}: {rom['modes']} modes, {rom['sampled_elements']} sampled "
      f"elements; certificate residual {rom['certificate_residual']:.3g}, "
      f"min det F {rom['certificate_min_volume_ratio']:.3f}")
PY
