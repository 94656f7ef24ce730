#!/bin/bash
# Installs weighbridge from the build tree into a scratch prefix, builds examples/custom_estimator
# against that installation alone, and runs it: an estimator from outside registers itself and
# runs beside the shipped ones.
# Usage: build_custom_estimator.sh SOURCE_DIR BUILD_DIR SCRATCH_DIR
set -euo pipefail
src=$1 build=$2 scratch=$3
rm -rf "$scratch" && mkdir -p "$scratch"
cmake --install "$build" --prefix "$scratch/prefix" > "$scratch/install.log"
cmake -S "$src/examples/custom_estimator" -B "$scratch/build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
      -DCMAKE_PREFIX_PATH="$scratch/prefix" > "$scratch/configure.log"
cmake --build "$scratch/build" -j2 > "$scratch/build.log"
"$scratch/build/custom_estimator" "$src/examples/custom_estimator/flat_truck.toml"
