#!/usr/bin/env bash
# Coverage-guided fuzzing of the instrument readers (libFuzzer, ASan, UBSan; needs clang).
#   bash scripts/fuzz.sh [seconds]     (default 300)
# Seeds: the test exports. Crashing inputs land in build/fuzz/crashes/; copy each into
# tests/data/indentation/fuzz/ with a name saying what it broke (replayed by the tests).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-300}"
out=build/fuzz
mkdir -p "$out/corpus" "$out/crashes"
cp tests/data/indentation/*.{txt,hld,csv} "$out/corpus/" 2>/dev/null || true
srcs="calibrate/experiment/text_file.cpp calibrate/experiment/readers.cpp calibrate/experiment/clean.cpp
      engine/analysis/curve.cpp engine/core/units.cpp"
clang++ -std=c++20 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined \
  -I. tests/fuzz/import_fuzzer.cpp $srcs -o "$out/import_fuzzer"
"$out/import_fuzzer" -max_total_time="$seconds" -max_len=400000 -artifact_prefix="$out/crashes/" \
  -print_final_stats=1 "$out/corpus"
