#!/usr/bin/env bash
# The C++ pipeline against its yardstick, side by side in one run: `weighbridge bench` and the plain
# Python loop of the same model (bench/python/yardstick.py) on the same scenario, one after the
# other on this machine; prints both real-time factors (simulated s / best wall s) and their ratio.
#
# Usage (from the repository root): bench/python/compare.sh [WEIGHBRIDGE] [SCENARIO]
#   WEIGHBRIDGE  the weighbridge binary (default build/apps/weighbridge)
#   SCENARIO     the scenario (default bench/scenarios/truck_highway_30min_rigid.toml)
# Environment: WB_BENCH_REPEAT timed C++ runs (default 3), WB_YARDSTICK_REPEAT timed Python runs
# (default 1: one takes several seconds), PYTHON the interpreter (default python3, 3.11 or later).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
binary="${1:-build/apps/weighbridge}"
scenario="${2:-bench/scenarios/truck_highway_30min_rigid.toml}"
cpp_repeat="${WB_BENCH_REPEAT:-3}"
py_repeat="${WB_YARDSTICK_REPEAT:-1}"
python="${PYTHON:-python3}"

[ -x "$binary" ] || { echo "compare.sh: no weighbridge binary at '$binary' (build it, or give its path first)" >&2; exit 2; }
[ -f "$scenario" ] || { echo "compare.sh: no scenario at '$scenario'" >&2; exit 2; }

# Both print "<name>: <sim> s simulated, ..., <n> CAN frames, ..." and "wall per run: best <wall> s, ...".
cpp_out="$("$binary" bench "$scenario" --repeat "$cpp_repeat")"
py_out="$("$python" "$here/yardstick.py" "$scenario" --repeat "$py_repeat")"

field() {  # field OUTPUT REGEX: the first capture group of REGEX in OUTPUT
  sed -nE "s/.*$2.*/\1/p" <<<"$1" | head -n 1
}
cpp_sim="$(field "$cpp_out" ': ([0-9.]+) s simulated')"
cpp_wall="$(field "$cpp_out" 'wall per run: best ([0-9.]+) s')"
cpp_frames="$(field "$cpp_out" ' ([0-9]+) CAN frames')"
py_sim="$(field "$py_out" ': ([0-9.]+) s simulated')"
py_wall="$(field "$py_out" 'wall per run: best ([0-9.]+) s')"
py_frames="$(field "$py_out" ' ([0-9]+) CAN frames')"
if [ -z "$cpp_wall" ] || [ -z "$py_wall" ]; then
  echo "compare.sh: could not read the wall times; the outputs were:" >&2
  printf '%s\n%s\n' "$cpp_out" "$py_out" >&2
  exit 1
fi

awk -v cs="$cpp_sim" -v cw="$cpp_wall" -v cr="$cpp_repeat" -v ps="$py_sim" -v pw="$py_wall" -v pr="$py_repeat" 'BEGIN {
  c = cs / cw; p = ps / pw
  printf "weighbridge  (C++): %8.0fx real time   (best of %d)\n", c, cr
  printf "yardstick (Python): %8.0fx real time   (best of %d)\n", p, pr
  printf "ratio C++ / Python: %9.1f\n", c / p
}'
# The same model sends the same bus: a different frame count means the two did not simulate the same run.
if [ "$cpp_frames" != "$py_frames" ] || [ "$cpp_sim" != "$py_sim" ]; then
  echo "compare.sh: warning: C++ simulated $cpp_sim s with $cpp_frames frames, Python $py_sim s with $py_frames" >&2
else
  echo "same run: $cpp_sim s simulated, $cpp_frames CAN frames each"
fi
