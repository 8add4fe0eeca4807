#!/usr/bin/env bash
# Installs what is missing, builds aggfit (release preset) and runs the main job on shipped
# inputs: a 1000-particle silica packing compressed between two walls and released.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release
./build/release/app/aggfit simulate configs/compress-small.yaml -o out/compress-small "$@"
