#!/usr/bin/env bash
# Smoke test of every weighbridge verb on the shipped library (STYLE.md §11), the exit codes of bad
# input (2, no output left behind), and thread-count independence of a sweep's runs.csv.
# Usage: cli_test.sh WEIGHBRIDGE_BINARY LIBRARY_DIR WORK_DIR
set -uo pipefail
wb="$1"; lib="$2"; work="$3"
rm -rf "$work"; mkdir -p "$work"
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
expect_exit() {  # expected_code description command...
  local expected="$1" what="$2"; shift 2
  "$@" >"$work/out.txt" 2>"$work/err.txt"
  local code=$?
  [ "$code" -eq "$expected" ] || { fail "$what: exit $code, expected $expected"; cat "$work/out.txt" "$work/err.txt"; }
}

expect_exit 0 "list vehicles" "$wb" list vehicles
grep -q "truck_4x2_19t" "$work/out.txt" || fail "list vehicles does not name truck_4x2_19t"
expect_exit 0 "list estimators" "$wb" list estimators
grep -q "^rls_mff" "$work/out.txt" || fail "list estimators does not name rls_mff"

expect_exit 0 "run" "$wb" run "$lib/truck_udds_hdv.toml" -o "$work/run"
run_files="scenario.resolved.toml cycle.csv truth.csv estimates.csv bus.log bus.dbc metrics.json"
for f in $run_files; do
  [ -s "$work/run/$f" ] || fail "run did not write $f"
done
# The resolved scenario reproduces the run byte for byte, read from another folder; also with a
# grade and a tick whose unit conversions do not round-trip by themselves.
check_rerun() {  # description directory
  (cd / && "$wb" run "$2/scenario.resolved.toml" -o "$2.again" >/dev/null 2>"$work/err.txt") || fail "$1: re-run failed"
  for f in $run_files; do cmp -s "$2/$f" "$2.again/$f" || fail "$1: the re-run changed $f"; done
}
check_rerun "resolved scenario" "$work/run"
sed "s#\"vehicles/#\"$lib/vehicles/#; s#\"cycles/#\"$lib/cycles/#; s/^grade_pct = 2.0/grade_pct = 8.61/; s/^tick_s = 0.01/tick_s = 0.004/" \
  "$lib/truck_udds_hdv.toml" | sed 's/^seed = 1/seed = 1\nduration_s = 600/' > "$work/odd.toml"
expect_exit 0 "run with an odd grade and tick" "$wb" run "$work/odd.toml" -o "$work/odd"
check_rerun "odd grade and tick" "$work/odd"

expect_exit 0 "bench" "$wb" bench --repeat 1
grep -q "real-time factor" "$work/out.txt" || fail "bench prints no real-time factor"

expect_exit 0 "sweep on 1 thread" "$wb" sweep "$lib/truck_mass_grade_demo.toml" -o "$work/sweep1" --threads 1
expect_exit 0 "sweep on 2 threads" "$wb" sweep "$lib/truck_mass_grade_demo.toml" -o "$work/sweep2" --threads 2
grep -q "payload_kg" "$work/out.txt" || fail "sweep prints no table"
cmp -s "$work/sweep1/runs.csv" "$work/sweep2/runs.csv" || fail "runs.csv differs between 1 and 2 threads"
cmp -s "$work/sweep1/summary.csv" "$work/sweep2/summary.csv" || fail "summary.csv differs between 1 and 2 threads"
[ "$(wc -l < "$work/sweep1/runs.csv")" -eq 28 ] || fail "runs.csv should have 27 rows and a header"

# Bad input: one message with file, line and key; exit 2; no output directory.
sed 's/^grade_pct = 2.0/grade_pct = "steep"/' "$lib/truck_udds_hdv.toml" > "$work/bad.toml"
sed -i "s#\"vehicles/#\"$lib/vehicles/#; s#\"cycles/#\"$lib/cycles/#" "$work/bad.toml"
expect_exit 2 "run of a malformed scenario" "$wb" run "$work/bad.toml" -o "$work/bad_out"
grep -q "bad.toml:[0-9]*:[0-9]*: key 'road.grade_pct': expected a number" "$work/err.txt" || { fail "message lacks file:line:column and key"; cat "$work/err.txt"; }
[ "$(wc -l < "$work/err.txt")" -eq 1 ] || fail "expected one line of error"
[ ! -e "$work/bad_out" ] || fail "a failed run left an output directory"
ls -a "$work" | grep -q partial && fail "a failed run left a partial directory"
# Each kind of malformation: one line naming file:line:column and the key, exit 2, nothing written.
check_bad() {  # description sed-expression expected-message-part
  sed "s#\"vehicles/#\"$lib/vehicles/#; s#\"cycles/#\"$lib/cycles/#" "$lib/truck_udds_hdv.toml" | sed "$2" > "$work/bad2.toml"
  expect_exit 2 "$1" "$wb" run "$work/bad2.toml" -o "$work/bad_out"
  grep -q "bad2.toml:[0-9]*:[0-9]*: key '.*': .*$3" "$work/err.txt" || { fail "$1: message lacks location, key or '$3'"; cat "$work/err.txt"; }
  [ "$(wc -l < "$work/err.txt")" -eq 1 ] || fail "$1: expected one line of error"
  [ ! -e "$work/bad_out" ] || fail "$1 left an output directory"
}
check_bad "unknown key" 's/^grade_pct = 2.0/grade_pcent = 2.0/' "unknown key"
check_bad "out-of-range value" 's/^payload_kg = 11000/payload_kg = -5/' "is outside"
check_bad "missing vehicle file" 's#truck_4x2_19t.toml#no_such_truck.toml#' "cannot open"
check_bad "missing cycle file" 's#udds_hdv_heavy_duty.csv#no_such_cycle.csv#' "cannot open"
expect_exit 2 "run of a missing file" "$wb" run "$work/none.toml" -o "$work/bad_out"
[ ! -e "$work/bad_out" ] || fail "a missing scenario left an output directory"
# An output path that is not an earlier weighbridge output is never replaced.
mkdir -p "$work/precious" && echo "keep me" > "$work/precious/notes.txt"
expect_exit 2 "run into a foreign directory" "$wb" run "$lib/truck_udds_hdv.toml" -o "$work/precious"
grep -q "notes.txt.*not a file this command writes" "$work/err.txt" || fail "no clear message for a foreign output directory"
[ "$(cat "$work/precious/notes.txt")" = "keep me" ] || fail "a foreign directory was touched"
expect_exit 0 "run into an earlier run" "$wb" run "$lib/truck_udds_hdv.toml" -o "$work/run"
expect_exit 2 "unknown verb" "$wb" fly
expect_exit 2 "missing -o" "$wb" run "$lib/truck_udds_hdv.toml"
expect_exit 2 "bad thread count" "$wb" sweep "$lib/truck_mass_grade_demo.toml" -o "$work/x" --threads 0

echo "cli_test: $((failures == 0 ? 1 : 0)) passed, $failures failed checks" | sed 's/^cli_test: 1 passed, 0 failed checks/cli_test: all checks passed/'
[ "$failures" -eq 0 ]
