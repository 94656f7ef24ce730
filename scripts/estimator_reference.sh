#!/bin/bash
# Every vehicle's reference study (scenarios/library/reference/) and the comparison table of
# docs/estimators.md: each estimator's final-error P50 and P95, time to ±5 %, availability and, for
# the rolling-resistance estimators, the C_r error; then the loaded truck and the loaded shuttle alone.
# Usage: scripts/estimator_reference.sh [OUT_DIR] (default out/reference; after scripts/setup.sh)
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
wb="${WB_BUILD_DIR:-$here/build}/apps/weighbridge"
out="${1:-out/reference}"
mkdir -p "$out"
for vehicle in truck shuttle tracked; do
  "$wb" sweep "$here/scenarios/library/reference/${vehicle}_study.toml" -o "$out/$vehicle" > "$out/$vehicle.log"
  tail -1 "$out/$vehicle.log"
done
/usr/bin/python3 "$here/scripts/estimator_table.py" "truck=$out/truck" "shuttle=$out/shuttle" "tracked=$out/tracked"
echo
/usr/bin/python3 "$here/scripts/estimator_table.py" "loaded truck=$out/truck:payload_kg=11000" "loaded shuttle=$out/shuttle:payload_kg=910"
