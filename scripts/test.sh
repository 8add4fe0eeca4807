#!/usr/bin/env bash
# Installs what is missing, builds aggfit with tests (dev preset: optimized, assertions on,
# warnings are errors) and runs the whole test suite on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake --preset dev >/dev/null
cmake --build --preset dev
ctest --preset dev -j 2
