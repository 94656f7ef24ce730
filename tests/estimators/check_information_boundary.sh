#!/usr/bin/env bash
# Every #include of an estimator source names an estimator header, one of the core headers an
# estimator may read (the decoded bus, errors, units, checks, tables, seeded random streams for a
# training that must be repeatable), Eigen or the standard library:
# nothing of the plant, the sensors, the bus, the scenarios or the truth.
# Usage: check_information_boundary.sh SOURCE_DIR
set -uo pipefail
cd "$1" || exit 2
allowed='^(estimators/[a-z0-9_]+\.hpp|core/(signal_snapshot|error|units|parameter_check|linear_table|random_stream)\.hpp)$'
status=0
while IFS= read -r line; do
  file=${line%%:*}
  header=$(sed -E 's/.*#include "([^"]+)".*/\1/' <<<"${line#*:}")
  if ! grep -Eq "$allowed" <<<"$header"; then
    echo "FAIL: $file includes \"$header\": an estimator may not see it (docs/conventions.md, information boundary)"
    status=1
  fi
done < <(grep -H '#include "' estimators/*.hpp estimators/*.cpp)
[ "$status" -eq 0 ] && echo "information boundary: every estimator include is allowed"
exit "$status"
