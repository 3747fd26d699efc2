// The measured-data CSV of `beamtire mf-fit DATA --version 61 --out FIT.tir`, run in
// process with two solver iterations per group (the reading, the row checks and the
// fit's set-up are what is under test, not the convergence).
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 16 * 1024) return -1;  // every row is a residual of the fit
  static const bool quiet = (bt::fuzz::silence_console(), true);
  (void)quiet;
  const std::string csv = bt::fuzz::write_scratch("data.csv", bt::fuzz::as_text(data, size));
  bt::fuzz::run_program({"mf-fit", csv, "--version", "61", "--out",
                         bt::fuzz::scratch_dir() + "/fit.tir", "--max-iterations", "2",
                         "--no-plots"});
  return 0;
}
