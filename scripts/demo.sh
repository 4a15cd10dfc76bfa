#!/usr/bin/env bash
# The main job on the shipped defaults (make demo). Every stage writes under results/.
# Stages are scripts/demo.d/NN_<topic>.sh, run in order with the CLI path as $1.
set -euo pipefail
cd "$(dirname "$0")/.."
cli=$(realpath "${1:-build/bin/softdrone}")
mkdir -p results
# The reduced models of `--rom auto` (docs/rom.md) are cached under results/ too: trained at the
# first demo, reused by the next ones while the designs stay the same.
export XDG_CACHE_HOME="$PWD/results/cache"
echo "== design: validate the shipped designs"
for d in geometry/design1.json geometry/design2.json geometry/even60.json; do "$cli" design "$d"; done
shopt -s nullglob
for stage in scripts/demo.d/*.sh; do
  echo "== $(basename "$stage" .sh)"
  start=$(date +%s%N)
  bash "$stage" "$cli"
  elapsed_ms=$(( ($(date +%s%N) - start) / 1000000 ))
  echo "   ($((elapsed_ms / 1000)).$(printf '%03d' $((elapsed_ms % 1000))) s)"
done
echo "== demo done; results are under results/ (see results/README.md)"
