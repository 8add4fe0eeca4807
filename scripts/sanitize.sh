#!/usr/bin/env bash
# The sanitizer job of CI (docs/testing.md "Sanitizers"): an AddressSanitizer + UBSan build
# (the asan preset: optimized, assertions on, warnings are errors, no MPI, no benchmarks) and
# every test but the longest studies, which reach no source file the others do not. Any
# leak, out-of-bounds access, use after free, overflow or float-to-integer conversion out of
# range fails its test. About 25 minutes on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake --preset asan >/dev/null
cmake --build --preset asan
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1"
export LSAN_OPTIONS="suppressions=$PWD/scripts/sanitizers.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
# Left out: the twin calibrations (2-4 minutes each in the dev build) and the tests that take
# more than 80 s under the sanitizers while their code runs in the others too (measured:
# docs/testing.md "Sanitizers").
long='RecoversTheTruth|OtherSeedTruthInside|Indentation.BitwiseTheSameAtOneAndTwoThreads'
long+='|AdaptiveSeeds\.|Determinism.SameTrajectoryWhateverTheStorageOrder'
long+='|IndentationSummary.FeaturesAreThoseOfTheFullRecord|Indentation.StrongBondsHold'
long+='|Calibration.FailingCandidates|CalibrateCli.KilledCalibration|Calibration.SameResultAtOne'
long+='|SimilarityTransformScalesTheSpeedRampToo|SimilarityHoldsWithVdw|SpeedStudyReplicas'
long+='|CurveRecording.TheForceTrigger|RelaxedStartCache.AnotherBondLaw|Evaluator.SeedsInParallel'
long+='|EquilibratedStart.PunchFarAway.*1e-19'
ctest --preset asan -j 2 -E "$long" --timeout 900
