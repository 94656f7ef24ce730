#!/usr/bin/env bash
# The share of a run's time spent encoding the bus and writing bus.log: `perf` samples five
# `weighbridge run`s of a scenario (default: the 30-minute loaded highway drive; five for enough
# samples, about 40 000) and sums the bus's and the log writer's own functions (CanBus, the
# codec, CandumpWriter).
# Usage: bench/bus_share.sh [SCENARIO]   (needs perf, Debian's linux-perf, and a built build/)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
scenario="${1:-$here/scenarios/library/truck_highway_30min.toml}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
perf record -q -F 20000 -o "$work/perf.data" -- bash -c \
  'for i in 1 2 3 4 5; do "$0" run "$1" -o "$2/run" > /dev/null; done' "$here/build/apps/weighbridge" "$scenario" "$work"
perf report -i "$work/perf.data" --no-children --stdio --sort symbol 2>/dev/null | grep -E '^ +[0-9]' |
  grep -E 'CanBus::|wb::encode_raw|wb::pack_bits|wb::frame_bits|wb::bam_frames|CandumpWriter::' |
  awk '{ share += $1; printf "  %6s  %s\n", $1, $3 } END { printf "encoding and writing the bus: %.1f %% of the run\n", share }'
