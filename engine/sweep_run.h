// `beamtire sweep SWEEP.toml --out DIR [--jobs N] [--resume]`: every case checked up
// front, then run into DIR/case_NNNN/ by N local workers (or by MPI ranks, see
// sweep_mpi.h), and DIR/sweep.csv written from the rows at the end.
#pragma once

#include <chrono>
#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

#include "engine/sweep_case.h"

namespace bt::engine {

struct SweepOptions {
  std::string sweep_file;
  std::string out_dir;
  int jobs = 1;     // cases run at once on this machine (per MPI rank: 1)
  int threads = 0;  // OpenMP threads per case; 0: the cores shared out among the workers
  bool resume = false;
  bool progress = false;          // a bar on stderr (a terminal); else one line per case
  std::vector<std::string> sets;  // --set overrides applied to the base of every case
  double max_memory_gb = 0.0;     // (GiB) --max-memory-gb: the limit of all jobs together
};

// A checked sweep, ready to run.
struct SweepPlan {
  SweepSpec spec;
  std::unique_ptr<ScenarioDocument> base;
  std::string out_dir;
  std::vector<int> todo;                      // case indices still to run
  std::vector<std::optional<SweepRow>> rows;  // per case; resumed cases filled in
  int resumed = 0;
};

// Reads the sweep file and the base, checks every case and, with --resume, finds the
// completed ones. Throws ScenarioError (bad input: nothing has run or been written).
SweepPlan plan_sweep(const SweepOptions& opt);

// Case `index` of the plan into its folder.
SweepRow run_planned_case(const SweepPlan& plan, int index, int threads);
// The same, with an exception turned into the case's failed row (message, empty
// results), so one case cannot stop the sweep; `worker` names who ran it.
SweepRow run_planned_case_or_fail(const SweepPlan& plan, int index, int threads,
                                  const std::string& worker);

// Counts finished cases on stderr: a bar on a terminal, else a line per case.
class SweepProgress {
 public:
  SweepProgress(bool bar, int total, int workers, int threads);
  void case_done(const SweepRow& row, const std::string& dir_name);
  void finish();

 private:
  void draw();
  bool bar_;
  int total_, done_ = 0, failed_ = 0;
  std::chrono::steady_clock::time_point start_;
};

// Writes DIR/sweep.csv (via .partial), prints the summary; returns the exit status:
// 0 all cases completed, 1 some failed. After Ctrl-C: finish_interrupted_sweep.
int finish_sweep(const SweepPlan& plan, double wall_s, int workers, int threads, std::ostream& out,
                 std::ostream& err);

// After Ctrl-C: the rows so far left as DIR/sweep.csv.partial, the count of complete
// cases and the --resume command on `err`; returns 130.
int finish_interrupted_sweep(const SweepPlan& plan, std::ostream& err);

// The local form: opt.jobs workers in this process. Returns the exit status (2 bad
// input).
int run_sweep_local(const SweepOptions& opt, std::ostream& out, std::ostream& err);

// OpenMP threads per case when `workers` cases share the cores this process may use.
int sweep_threads_per_case(int workers, int requested);

}  // namespace bt::engine
