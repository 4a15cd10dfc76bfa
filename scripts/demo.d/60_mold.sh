#!/usr/bin/env bash
# Stage 60: the two-part casting mold of Design 2 (issue 9) into results/mold/design2.
set -euo pipefail
cli="$1"
out=results/mold/design2
rm -rf "$out"
"$cli" export-mold geometry/design2.json --out "$out"
echo "   parts: $(cd "$out" && ls mold_*.stl | tr '\n' ' ')(mm, laid flat); preview: $out/assembly.vtu; report: $out/mold.json"
