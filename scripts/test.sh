#!/usr/bin/env bash
# Sets up (Debian packages, configure, build) and runs the whole test suite, then runs it a second
# time under AddressSanitizer and UndefinedBehaviorSanitizer with the fuzz targets
# (scripts/test_sanitized.sh). `.ci/run` calls this.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="${WB_BUILD_DIR:-$here/build}"
"$here/scripts/setup.sh"
ctest --test-dir "$build_dir" --output-on-failure -j "$(nproc)"
"$here/scripts/test_sanitized.sh"
