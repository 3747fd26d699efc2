// `mpirun -n P beamtire sweep ...`: the cases distributed over MPI ranks (Open MPI).
//
// Rank 0 hands out case indices one at a time as ranks ask for work (dynamic load
// balancing: cases may differ in cost by orders of magnitude), runs cases itself on a
// worker thread meanwhile (only its main thread calls MPI: MPI_THREAD_FUNNELED), gathers
// each finished case's sweep.csv row and writes sweep.csv. Every rank writes only the
// folders of its own cases, each complete (run.json last) when the case ends, so a rank
// that dies loses only its running case: `--resume` re-runs what is missing.
#pragma once

#include <iosfwd>

#include "engine/sweep_run.h"

namespace bt::engine {

// True when this build has MPI and the process was started by an MPI launcher (mpirun,
// mpiexec, srun): then `beamtire sweep` runs in the MPI form.
bool sweep_mpi_launched();

// Runs the sweep over MPI_COMM_WORLD; initialises and finalises MPI. Returns the exit
// status of this rank (rank 0 carries the sweep's; 2 bad input on every rank).
int run_sweep_mpi(const SweepOptions& opt, std::ostream& out, std::ostream& err);

}  // namespace bt::engine
