#!/usr/bin/env bash
# Installs what is missing, builds aggfit (release preset) and runs the main job on shipped
# data: the import of the shipped (synthetic) measured curves into out/measured/, then the
# calibration of N and Nsf against them (configs/demo.yaml, about 15 minutes on 2 cores after the build) into
# out/demo/ (summary.json, calibrated.yaml, report.html).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release
./build/release/app/aggfit import data/measured/synthetic-silica-300/*.txt -o out/measured \
  --set import.normalization=fixed-reference
./build/release/app/aggfit calibrate configs/demo.yaml -o out/demo "$@"
