#!/bin/bash
# A sweep on a Slurm cluster: every MPI rank runs one case at a time with
# --cpus-per-task OpenMP threads, rank 0 hands out the cases as ranks finish and writes
# OUT/sweep.csv at the end. Submit from the repository root:
#
#   sbatch examples/sweep_slurm.sh                      # examples/sweep_pull.toml
#   SWEEP=my_sweep.toml OUT=/scratch/$USER/my_sweep sbatch examples/sweep_slurm.sh
#
# OUT must be on a file system every node sees (each rank writes its own case folders).
# Submitting again with the same OUT continues the sweep: cases whose run.json says
# completed are kept, the others (a job that hit its time limit, a node that died) run.
#
#SBATCH --job-name=beamtire-sweep
#SBATCH --nodes=2
#SBATCH --ntasks-per-node=8          # ranks per node = cases at once per node
#SBATCH --cpus-per-task=4            # OpenMP threads per case
#SBATCH --time=02:00:00
#SBATCH --output=beamtire-sweep-%j.log
set -euo pipefail

BEAMTIRE=${BEAMTIRE:-build/bin/beamtire}
SWEEP=${SWEEP:-examples/sweep_pull.toml}
OUT=${OUT:-out-sweep-slurm}

resume=()
if [ -e "$OUT/sweep.csv" ] || compgen -G "$OUT/case_*" >/dev/null; then
  resume=(--resume)
fi

export OMP_NUM_THREADS=${SLURM_CPUS_PER_TASK:-1}
# Open MPI reads the allocation from Slurm: one rank per task, each bound to its cores.
# (With a PMIx-enabled Slurm, `srun --mpi=pmix "$BEAMTIRE" sweep ...` works the same.)
mpirun --map-by "slot:PE=${OMP_NUM_THREADS}" --bind-to core \
  "$BEAMTIRE" sweep "$SWEEP" --out "$OUT" --threads "$OMP_NUM_THREADS" --no-progress \
  "${resume[@]}"
