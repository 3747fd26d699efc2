// One case of a sweep: run into DIR/case_NNNN/ through run_scenario (the path of
// `beamtire run`), and its row of DIR/sweep.csv, always read back from the case folder
// (run.json and hub.csv) so a fresh case, a resumed one and one from another MPI rank
// give the identical row.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "engine/sweep_file.h"

namespace bt::engine {

// The result columns of sweep.csv after the swept keys, in order.
const std::vector<std::string>& sweep_result_columns();

struct SweepRow {
  int index = 0;
  bool completed = false;
  std::string message;  // the error of a failed case
  double wall_s = 0.0;
  // Who ran it in this invocation: "job K" (--jobs), "rank R on HOST" (MPI), "earlier"
  // (kept by --resume). Not part of the results: it differs between equal sweeps.
  std::string worker;
  // One per sweep_result_columns(); empty when the case failed or the value does not
  // exist (sinkage without a sinkage_m column).
  std::vector<std::optional<double>> results;
};

// Bytes a case's row holds in a sweep plan (its results; the message is short or absent).
double sweep_row_bytes();

// Runs case c (its document built from base) into case_dir with `threads` OpenMP
// threads; never throws for a failing case, whose row says what went wrong.
SweepRow run_sweep_case(const ScenarioDocument& base, const SweepSpec& spec, const SweepCase& c,
                        const std::string& case_dir, int threads);

// The row of a case from its folder; nullopt when the folder holds no run.json.
std::optional<SweepRow> read_sweep_row(int index, const std::string& case_dir);

// True when case_dir holds a completed run of exactly this case (same resolved
// scenario); throws ScenarioError when it holds a completed run of a different scenario
// (the sweep file changed since), so --resume never mixes two sweeps.
bool sweep_case_completed(const ScenarioDocument& base, const SweepSpec& spec, const SweepCase& c,
                          const std::string& case_dir);

// sweep.csv: the header and one line per row (no newline).
std::string sweep_csv_header(const SweepSpec& spec);
std::string sweep_csv_line(const SweepSpec& spec, const SweepRow& row);

}  // namespace bt::engine
