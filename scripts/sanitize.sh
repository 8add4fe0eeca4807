#!/usr/bin/env bash
# The sanitizer job of CI (docs/testing.md "Sanitizers"): an AddressSanitizer + UBSan build
# (the asan preset: optimized, assertions on, warnings are errors, with MPI, no Python module
# (an instrumented extension needs the sanitizer runtime preloaded into python3), no
# benchmarks) and every test but the longest studies, which reach no source file the others
# do not. Any leak, out-of-bounds access, use after free, overflow or float-to-integer
# conversion out of range fails its test. About 35 minutes on 2 cores.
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
# MPI: the calibration's comparison with OpenMP (7 minutes here) runs the cluster code the
# sweep's comparison and the killed-worker test run.
long+='|MpiCli.CalibrationGivesTheOpenMpResult'
ctest --preset asan -j 2 -E "$long|MpiCli" --timeout 900
# The MPI tests, one at a time (each runs three ranks). Open MPI loads its components with
# dlopen and unloads them at MPI_Finalize, before LeakSanitizer looks: their allocations
# would have no module to be suppressed by. Kept loaded, and with full stacks at malloc (Open
# MPI has no frame pointers, so the fast unwinder stops at its first frame), its exit-time
# state is suppressed by library name (sanitizers.supp); aggfit's own leaks still fail.
OMPI_MCA_mca_base_component_disable_dlclose=1 ASAN_OPTIONS="$ASAN_OPTIONS:fast_unwind_on_malloc=0" \
  ctest --preset asan -j 1 -R MpiCli -E "$long" --timeout 900
