#!/usr/bin/env bash
# Reach stage of make demo: thesis Fig. 3-4, Design 2 vs the even 60/60/60 finger vs Design 1
# (1-DOF kinematic model). Receives the CLI path as $1, runs from the repo root, writes only
# under results/reach/ (docs/reach.md).
set -euo pipefail
cli="$1"
"$cli" reach --study studies/design1_vs_design2.json --out results/reach
