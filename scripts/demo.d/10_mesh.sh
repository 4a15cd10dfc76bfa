#!/usr/bin/env bash
# Stage 10: mesh Design 2 at the default edge length (issue 2) into results/mesh/design2:
# finger.stl, mesh.vtu, mesh.msh, mesh.mesh, mesh.h5, gripper.vtu and report.json.
set -euo pipefail
cli="$1"
out=results/mesh/design2
mkdir -p results/mesh
"$cli" mesh geometry/design2.json --out "$out" --json > results/mesh/.design2_report.json
mv results/mesh/.design2_report.json "$out/report.json"
echo "   $(grep -E '^  "(nodes|tets|min_dihedral_deg|volume_m3|status)"' "$out/report.json" | tr -d ' \n')"
echo "   open $out/mesh.vtu (pins, fingertip, tendon point data) and $out/gripper.vtu in ParaView"
