#!/usr/bin/env bash
# A calibration or sweep of aggfit on a Slurm cluster (docs/cluster.md). Submit from the
# repository (or copy it next to your configs):
#
#   sbatch --nodes=4 scripts/aggfit.sbatch sweep configs/table1-sweep.yaml out/table1
#   sbatch --nodes=4 scripts/aggfit.sbatch calibrate my-calibration.yaml out/fit
#
# Resubmitting the same line after a time limit, a node failure or a cancel resumes the study
# from OUT/journal.h5 (on a shared file system) without running journaled candidates again.
#SBATCH --job-name=aggfit
#SBATCH --ntasks-per-node=1
#SBATCH --exclusive
#SBATCH --time=12:00:00
#SBATCH --output=aggfit-%j.log
# Five minutes before the time limit Slurm sends SIGUSR1 to this script, which passes it to
# mpirun; mpirun forwards it to every rank, and the study stops cleanly with the best so far.
#SBATCH --signal=B:USR1@300
set -euo pipefail
if [ $# -ne 3 ]; then
  echo "usage: sbatch [--nodes=N] scripts/aggfit.sbatch calibrate|sweep CONFIG OUT" >&2
  exit 2
fi
command=$1 config=$2 out=$3
aggfit=${AGGFIT:-$PWD/build/release/app/aggfit}
# One worker rank per node, one candidate per core; rank 0 (the driver, the journal and the
# report: about 2 % of a core) shares the first node with a worker.
threads=${SLURM_CPUS_ON_NODE:-$(nproc)}
ranks=$((SLURM_JOB_NUM_NODES + 1))
# Open MPI's mpirun takes the nodes from the allocation. --map-by node puts rank 0 and the last
# worker on the first node (--oversubscribe: the allocation has one task per node); --bind-to
# none lets a rank's threads use every core of its node. --enable-recovery keeps the study
# going when a node dies: its candidates run again on the others after --worker-timeout.
start=$(mktemp)  # its time marks the start: outputs newer than it are this job's
mpirun -n "$ranks" --map-by node --oversubscribe --bind-to none --enable-recovery \
  "$aggfit" "$command" "$config" -o "$out" --threads "$threads" --no-progress &
pid=$!
trap 'kill -USR1 "$pid"' USR1
# wait returns early when the trap runs; then wait for mpirun itself.
wait "$pid" || wait "$pid" || true
# With --enable-recovery, Open MPI 4.1's mpirun exits with 0 even when rank 0 failed, so the
# job's exit code comes from the outputs: 0 finished, 130 stopped with the best so far, 1 failed
# (the log has the message; the journal keeps every finished run for the next submission).
if [ ! "$out/summary.json" -nt "$start" ]; then
  rm -f "$start"
  echo "aggfit.sbatch: no new $out/summary.json: the study did not finish (see above)" >&2
  exit 1
fi
rm -f "$start"
if grep -q -e '"stopped": true' -e '"termination": "stopped' "$out/summary.json"; then exit 130; fi
exit 0
