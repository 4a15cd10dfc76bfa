#!/usr/bin/env bash
# Demo stage: the segment-ratio study (thesis Sec. 3.2.1) with its summary, run as two shards
# merged, and the kinematic design optimization. Writes only under results/.
set -euo pipefail
cli=$1
out=results/study
mkdir -p "$out"
rm -f "$out"/segment_ratios*.h5
"$cli" study run studies/segment_ratios.json --out "$out/segment_ratios.shard0.h5" --shard 0/2
"$cli" study run studies/segment_ratios.json --out "$out/segment_ratios.shard1.h5" --shard 1/2
"$cli" study merge "$out"/segment_ratios.shard0.h5 "$out"/segment_ratios.shard1.h5 --out "$out/segment_ratios.h5"
"$cli" study summary "$out/segment_ratios.h5" --out "$out/segment_ratios"
mkdir -p "$out/optimized"
"$cli" optimize studies/optimize_design.json --out "$out/optimized" --json > "$out/optimized/result.json" || {
  echo "optimize did not converge; see $out/optimized/result.json"; }
"$cli" design "$out/optimized/design2_optimized.json"
echo "study: $out/segment_ratios/{summary.md,pareto.png,heat_map.png,rows.csv}, $out/optimized/"
