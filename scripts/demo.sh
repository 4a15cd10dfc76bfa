#!/usr/bin/env bash
# The main job on the shipped defaults (make demo). Every stage writes under results/.
set -euo pipefail
cli=${1:-build/bin/softdrone}
cd "$(dirname "$0")/.."
mkdir -p results
echo "== design: validate the shipped designs"
for d in geometry/design1.json geometry/design2.json geometry/even60.json; do "$cli" design "$d"; done
