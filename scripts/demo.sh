#!/usr/bin/env bash
# Installs what is missing, builds aggfit (release preset) and runs the main job on shipped
# inputs: a flat-punch indentation of a 400-particle silica aggregate with its analysis
# (configs/indent-small.yaml), written to out/indent-small/, and the import of the shipped
# synthetic measured curves into out/measured/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release
./build/release/app/aggfit indent configs/indent-small.yaml -o out/indent-small "$@"
./build/release/app/aggfit import data/measured/synthetic-silica-300/*.txt -o out/measured
