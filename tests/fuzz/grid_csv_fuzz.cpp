// CSV heightfields ([ground] format = "csv"), 0.1 m cells from the origin: loaded, then
// queried as the heightfield ground does.
#include "terrain/grid_io.h"
#include "tests/fuzz/fuzz_support.h"
#include "tests/fuzz/grid_queries.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > bt::fuzz::kMaxInputBytes) return -1;
  try {
    bt::fuzz::exercise_grid(
        bt::terrain::parse_csv_grid(bt::fuzz::as_text(data, size), "fuzz.csv", 0.0, 0.0, 0.1, 0.1));
  } catch (const std::exception&) {
  }
  return 0;
}
