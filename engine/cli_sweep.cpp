// `beamtire sweep SWEEP.toml --out DIR [--jobs N] [--resume] [--set key=value ...]`, and
// its MPI form under mpirun (sweep_mpi.h).
#include <unistd.h>

#include <cstdlib>
#include <iostream>

#include "engine/cli_commands.h"
#include "engine/interrupt.h"
#include "engine/sweep_run.h"
#ifdef BT_HAVE_MPI
#include "engine/sweep_mpi.h"
#endif

namespace bt::engine {
namespace {

// Started by an MPI launcher with more than one process (not merely inside a batch
// allocation of several tasks, where one process may run all the --jobs).
bool launched_as_parallel_job() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"}) {
    const char* s = std::getenv(v);
    if (s != nullptr && std::atoi(s) > 1) return true;
  }
  return false;
}

}  // namespace

void register_sweep_command(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<SweepOptions>();
  auto no_progress = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand(
      "sweep",
      "Run every case of a sweep file (axes product or cases CSV) into DIR/case_NNNN/ and\n"
      "write DIR/sweep.csv, one row per case. Under `mpirun -n P` the cases are shared out\n"
      "over the ranks. Exit status: 0 all cases completed, 1 some failed, 2 bad input\n"
      "(nothing run), 130 interrupted (Ctrl-C; --resume continues).");
  cmd->add_option("sweep", opt->sweep_file, "Sweep file (TOML with a [sweep] section)")->required();
  cmd->add_option("--out,-o", opt->out_dir, "Output directory of the sweep")->required();
  cmd->add_option("--jobs,-j", opt->jobs, "Cases run at once on this machine (default 1)")
      ->check(CLI::Range(1, 4096));
  cmd->add_option("--threads", opt->threads,
                  "OpenMP threads per case (default: the cores divided among the jobs)")
      ->check(CLI::Range(1, 1024));
  cmd->add_flag("--resume", opt->resume,
                "Keep the cases DIR already holds completed; run the others");
  cmd->add_option("--set,-s", opt->sets,
                  "Override a key of the base scenario for every case (repeatable)")
      ->allow_extra_args(false)
      ->take_all();
  cmd->add_option("--max-memory-gb", opt->max_memory_gb,
                  "Memory limit (GiB) of the cases running at once, shared by the --jobs "
                  "(default: the machine's physical memory)")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--no-progress", *no_progress, "No progress bar even on a terminal");
  cmd->callback([opt, no_progress, &exit_code]() {
    opt->progress = !*no_progress && isatty(fileno(stderr)) == 1;
    install_interrupt_handler();
#ifdef BT_HAVE_MPI
    if (sweep_mpi_launched()) {
      exit_code = run_sweep_mpi(*opt, std::cout, std::cerr);
      return;
    }
#endif
    if (launched_as_parallel_job()) {
      std::cerr << "beamtire: error: started as a parallel job, but this beamtire was built "
                   "without MPI (BEAMTIRE_MPI=OFF); every process would run the whole sweep\n";
      exit_code = 2;
      return;
    }
    exit_code = run_sweep_local(*opt, std::cout, std::cerr);
  });
}

}  // namespace bt::engine
