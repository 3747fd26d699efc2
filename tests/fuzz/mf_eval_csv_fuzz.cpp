// The operating-point CSV of `beamtire mf-eval --tir FILE --input CSV --out OUT`,
// run in process on the MF 6.1 example file.
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > bt::fuzz::kMaxInputBytes) return -1;
  static const bool quiet = (bt::fuzz::silence_console(), true);
  (void)quiet;
  const std::string csv = bt::fuzz::write_scratch("points.csv", bt::fuzz::as_text(data, size));
  bt::fuzz::run_program({"mf-eval", "--tir",
                         bt::fuzz::examples_dir() + "/tir/MagicFormula61_Parameters.tir", "--input",
                         csv, "--out", bt::fuzz::scratch_dir() + "/out.csv"});
  return 0;
}
